//! The pedipulation training config (`assets/train/pedipulation.toml`; paper III-A "Pedipulation
//! Policy", IV-A): the env's command schedule, rocks and starts, R^p's shape parameters, Algorithm 2's
//! constants, and the check that every drawn range is usable.

use serde::Deserialize;

use crate::affordance::spline::PushSplineConfig;
use crate::go2::NUM_JOINTS;
use crate::train::config::{ConfigError, Rollout, RolloutDefaults, Sections};

/// The env section of the pedipulation config.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PedipulationEnvConfig {
    /// Envs, rollouts, episodes, terrains, observation noise.
    #[serde(flatten)]
    pub rollout: Rollout<PedipulationEnvConfig>,
    /// How long a static target is held, s (uniform).
    pub static_hold_s: [f64; 2],
    /// Share of segments that follow an Algorithm-2 spline instead of a static target.
    pub spline_fraction: f64,
    /// Height range of the spline's push point, command frame z (above the terrain under the base;
    /// a rock's with `rock_push_on_surface`, above the terrain under the point), m (the executor caps
    /// z at δ_h).
    pub push_point_z_m: [f64; 2],
    /// Home hold after a spline, s (uniform).
    pub home_hold_s: [f64; 2],
    /// Share of envs that carry a rock.
    pub rock_env_fraction: f64,
    /// Share of a rock env's episodes with the rock in front of the foot (else it lies 6 m away).
    pub rock_in_front_fraction: f64,
    /// Largest rock extent, m.
    pub rock_size_m: [f64; 2],
    /// Rock mass, kg.
    pub rock_mass_kg: [f64; 2],
    /// Rock centre ahead of the base (heading frame x), m.
    pub rock_ahead_m: [f64; 2],
    /// Rock centre beside the base (heading frame y, right negative), m.
    pub rock_side_m: [f64; 2],
    /// Rock sliding friction (the rock's own; MuJoCo takes the larger of rock and ground).
    pub rock_friction: [f64; 2],
    /// When set, a rock placed in front is moved straight ahead until its footprint circle clears
    /// the front-right foot by this much, m, so a large rock is never spawned on the standing foot
    /// (the mission's rocks, up to 0.35 m across, would be at Algorithm 1's p_ee,d).
    pub rock_foot_clearance_m: Option<f64>,
    /// With the rock in front, share of the splines whose push point is the rock's surface facing
    /// the foot (the contact point as the mission takes it), so Algorithm 2's push → offset segment
    /// drives the foot into the rock.
    pub rock_push_fraction: f64,
    /// Of those pushes, the share whose push point is instead the rock's surface toward the base
    /// (the missions' default closest-to-base contact point, farther left than the one facing the
    /// foot, so the foot sweeps across toward the body as it does in a mission).
    pub rock_push_toward_base_fraction: f64,
    /// Draw a free push point (not on the rock) again, up to [`super::PUSH_DRAWS`] times from the
    /// command box and raised onto the terrain, until its spline's push and offset points lie in the
    /// leg's reach ([`super::PedipulationTask::push_in_reach`]; the evaluation's rule). Off: the
    /// paper's box, whose offset points lie mostly out of reach.
    pub free_push_in_reach: bool,
    /// Take a rock push point's drawn height (`push_point_z_m`) above the terrain under the point,
    /// below the rock's top ([`super::rock::ContactHeight::OnRock`]: a point of the rock's surface,
    /// as the missions' perceived contact points are). Off: above the terrain under the base, which
    /// on a slope rising toward the rock puts the point under the rock's ground.
    pub rock_push_on_surface: bool,
    /// Start from the pedipulation default pose (else the walking stand, as after locomotion).
    pub start_from_default_fraction: f64,
    /// Share of episodes that start instead with the front-right foot lifted
    /// ([`super::LIFTED_START_POS`]) and a static target from the paper's box, so the policy meets
    /// standing on three legs from the first step.
    pub start_lifted_fraction: f64,
    /// When set, the walking-stand starts begin from this posture, SDK order, rad (else go2_rl_ws'
    /// `StandPos`): the stance the shipped locomotion policy leaves at the missions' switch to
    /// Pedipulation, which differs from `StandPos` by up to 0.23 rad per joint on average.
    pub walking_stand_pos: Option<[f64; NUM_JOINTS]>,
    /// When set, a spline is held in the world at the base pose where it began, each sample moved
    /// at most this far, m (the missions' `push_frame = "world"` and `push_max_shift_m`); else it
    /// moves with the base (the robot executor's way).
    pub spline_world_max_shift_m: Option<f64>,
    /// When set, each spline's duration T is drawn uniformly from this range, s (else the
    /// `[spline]` section's `duration_s`): the missions may push faster than the authors' 4 s.
    pub spline_duration_s: Option<[f64; 2]>,
    /// Joint noise at reset, rad.
    pub joint_noise_rad: f64,
    /// End the episode as a failure when a joint leaves the robot's monitor limits (go2_rl_ws
    /// `check_joint_limits`: the deployed controller goes to EmergencySitting there).
    pub terminate_on_joint_limits: bool,
    /// Give the critic (not the actor) the simulator's truth of [`super::privileged::privileged`]:
    /// the rock, the foot's force on it, the coming target. The policy is blind to the rock, so
    /// without it the critic cannot tell a push that is blocked from a reach that is slow.
    pub privileged_critic: bool,
}

impl Default for PedipulationEnvConfig {
    fn default() -> Self {
        Self {
            rollout: Rollout::default(),
            static_hold_s: [1.5, 3.5],
            spline_fraction: 0.5,
            push_point_z_m: [0.0, 0.12],
            home_hold_s: [0.3, 1.0],
            rock_env_fraction: 0.5,
            rock_in_front_fraction: 0.6,
            rock_size_m: [0.12, 0.25],
            rock_mass_kg: [0.5, 3.0],
            rock_ahead_m: [0.50, 0.70],
            rock_side_m: [-0.32, -0.12],
            rock_friction: [0.4, 0.8],
            rock_foot_clearance_m: None,
            rock_push_fraction: 0.0,
            rock_push_toward_base_fraction: 0.0,
            free_push_in_reach: false,
            rock_push_on_surface: false,
            start_from_default_fraction: 0.5,
            start_lifted_fraction: 0.0,
            walking_stand_pos: None,
            spline_world_max_shift_m: None,
            spline_duration_s: None,
            joint_noise_rad: 0.1,
            terminate_on_joint_limits: false,
            privileged_critic: false,
        }
    }
}

impl RolloutDefaults for PedipulationEnvConfig {
    const NUM_ENVS: usize = 512;
    const STEPS_PER_ENV: usize = 24;
    const EPISODE_S: f64 = 12.0;
    const SLOPES_DEG: &'static [f64] = &[0.0, 0.0, 4.0, 8.0, 10.0];
}

impl PedipulationEnvConfig {
    /// Every drawn range finite with its low end at most its high end (and durations positive), so a
    /// config cannot make a draw panic mid-run; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let ranges = [
            ("static_hold_s", Some(self.static_hold_s), true),
            ("push_point_z_m", Some(self.push_point_z_m), false),
            ("home_hold_s", Some(self.home_hold_s), true),
            ("rock_size_m", Some(self.rock_size_m), true),
            ("rock_mass_kg", Some(self.rock_mass_kg), true),
            ("rock_ahead_m", Some(self.rock_ahead_m), false),
            ("rock_side_m", Some(self.rock_side_m), false),
            ("rock_friction", Some(self.rock_friction), false),
            ("spline_duration_s", self.spline_duration_s, true),
        ];
        for (key, range, positive) in ranges {
            let Some([lo, hi]) = range else { continue };
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) || (positive && lo <= 0.0) {
                let want = if positive { "finite, 0 < low <= high" } else { "finite, low <= high" };
                return Err(ConfigError::Invalid { key, value: format!("[{lo}, {hi}]"), want });
            }
        }
        if self.rollout.slopes_deg.is_empty() || self.rollout.slopes_deg.iter().any(|d| !d.is_finite()) {
            return Err(ConfigError::Invalid { key: "slopes_deg", value: format!("{:?}", self.rollout.slopes_deg), want: "at least one finite slope" });
        }
        Ok(())
    }
}

/// Reward shape parameters of R^p.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PedipulationRewardParams {
    /// δ_ee: bonus radius, m.
    pub delta_ee_m: f64,
    /// t_min: time inside δ_ee before the bonus pays, s.
    pub t_min_s: f64,
    /// σ_ee of R_ee, m.
    pub sigma_ee_m: f64,
    /// Base height over the terrain that `base_height_l2` pulls toward, m (go2_rl_ws' reach node
    /// starts from 0.25 m).
    pub base_height_target_m: f64,
    /// Push force along the foot-to-rock direction at which `rock_push` saturates, N.
    pub rock_push_cap_n: f64,
    /// Force on the rock at which `rock_touch` pays, N (paper V's touch).
    pub rock_touch_force_n: f64,
}

impl Default for PedipulationRewardParams {
    fn default() -> Self {
        Self { delta_ee_m: 0.04, t_min_s: 0.25, sigma_ee_m: 0.1, base_height_target_m: 0.25, rock_push_cap_n: 40.0, rock_touch_force_n: 25.0 }
    }
}

/// The whole pedipulation training config (`assets/train/pedipulation.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PedipulationConfig {
    /// Env.
    #[serde(default)]
    pub env: PedipulationEnvConfig,
    /// Reward parameters.
    #[serde(default)]
    pub reward_params: PedipulationRewardParams,
    /// Algorithm-2 constants (home, offset, T, δ_h); without a `[spline]` table the executor's
    /// (T = 4 s, not the missions' 1.0 s). A `[spline]` table that leaves out `duration_s` gets the
    /// missions' default, so the configs in `assets/` all name it.
    #[serde(default = "PushSplineConfig::executor")]
    pub spline: PushSplineConfig,
    /// Rewards, randomisation, PPO, run.
    #[serde(flatten)]
    pub common: Sections,
}

/// The shipped config (`assets/train/pedipulation.toml`), for the tests.
#[cfg(test)]
pub(crate) fn shipped() -> std::sync::Arc<PedipulationConfig> {
    let path = crate::sim::scenario::assets_dir().join("train/pedipulation.toml");
    std::sync::Arc::new(crate::train::config::load_toml(&path).unwrap())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reversed_or_non_finite_range_is_refused_by_key() {
        let mut cfg = (*shipped()).clone();
        assert!(cfg.env.validate().is_ok());
        cfg.env.spline_duration_s = Some([4.0, 1.5]);
        let err = cfg.env.validate().unwrap_err().to_string();
        assert!(err.contains("spline_duration_s"), "{err}");
        cfg.env.spline_duration_s = Some([0.0, 2.0]);
        assert!(cfg.env.validate().unwrap_err().to_string().contains("spline_duration_s"));
        cfg.env.spline_duration_s = None;
        cfg.env.rock_mass_kg = [f64::NAN, 2.0];
        assert_eq!(cfg.env.validate().unwrap_err().to_string(), "[env] rock_mass_kg = [NaN, 2]: want finite, 0 < low <= high");
        cfg.env.rock_mass_kg = [0.5, 2.0];
        cfg.env.rock_side_m = [-0.3, -0.1];
        assert!(cfg.env.validate().is_ok(), "negative ranges are fine where positions are drawn");
        cfg.env.rollout.slopes_deg.clear();
        assert_eq!(cfg.env.validate().unwrap_err().to_string(), "[env] slopes_deg = []: want at least one finite slope");
    }

    /// Training follows the executor's 4 s splines, not the missions' 1.0 s: the shipped config
    /// says so, and a config without a `[spline]` table gets them too.
    #[test]
    fn training_splines_take_the_executors_duration() {
        assert_eq!(shipped().spline.duration_s, crate::affordance::spline::EXECUTOR_DURATION_S);
        let text = std::fs::read_to_string(crate::sim::scenario::assets_dir().join("train/pedipulation.toml")).unwrap();
        let start = text.find("\n[spline]").unwrap();
        let end = text[start + 1..].find("\n[").map_or(text.len(), |i| start + 1 + i);
        let without: PedipulationConfig = toml::from_str(&format!("{}{}", &text[..start], &text[end..])).unwrap();
        assert_eq!(without.spline, PushSplineConfig::executor());
    }
}
