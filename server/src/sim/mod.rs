//! Simulated Go2 world (MuJoCo 3.17 via mujoco-rs 7.0; paper IV): the robot on a tilted plane beside a
//! random rock, its sensors as the real robot has them (IMU, encoders, foot forces, the L1 LiDAR), ground
//! truth kept apart, the fall rules (`fall`), domain-randomisation hooks, and vectorised worlds for training.

pub mod fall;
pub mod lidar;
pub mod mjcf;
pub mod motor;
pub mod randomization;
pub mod robot;
pub mod rock;
pub mod scenario;
pub mod sensors;
pub mod vec_world;
pub mod world;

pub use robot::SimRobot;
pub use scenario::{Scenario, WorldSpec};
pub use world::{Truth, World};

use std::path::PathBuf;

/// Errors of the simulator.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A scenario file is missing, malformed or out of range.
    #[error("scenario {path}: {reason}")]
    Scenario {
        /// The file.
        path: PathBuf,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// MuJoCo refused the model or a name is missing from it.
    #[error("MuJoCo model: {0}")]
    Model(String),
    /// A command with a non-finite number.
    #[error("motor command has a non-finite value; kept the previous command")]
    BadCommand,
    /// The physics blew up.
    #[error("simulation state became non-finite at t = {0:.3} s")]
    Unstable(f64),
}
