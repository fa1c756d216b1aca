//! Shared pieces of the training configs (`assets/train/*.toml`; paper IV-A and Table II): the
//! sections and the `[env]` keys every task has, reward weights by term name, the run section,
//! reading a config file, and the errors of all of them.

use std::collections::BTreeMap;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::ppo::PpoConfig;
use crate::sim::randomization::DomainRandomization;

/// What is wrong with a training config.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not valid TOML for the config.
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The TOML parser's message.
        message: String,
    },
    /// `[rewards]` weighs a name that is not one of the task's terms.
    #[error("unknown reward term `{name}` in [rewards]; known terms: {known}")]
    UnknownRewardTerm {
        /// The name in the config.
        name: String,
        /// The task's terms, comma-separated.
        known: String,
    },
    /// `[rewards]` leaves one of the task's terms out.
    #[error("reward term `{name}` has no weight in [rewards]; give it one (0.0 turns it off)")]
    MissingRewardTerm {
        /// The task's term.
        name: &'static str,
    },
    /// A key of `[env]` holds an unusable value.
    #[error("[env] {key} = {value}: want {want}")]
    Invalid {
        /// The key.
        key: &'static str,
        /// The value as configured.
        value: String,
        /// What it must be.
        want: &'static str,
    },
}

/// Reward weights keyed by term function name; the sign lives in the weight.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(transparent)]
pub struct RewardWeights(pub BTreeMap<String, f64>);

impl RewardWeights {
    /// Weights in the order of `terms`. Every term must be weighed (0.0 turns one off) and every
    /// weighed name must be a term; the error names the first that is not.
    pub fn resolve(&self, terms: &[&'static str]) -> Result<Vec<f64>, ConfigError> {
        if let Some(name) = self.0.keys().find(|name| !terms.contains(&name.as_str())) {
            return Err(ConfigError::UnknownRewardTerm { name: name.clone(), known: terms.join(", ") });
        }
        terms.iter().map(|&name| self.0.get(name).copied().ok_or(ConfigError::MissingRewardTerm { name })).collect()
    }
}

/// The sections every task's config has beside its own, flattened into it: `[rewards]`,
/// `[randomization]`, `[ppo]` and `[train]`.
#[derive(Debug, Clone, Deserialize)]
pub struct Sections {
    /// Reward weights by term name.
    pub rewards: RewardWeights,
    /// Domain randomisation (paper IV-A).
    #[serde(default)]
    pub randomization: DomainRandomization,
    /// PPO (paper Table II).
    #[serde(default)]
    pub ppo: PpoConfig,
    /// Iterations, seed, checkpoints.
    #[serde(default)]
    pub train: TrainSection,
}

/// A task's defaults for the [`Rollout`] keys of its `[env]`.
pub trait RolloutDefaults {
    /// `num_envs`.
    const NUM_ENVS: usize;
    /// `steps_per_env`.
    const STEPS_PER_ENV: usize;
    /// `episode_s`.
    const EPISODE_S: f64;
    /// `slopes_deg`.
    const SLOPES_DEG: &'static [f64];
}

/// The keys of `[env]` every task has, flattened into its env section: how many envs, how long their
/// rollouts and episodes are, on which terrains, with observation noise or not; `D` holds the task's
/// defaults.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, bound = "D: RolloutDefaults")]
pub struct Rollout<D> {
    /// Parallel envs.
    pub num_envs: usize,
    /// Rollout steps (the task's own steps) per env per iteration.
    pub steps_per_env: usize,
    /// Episode length, s.
    pub episode_s: f64,
    /// Terrain slopes, degrees; env i gets `slopes_deg[i % len]` toward a random direction
    /// (`legged::env_terrain`).
    pub slopes_deg: Vec<f64>,
    /// Add Isaac Lab's uniform observation noise (the task's bounds).
    pub obs_noise: bool,
    #[serde(skip)]
    defaults: PhantomData<fn() -> D>,
}

impl<D: RolloutDefaults> Default for Rollout<D> {
    fn default() -> Self {
        Self { num_envs: D::NUM_ENVS, steps_per_env: D::STEPS_PER_ENV, episode_s: D::EPISODE_S, slopes_deg: D::SLOPES_DEG.to_vec(), obs_noise: true, defaults: PhantomData }
    }
}

/// `[train]`: how long, which seed, how often to checkpoint.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainSection {
    /// PPO iterations.
    pub iterations: usize,
    /// Seed of every random draw of the run.
    pub seed: u64,
    /// Checkpoint and export every this many iterations.
    pub save_every: usize,
    /// Iterations a fresh critic trains alone when a resumed checkpoint's critic took other
    /// privileged observations (`runner::RunOptions::critic_warmup_iterations`).
    pub critic_warmup_iterations: usize,
}

impl Default for TrainSection {
    fn default() -> Self {
        Self { iterations: 1500, seed: 1, save_every: 25, critic_warmup_iterations: 25 }
    }
}

/// Reads and parses a TOML config file; the error names the file.
pub fn load_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read { path: path.to_path_buf(), source })?;
    toml::from_str(&text).map_err(|e| ConfigError::Parse { path: path.to_path_buf(), message: e.message().to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_and_missing_terms_are_refused_by_name() {
        let terms = ["track_lin_vel_xy_exp", "feet_air_time"];
        let w: RewardWeights = toml::from_str("track_lin_vel_xy_exp = 1.5\nfeet_airtime = 0.2").unwrap();
        let err = w.resolve(&terms).unwrap_err();
        assert!(matches!(&err, ConfigError::UnknownRewardTerm { name, .. } if name == "feet_airtime"), "{err}");
        assert!(err.to_string().contains("feet_airtime") && err.to_string().contains("feet_air_time"), "{err}");
        let w: RewardWeights = toml::from_str("track_lin_vel_xy_exp = 1.5").unwrap();
        let err = w.resolve(&terms).unwrap_err();
        assert!(matches!(err, ConfigError::MissingRewardTerm { name: "feet_air_time" }), "{err}");
        let w: RewardWeights = toml::from_str("feet_air_time = 0.0\ntrack_lin_vel_xy_exp = 1.5").unwrap();
        assert_eq!(w.resolve(&terms).unwrap(), [1.5, 0.0], "in the order of the terms");
    }

    #[test]
    fn a_missing_or_malformed_file_is_named() {
        let missing = Path::new("/nonexistent/felis-train.toml");
        let err = load_toml::<TrainSection>(missing).unwrap_err();
        assert!(matches!(err, ConfigError::Read { .. }) && err.to_string().starts_with("/nonexistent/felis-train.toml: "), "{err}");
        let path = std::env::temp_dir().join(format!("felis-config-{}.toml", std::process::id()));
        std::fs::write(&path, "iterations = \"many\"").unwrap();
        let err = load_toml::<TrainSection>(&path).unwrap_err();
        assert!(matches!(err, ConfigError::Parse { .. }) && err.to_string().contains(&path.display().to_string()), "{err}");
        std::fs::remove_file(&path).ok();
    }
}
