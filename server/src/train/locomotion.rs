//! The locomotion task (paper III-A "Locomotion Policy", IV-A): track a base velocity command
//! (v_x, v_y ∈ [−1, 1] m/s, yaw from a heading command) on flat ground and slopes up to 15°, with the
//! 49-D observation, 12 joint-target actions at 50 Hz, reward R^l, and the paper's randomisation.

use std::sync::Arc;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::config::{Rollout, RolloutDefaults, Sections};
use super::env::{StepResult, Task};
use super::legged;
use super::rewards;
use super::terms::{RewardTerm, WeightedTerms};
use crate::go2::{self, NUM_JOINTS};
use crate::policy::observation;
use crate::sim::scenario::wrap_angle;
use crate::sim::{SimError, Truth, World};

/// The env section of the locomotion config.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LocomotionEnvConfig {
    /// Envs, rollouts, episodes, terrains, observation noise.
    #[serde(flatten)]
    pub rollout: Rollout<LocomotionEnvConfig>,
    /// Command resampling period, s.
    pub command_resample_s: f64,
    /// Forward velocity command range, m/s.
    pub lin_vel_x: [f64; 2],
    /// Lateral velocity command range, m/s.
    pub lin_vel_y: [f64; 2],
    /// Yaw-rate command range, rad/s.
    pub ang_vel_z: [f64; 2],
    /// Derive the yaw rate from a heading target.
    pub heading_command: bool,
    /// Fraction of zero commands.
    pub standing_fraction: f64,
    /// Fraction of commands with every component at a bound of its range, signs at random: what a
    /// navigation policy clipped at its bound commands most, from a standstill at the start of its
    /// goal. 0 draws nothing extra.
    pub saturated_fraction: f64,
    /// Clip each step's total reward at zero (legged_gym's `only_positive_rewards`, used by Unitree's
    /// own Go2 training): without it the penalties of the first, random policy make falling early pay.
    pub only_positive_rewards: bool,
    /// End the episode as a failure when a joint leaves the robot's monitor limits (go2_rl_ws
    /// `check_joint_limits`: the deployed controller goes to EmergencySitting there).
    pub terminate_on_joint_limits: bool,
}

impl Default for LocomotionEnvConfig {
    fn default() -> Self {
        Self {
            rollout: Rollout::default(),
            command_resample_s: 10.0,
            lin_vel_x: [-1.0, 1.0],
            lin_vel_y: [-1.0, 1.0],
            ang_vel_z: [-1.0, 1.0],
            heading_command: true,
            standing_fraction: 0.02,
            saturated_fraction: 0.0,
            only_positive_rewards: true,
            terminate_on_joint_limits: false,
        }
    }
}

impl RolloutDefaults for LocomotionEnvConfig {
    const NUM_ENVS: usize = 1024;
    const STEPS_PER_ENV: usize = 24;
    const EPISODE_S: f64 = 20.0;
    const SLOPES_DEG: &'static [f64] = &[0.0, 0.0, 4.0, 8.0, 12.0, 15.0];
}

/// Reward shape parameters.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LocomotionRewardParams {
    /// σ_l of the tracking terms.
    pub tracking_sigma: f64,
    /// t_h of the air-time term, s.
    pub air_time_threshold: f64,
}

impl Default for LocomotionRewardParams {
    fn default() -> Self {
        Self { tracking_sigma: 0.5, air_time_threshold: 0.5 }
    }
}

/// The whole locomotion training config (`assets/train/locomotion.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocomotionConfig {
    /// Env.
    #[serde(default)]
    pub env: LocomotionEnvConfig,
    /// Reward parameters.
    #[serde(default)]
    pub reward_params: LocomotionRewardParams,
    /// Rewards, randomisation, PPO, run.
    #[serde(flatten)]
    pub common: Sections,
}

/// What one locomotion step produced, for its reward terms.
pub struct LocomotionStep {
    /// The body's step.
    s: legged::BodyStep,
    /// Each foot's time in the air that ended with this step's touchdown, s.
    air_time: [f64; 4],
    /// Each foot touched down this step.
    first_contact: [bool; 4],
}

impl LocomotionStep {
    fn truth(&self) -> &Truth {
        &self.s.truth
    }
}

/// The reward terms of R^l, in log order, and `is_terminated` (not in the paper's R^l: a penalty on the
/// step that ends in a fall, Isaac Lab's `mdp.is_terminated`) and `joint_pos_limits` (the soft zone of
/// the robot's joint-limit monitor); weight 0 on both gives the paper's sum exactly.
pub const TERMS: &[RewardTerm<LocomotionTask, LocomotionStep>] = &[
    RewardTerm { name: "track_lin_vel_xy_exp", f: |t, x| rewards::track_lin_vel_xy_exp(&x.truth().v_base_b, &t.cmd, t.cfg.reward_params.tracking_sigma) },
    RewardTerm { name: "track_ang_vel_z_exp", f: |t, x| rewards::track_ang_vel_z_exp(&x.truth().w_base_b, &t.cmd, t.cfg.reward_params.tracking_sigma) },
    RewardTerm { name: "feet_air_time", f: |t, x| rewards::feet_air_time(&x.air_time, &x.first_contact, &t.cmd, t.cfg.reward_params.air_time_threshold) },
    RewardTerm { name: "lin_vel_z_l2", f: |_, x| rewards::lin_vel_z_l2(&x.truth().v_base_b) },
    RewardTerm { name: "ang_vel_xy_l2", f: |_, x| rewards::ang_vel_xy_l2(&x.truth().w_base_b) },
    RewardTerm { name: "dof_torques_l2", f: |_, x| rewards::dof_torques_l2(&x.s.tau_rms) },
    RewardTerm { name: "dof_acc_l2", f: |t, x| t.body.dof_acc_l2(&x.s) },
    RewardTerm { name: "action_rate_l2", f: |t, x| t.body.action_rate_l2(&x.s) },
    RewardTerm { name: "flat_orientation_l2", f: |_, x| rewards::flat_orientation_l2(&x.truth().g_proj_b) },
    RewardTerm { name: "is_terminated", f: |_, x| rewards::is_terminated(x.s.terminated) },
    RewardTerm { name: "joint_pos_limits", f: |_, x| legged::monitor_limit_penalty(x.truth()) },
];

/// A command with each component at one end of its range: component i takes `ranges[i][1]` when bit
/// i of `signs` is set, else `ranges[i][0]`.
pub fn saturated_command(ranges: [[f64; 2]; 3], signs: u8) -> [f64; 3] {
    std::array::from_fn(|i| ranges[i][usize::from(signs >> i & 1 == 1)])
}

/// Foot force above which a foot counts as in contact, N.
pub const CONTACT_FORCE_N: f64 = 1.0;

/// One locomotion env.
pub struct LocomotionTask {
    cfg: Arc<LocomotionConfig>,
    reward: WeightedTerms<LocomotionTask, LocomotionStep>,
    body: legged::Body,
    /// Velocity command (v_x, v_y, ω_z), base frame.
    pub cmd: [f64; 3],
    heading: Option<f64>,
    cmd_timer: f64,
    air_time: [f64; 4],
    obs: Vec<f32>,
    /// Observations are noise-free (evaluation).
    pub noiseless: bool,
    /// Disable randomisation (evaluation).
    pub randomize: bool,
}

impl LocomotionTask {
    /// An env on `slope_rad` terrain ascending toward `slope_dir_rad`.
    pub fn new(cfg: Arc<LocomotionConfig>, slope_rad: f64, slope_dir_rad: f64) -> Result<Self, SimError> {
        let reward = WeightedTerms::new(TERMS, &cfg.common.rewards).map_err(|e| SimError::Model(e.to_string()))?;
        let mut body = legged::Body::new(legged::sloped_world(slope_rad, slope_dir_rad, None)?);
        body.limits_end = cfg.env.terminate_on_joint_limits;
        Ok(Self {
            cfg,
            reward,
            body,
            cmd: [0.0; 3],
            heading: None,
            cmd_timer: 0.0,
            air_time: [0.0; 4],
            obs: vec![0.0; observation::LOCOMOTION_DIM],
            noiseless: false,
            randomize: true,
        })
    }

    /// The envs of a training run: terrains from `env.slopes_deg` in turn, random directions.
    pub fn make_all(cfg: &Arc<LocomotionConfig>, n: usize, rng: &mut impl Rng) -> Result<Vec<Self>, SimError> {
        (0..n)
            .map(|i| {
                let (slope_rad, slope_dir_rad) = legged::env_terrain(&cfg.env.rollout.slopes_deg, i, rng);
                Self::new(cfg.clone(), slope_rad, slope_dir_rad)
            })
            .collect()
    }

    /// The world (evaluation).
    pub fn world(&self) -> &World {
        &self.body.world
    }

    /// Sets a fixed command (evaluation); `None` heading keeps ω_z as given.
    pub fn set_command(&mut self, cmd: [f64; 3]) {
        self.cmd = cmd;
        self.heading = None;
        self.cmd_timer = f64::INFINITY;
    }

    fn sample_command(&mut self, rng: &mut ChaCha8Rng) {
        let e = &self.cfg.env;
        if rng.random_bool(e.standing_fraction.clamp(0.0, 1.0)) {
            self.cmd = [0.0; 3];
            self.heading = None;
        } else if e.saturated_fraction > 0.0 && rng.random_bool(e.saturated_fraction.clamp(0.0, 1.0)) {
            self.cmd = saturated_command([e.lin_vel_x, e.lin_vel_y, e.ang_vel_z], rng.random());
            self.heading = None;
        } else {
            self.cmd = [legged::uniform(rng, e.lin_vel_x), legged::uniform(rng, e.lin_vel_y), legged::uniform(rng, e.ang_vel_z)];
            self.heading = e.heading_command.then(|| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
        }
        self.cmd_timer = e.command_resample_s;
    }

    fn yaw(&self) -> f64 {
        self.body.world.base_rotation().euler_angles().2
    }

    fn refresh_obs(&mut self, truth: &Truth, rng: &mut ChaCha8Rng) {
        let noisy = self.cfg.env.rollout.obs_noise && !self.noiseless;
        let p = self.body.proprio(truth, noisy.then_some(rng));
        self.obs = observation::locomotion(&p, &self.cmd);
    }
}

impl Task for LocomotionTask {
    fn obs_dim(&self) -> usize {
        observation::LOCOMOTION_DIM
    }

    fn act_dim(&self) -> usize {
        NUM_JOINTS
    }

    fn term_names(&self) -> Vec<&'static str> {
        self.reward.names()
    }

    fn reset(&mut self, rng: &mut ChaCha8Rng) {
        self.body.reset(&self.cfg.common.randomization, self.randomize, &go2::LOCOMOTION_DEFAULT_POS, 0.05, rng);
        self.air_time = [0.0; 4];
        self.sample_command(rng);
        let truth = self.body.world.truth();
        self.refresh_obs(&truth, rng);
    }

    fn observe(&self, out: &mut [f32]) {
        out.copy_from_slice(&self.obs);
    }

    fn step(&mut self, raw: &[f32], rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult {
        let dt = go2::POLICY_DT;
        let dr = self.randomize.then_some(&self.cfg.common.randomization);
        let Some(s) = self.body.step(raw, &go2::LOCOMOTION_DEFAULT_POS, dr, rng) else {
            return StepResult::REFUSED;
        };
        let mut air_time = [0.0; 4];
        let mut first_contact = [false; 4];
        for leg in 0..4 {
            let contact = s.truth.foot_force[leg] > CONTACT_FORCE_N;
            if contact {
                if self.air_time[leg] > 0.0 {
                    first_contact[leg] = true;
                    air_time[leg] = self.air_time[leg];
                }
                self.air_time[leg] = 0.0;
            } else {
                self.air_time[leg] += dt;
            }
        }
        let x = LocomotionStep { s, air_time, first_contact };
        let mut reward = self.reward.weigh(self, &x, dt, terms);
        if self.cfg.env.only_positive_rewards {
            reward = reward.max(0.0);
        }
        let s = x.s;
        let timeout = self.body.finish(&s, self.cfg.env.rollout.episode_s);
        self.cmd_timer -= dt;
        if self.cmd_timer <= 0.0 {
            self.sample_command(rng);
        }
        if let Some(heading) = self.heading {
            let r = self.cfg.env.ang_vel_z;
            self.cmd[2] = (0.5 * wrap_angle(heading - self.yaw())).clamp(r[0], r[1]);
        }
        if !s.terminated {
            self.refresh_obs(&s.truth, rng);
        }
        StepResult { reward: reward as f32, terminated: s.terminated, timeout }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn config() -> Arc<LocomotionConfig> {
        let path = crate::sim::scenario::assets_dir().join("train/locomotion.toml");
        Arc::new(crate::train::config::load_toml(&path).unwrap())
    }

    #[test]
    fn saturated_commands_sit_on_the_range_bounds() {
        let r = [[-1.0, 1.0], [-0.5, 0.8], [-1.0, 2.0]];
        assert_eq!(saturated_command(r, 0b000), [-1.0, -0.5, -1.0]);
        assert_eq!(saturated_command(r, 0b011), [1.0, 0.8, -1.0]);
        assert_eq!(saturated_command(r, 0b1111_0100), [-1.0, -0.5, 2.0]);
        // Drawn by an env: every component at a bound, and none when the fraction is 0 (no extra
        // draw then).
        let mut cfg = (*config()).clone();
        cfg.env.saturated_fraction = 1.0;
        let mut task = LocomotionTask::new(Arc::new(cfg), 0.0, 0.0).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..8 {
            task.sample_command(&mut rng);
            assert!(task.cmd.iter().all(|c| c.abs() == 1.0), "{:?}", task.cmd);
        }
        let mut task = LocomotionTask::new(config(), 0.0, 0.0).unwrap();
        task.sample_command(&mut rng);
        assert!(task.cmd.iter().any(|c| c.abs() < 1.0), "{:?}", task.cmd);
    }

    #[test]
    fn zero_action_keeps_standing_without_termination_or_nan() {
        let cfg = config();
        for slope in [0.0f64, 8.0] {
            let mut task = LocomotionTask::new(cfg.clone(), slope.to_radians(), 0.7).unwrap();
            task.randomize = false;
            let mut rng = ChaCha8Rng::seed_from_u64(4);
            task.reset(&mut rng);
            let mut terms = vec![0.0f32; TERMS.len()];
            let mut obs = vec![0.0f32; task.obs_dim()];
            for k in 0..150 {
                let r = task.step(&[0.0; 12], &mut rng, &mut terms);
                task.observe(&mut obs);
                assert!(r.reward.is_finite() && obs.iter().all(|v| v.is_finite()), "NaN at step {k}");
                assert!(!r.terminated, "slope {slope}: terminated at step {k}: {:?}", task.world().truth().p_base_w);
            }
            // The height observation sits where the loco gains hold the trunk (sagging below the stand).
            assert!((0.18..0.34).contains(&obs[6]), "height {}", obs[6]);
        }
    }
}
