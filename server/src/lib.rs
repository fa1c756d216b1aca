//! Felis server: the paper's pipeline (Girgin et al., "Affordance-Based Hierarchical Reinforcement
//! Learning for Quadruped Pedipulation") for a Unitree Go2, against an embedded MuJoCo world or the
//! real robot.
//!
//! Layers, bottom up: `go2` (names and constants) → `robot` (the `Robot` and `MissionRobot` traits)
//! → `sim` (MuJoCo world, sensors, vectorised envs) → `estimation` (the base state from `LowState`;
//! paper V) → `perception` and `affordance` (paper III-C, V) → `control` (FSM, posture monitor, safe
//! modes; paper V) → `policy` (ONNX actors, observations, drivers) → `train` (PPO) and `eval` →
//! `record` (MCAP recordings) → `mission` (one whole trial) → `serve` (the console server) → `cli`.

pub mod affordance;
pub mod cli;
pub mod control;
pub mod dds;
pub mod estimation;
pub mod eval;
pub mod go2;
pub mod mission;
pub mod perception;
pub mod policy;
pub mod record;
pub mod robot;
pub mod serve;
pub mod sim;
pub mod train;
