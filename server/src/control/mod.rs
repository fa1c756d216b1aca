//! Control: the 8-mode FSM, posture monitor and safe-mode supervisor in a 200 Hz loop (paper V
//! "Sim-to-Real", go2-facts.md §1.1–1.6).
//!
//! Pure logic first (`fsm`, `posture`, `lowcmd`, `supervisor`, `actions`), composed per tick by
//! `controller` and driven over a `Robot` by `control_loop`; `kinematic` and `fault_cases` are the
//! stand-in robot and the fault-injection runs behind `felis faults`.

pub mod actions;
pub mod control_loop;
pub mod controller;
pub mod fault_cases;
pub mod injection;
pub mod fsm;
pub mod kinematic;
pub mod lowcmd;
pub mod posture;
pub mod supervisor;

pub use actions::{Action, ActionError, ActionSource};
pub use control_loop::{Clock, ControlLoop, JitterSummary};
pub use controller::{Controller, TickReport};
pub use fsm::{Mode, Request, RequestSource};
