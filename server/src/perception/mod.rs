//! Perception (paper V "Vision"): a LiDAR cloud in the base frame → normals → ground/object split
//! → DBSCAN clusters → per-cluster boxes, local terrain slope, and the target object.
//!
//! Stages are pure functions, one module each; [`pipeline::perceive`] runs them in order with
//! timings. Frames: everything is in the input (base) frame, x forward, y left, z up, metres.

pub mod cloud;
pub mod cluster;
pub mod dbscan;
pub mod hash;
pub mod io;
pub mod knn;
pub mod normals;
pub mod pipeline;
pub mod segment;
pub mod slope;
pub mod synthetic;
pub mod target;
pub mod tree;

pub use pipeline::{Cluster, Perception, PerceptionConfig, PerceptionTimings, perceive};

/// A configuration value that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// A key holds a value outside its domain.
    #[error("{key}: {reason}")]
    Invalid { key: &'static str, reason: String },
    /// The TOML text does not parse or has unknown keys.
    #[error("bad config file: {0}")]
    Toml(#[from] toml::de::Error),
}
