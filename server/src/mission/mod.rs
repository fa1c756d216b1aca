//! The mission (paper III-C, IV "Testing", V): one whole trial — perceive the rock, plan the
//! afforded base pose (Algorithm 1), walk there under the navigation and locomotion policies,
//! switch to pedipulation and push along the Algorithm-2 spline — with Table III's measures.
//!
//! `phase` (phases, confirmations, failures), `config` (thresholds, timings, policy files),
//! `approach` (intermediate goals behind the goal and around the object), `dock` (the proportional
//! last centimetres of the approach),
//! `transition` (the phase rules as a pure function of one tick's facts), `target` (what a
//! perception run means for the mission), `policies` (the three ONNX policies and how the base
//! reaches the goal), `orchestrator` (the trial on a `MissionRobot` through the ControlLoop / FSM
//! stack), `report` (one trial's report),
//! `metrics` (Table III's columns as pure functions of the trace, and the paper's aggregates),
//! `preset` (the `felis` defaults and the paper-faithful `paper` settings), `record` (the trial as a
//! recording and its index row, issue 9).

pub mod approach;
pub mod config;
pub mod dock;
pub mod metrics;
pub mod orchestrator;
pub mod phase;
pub mod policies;
pub mod preset;
pub mod record;
pub mod remote;
pub mod report;
pub mod target;
pub mod transition;

pub use config::{MissionConfig, MissionConfigError, PushFrame};
pub use orchestrator::{Mission, MissionError};
pub use policies::{Actor, InjectedFault, NavigationMode, Policies};
pub use report::MissionReport;
pub use phase::{Confirmation, Failure, Phase};
pub use preset::Preset;
