//! The Go2 over DDS (issue 32; go2-facts.md §4): the Unitree SDK2 message types and their CRC, a
//! participant pinned to one interface, the bridge that drives a real Go2 as a [`crate::robot::Robot`]
//! (`bridge`), and the simulated Go2 behind the same topics (`go2_sim`), so any SDK2 program,
//! ours included, can practise against MuJoCo.

pub mod bridge;
pub mod convert;
pub mod crc;
pub mod go2_sim;
pub mod idl;
pub mod participant;
pub mod sport;

pub use bridge::{BridgeConfig, Go2Robot, LinkStats};
pub use go2_sim::{Go2Sim, RunOptions};
pub use participant::DdsConfig;

/// Errors of the DDS layer.
#[derive(Debug, Clone, thiserror::Error)]
pub enum DdsError {
    /// The network interface is unknown or unusable.
    #[error("DDS interface: {0}")]
    Interface(String),
    /// A participant, topic, reader or writer could not be created.
    #[error("DDS participant: {0}")]
    Participant(String),
    /// Writing a sample failed.
    #[error("DDS write on {topic}: {reason}")]
    Write { topic: &'static str, reason: String },
}
