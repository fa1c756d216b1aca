//! State estimation (paper V "State Estimation"): an error-state EKF that propagates the base's
//! position, velocity and orientation with the IMU at the `LowState` rate (200 Hz) and corrects
//! them with the leg-odometry pseudo-measurement of every leg in stance; stance decided per leg by
//! OCELOT's load model and GLRT; the base height from the stance feet. Everything reads `LowState`
//! only. [`Estimated`] puts it behind the `MissionRobot` seam, so missions, the console and the
//! policies run on the estimate (`--state estimate`) while sim-only metrics still see truth.
//! Hand-written over nalgebra: a 15-state filter with fixed-size matrices, a few µs per tick.

pub mod config;
pub mod contact;
pub mod ekf;
pub mod estimator;
pub mod kinematics;
pub mod robot;

#[cfg(test)]
mod tests;

pub use config::EstimatorConfig;
pub use estimator::{Diagnostics, Estimator};
pub use robot::Estimated;

use crate::robot::MissionRobot;
use crate::sim::SimRobot;

/// Errors of the estimator.
#[derive(Debug, Clone, thiserror::Error)]
pub enum EstimationError {
    /// A configuration file is unreadable or out of range.
    #[error("estimator config: {0}")]
    Config(String),
    /// The estimate is no longer credible; nothing downstream may use it.
    #[error("state estimator diverged: {0}")]
    Diverged(String),
}

/// Which base state the policies and the mission read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StateSource {
    /// The simulator's ground truth (as in training).
    #[default]
    Truth,
    /// The estimator's output from `LowState` (as on the real robot).
    Estimate,
}

/// The robot a mission runs on for `source`: the simulator itself, or wrapped in the estimator.
pub fn mission_robot(sim: SimRobot, source: StateSource, cfg: &EstimatorConfig) -> Box<dyn MissionRobot> {
    match source {
        StateSource::Truth => Box::new(sim),
        StateSource::Estimate => Box::new(Estimated::new(sim, cfg.clone())),
    }
}
