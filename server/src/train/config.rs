//! Shared pieces of the training configs (`assets/train/*.toml`): reward weights by term name and
//! the run section.

use std::collections::BTreeMap;

use serde::Deserialize;

/// Reward weights keyed by term function name; the sign lives in the weight.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(transparent)]
pub struct RewardWeights(pub BTreeMap<String, f64>);

impl RewardWeights {
    /// Weights in the order of `terms`; a term missing from the config weighs 0, a name that is not
    /// a term is an error naming it and the known terms.
    pub fn resolve<const N: usize>(&self, terms: &[&str; N]) -> Result<[f64; N], String> {
        for name in self.0.keys() {
            if !terms.contains(&name.as_str()) {
                return Err(format!("unknown reward term `{name}` in [rewards]; known terms: {}", terms.join(", ")));
            }
        }
        Ok(std::array::from_fn(|i| self.0.get(terms[i]).copied().unwrap_or(0.0)))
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

/// Reads and parses a TOML config file with a message naming the file.
pub fn load_toml<T: serde::de::DeserializeOwned>(path: &std::path::Path) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    toml::from_str(&text).map_err(|e| format!("{}: {}", path.display(), e.message()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_terms_are_refused_by_name() {
        let w: RewardWeights = toml::from_str("track_lin_vel_xy_exp = 1.5\nfeet_airtime = 0.2").unwrap();
        let err = w.resolve(&["track_lin_vel_xy_exp", "feet_air_time"]).unwrap_err();
        assert!(err.contains("feet_airtime") && err.contains("feet_air_time"), "{err}");
        let w: RewardWeights = toml::from_str("track_lin_vel_xy_exp = 1.5").unwrap();
        assert_eq!(w.resolve(&["track_lin_vel_xy_exp", "feet_air_time"]).unwrap(), [1.5, 0.0]);
    }

    #[test]
    fn shipped_locomotion_config_parses() {
        let path = crate::sim::scenario::assets_dir().join("train/locomotion.toml");
        let cfg: super::super::locomotion::LocomotionConfig = load_toml(&path).unwrap();
        cfg.rewards.resolve(&super::super::locomotion::TERMS).unwrap();
        assert_eq!(cfg.ppo.num_mini_batches, 4);
    }
}
