//! The navigation task (paper III-A "Navigation Policy", IV-A; go2-facts.md §1.7): reach a planar
//! base pose (goal x, y ∈ [−3, 3] m around the start, heading ∈ [−π, π)) with a FROZEN locomotion
//! policy underneath. Observation 10-D (base lin vel 3 · projected gravity 3 · pose command 4 = goal
//! x, y, z and heading in the base's heading frame); action 3 → velocity command `clip(0.25 · a, ±1)`
//! as go2_rl_ws' `rl_nav_commands.py` sends it; 12.5 Hz (4 locomotion steps of 50 Hz per step, the
//! deployed node runs at 12 Hz); reward R^n; falls end the episode (`train::legged`).
//!
//! # R^n
//! R^n = c_t ((1 − tanh(‖p_g‖/σ₁)) + (1 − tanh(‖p_g‖/σ₂))) + c_o |ω^z_g|, the paper's eq. with the
//! σ's in `[reward_params]` and the c's in `[rewards]` (`position_tracking_tanh`, `yaw_command_l1`).
//! Two terms that are not in the printed R^n sit beside them, each with its own weight (0 gives the
//! paper's sum exactly):
//! * `heading_command_error_abs` = |ψ_g|, the heading part of the pose command. The paper calls
//!   R_w^n "orientation tracking" but prints a penalty on the commanded yaw *rate*, which never
//!   rewards reaching the goal heading; Isaac Lab's navigation env (whose two tanh σ's, 2.0 and
//!   0.2, the paper's form matches) penalises |ψ_g| under that name. Kept apart so either reading
//!   can be trained.
//! * `is_terminated`: 1 on the step that ends in a fall (Isaac Lab's termination penalty).
//! * `command_speed_excess_l2` = (max(0, ‖(v_x, v_y)‖ − v_soft))², the commanded planar speed beyond
//!   `speed_soft_mps`. Not in the paper: the locomotion policy beneath falls on an 8° slope under
//!   commands near the ±1 m/s bound more often than under slower ones, so the navigation policy is
//!   taught to stay below it itself.
//!
//! # The frozen locomotion policy
//! Loaded once per run (`[locomotion] onnx`, the paper's 49-D layout) and shared by every env
//! through an `Arc`; each env runs it on its own observation (`OnnxPolicy::run`, batch 1) inside the
//! rayon step of `VecEnv`. `VecEnv` steps envs independently, so batching across envs would need a
//! lock-step barrier in the middle of `Task::step`; `batched_inference_cost` below measures what
//! batching would save (see the report in the module's test).

use std::path::PathBuf;
use std::sync::Arc;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::config::{ConfigError, Rollout, RolloutDefaults, Sections};
use super::env::{StepResult, Task};
use super::legged;
use super::rewards;
use super::terms::{RewardTerm, WeightedTerms};
use crate::go2::{self, NUM_JOINTS};
use crate::policy::driver::LocomotionDriver;
use crate::policy::observation;
use crate::policy::onnx::{OnnxPolicy, PolicyError};
use crate::sim::randomization::DomainRandomization;
use crate::sim::scenario::{assets_dir, wrap_angle};
use crate::sim::{SimError, Truth, World};

pub use crate::policy::navigation::{pose_command_b, velocity_command, ACT_DIM, DECIMATION as NAV_DECIMATION, DT as NAV_DT};

/// Errors of building a navigation env.
#[derive(Debug, thiserror::Error)]
pub enum NavigationError {
    /// The world could not be built.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The frozen locomotion policy could not be loaded.
    #[error("frozen locomotion policy: {0}")]
    Policy(#[from] PolicyError),
    /// A config value is unusable.
    #[error("navigation config: {0}")]
    Config(String),
    /// `[rewards]` does not weigh the task's terms.
    #[error("navigation config: {0}")]
    Rewards(#[from] ConfigError),
}

/// The env section of the navigation config.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavigationEnvConfig {
    /// Envs, rollouts (navigation steps), episodes, terrains, observation noise (lin vel ±0.1,
    /// gravity ±0.05 on the navigation observation).
    #[serde(flatten)]
    pub rollout: Rollout<NavigationEnvConfig>,
    /// Goal x offset from the start, world frame, m.
    pub goal_x_m: [f64; 2],
    /// Goal y offset from the start, world frame, m.
    pub goal_y_m: [f64; 2],
    /// Goal heading range, degrees.
    pub goal_heading_deg: [f64; 2],
    /// Base height the goal's z is taken at above the terrain, m (Isaac Lab: the default root height).
    pub nominal_height_m: f64,
    /// Navigation output scale (go2_rl_ws `nav_output_scale`).
    pub action_scale: f64,
    /// Velocity command clip, per component: the bound of every env unless `action_clips` is set, and
    /// the bound the evaluation runs under.
    pub action_clip: f64,
    /// Bounds to train under, crossed with the terrains: env i gets `action_clips[(i / slopes) % len]`, so
    /// every terrain sees every bound (e.g. `[0.6, 1.0]`: the missions' and go2_rl_ws'). Empty: `action_clip`.
    pub action_clips: Vec<f64>,
}

impl Default for NavigationEnvConfig {
    fn default() -> Self {
        Self {
            rollout: Rollout::default(),
            goal_x_m: [-3.0, 3.0],
            goal_y_m: [-3.0, 3.0],
            goal_heading_deg: [-180.0, 180.0],
            nominal_height_m: crate::policy::navigation::NOMINAL_HEIGHT_M,
            action_scale: crate::policy::navigation::OUTPUT_SCALE,
            action_clip: 1.0,
            action_clips: Vec::new(),
        }
    }
}

impl RolloutDefaults for NavigationEnvConfig {
    const NUM_ENVS: usize = 256;
    const STEPS_PER_ENV: usize = 24;
    const EPISODE_S: f64 = 10.0;
    const SLOPES_DEG: &'static [f64] = &[0.0, 0.0, 4.0, 8.0];
}

/// σ's of R_t^n.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavigationRewardParams {
    /// σ₁ (coarse), m.
    pub sigma1_m: f64,
    /// σ₂ (fine), m.
    pub sigma2_m: f64,
    /// Commanded planar speed above which `command_speed_excess_l2` pays, m/s.
    pub speed_soft_mps: f64,
}

impl Default for NavigationRewardParams {
    fn default() -> Self {
        Self { sigma1_m: 2.0, sigma2_m: 0.2, speed_soft_mps: 0.6 }
    }
}

/// `[locomotion]`: the frozen low-level policy.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrozenLocomotion {
    /// ONNX file (49-D paper layout); relative paths are from the repository root.
    pub onnx: PathBuf,
}

impl Default for FrozenLocomotion {
    fn default() -> Self {
        Self { onnx: PathBuf::from("assets/policies").join(crate::policy::navigation::LOCOMOTION_ONNX) }
    }
}

impl FrozenLocomotion {
    /// The file, resolved: absolute as given, else relative to the repository root.
    pub fn path(&self) -> PathBuf {
        if self.onnx.is_absolute() { self.onnx.clone() } else { assets_dir().join("..").join(&self.onnx) }
    }

    /// Loads and checks it (49 → 12).
    pub fn load(&self) -> Result<OnnxPolicy, PolicyError> {
        OnnxPolicy::load(&self.path(), observation::LOCOMOTION_DIM, NUM_JOINTS)
    }
}

/// The whole navigation training config (`assets/train/navigation.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationConfig {
    /// Env.
    #[serde(default)]
    pub env: NavigationEnvConfig,
    /// σ's.
    #[serde(default)]
    pub reward_params: NavigationRewardParams,
    /// The frozen locomotion policy.
    #[serde(default)]
    pub locomotion: FrozenLocomotion,
    /// Rewards, randomisation (body, friction, pushes), PPO, run.
    #[serde(flatten)]
    pub common: Sections,
}

impl NavigationConfig {
    /// Checks the values a typo could make unusable.
    pub fn validate(&self) -> Result<(), NavigationError> {
        let e = &self.env;
        let bad = |what: &str| Err(NavigationError::Config(what.to_string()));
        if e.rollout.num_envs == 0 || e.rollout.steps_per_env == 0 {
            return bad("env.num_envs and env.steps_per_env must be positive");
        }
        if !(e.rollout.episode_s.is_finite() && e.rollout.episode_s > NAV_DT) {
            return bad("env.episode_s must be longer than one navigation step (0.08 s)");
        }
        for (k, r) in [("env.goal_x_m", e.goal_x_m), ("env.goal_y_m", e.goal_y_m), ("env.goal_heading_deg", e.goal_heading_deg)] {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                return Err(NavigationError::Config(format!("{k} must be [min, max] with min ≤ max")));
            }
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(positive(e.action_scale) && positive(e.action_clip) && e.action_clips.iter().all(|&c| positive(c))) {
            return bad("env.action_scale, env.action_clip and each of env.action_clips must be positive");
        }
        // The missions drive the trained policy by the deployed contract (`policy::navigation`).
        let deployed = [("env.action_scale", e.action_scale, crate::policy::navigation::OUTPUT_SCALE), ("env.nominal_height_m", e.nominal_height_m, crate::policy::navigation::NOMINAL_HEIGHT_M)];
        for (k, v, d) in deployed {
            if v != d {
                return Err(NavigationError::Config(format!("{k} = {v}: the deployed navigation policy is driven with {d} (policy::navigation); a policy trained otherwise would be driven wrongly")));
            }
        }
        let p = &self.reward_params;
        if !(p.sigma1_m > 0.0 && p.sigma2_m > 0.0) {
            return bad("reward_params.sigma1_m and sigma2_m must be positive");
        }
        if !(p.speed_soft_mps.is_finite() && p.speed_soft_mps >= 0.0) {
            return bad("reward_params.speed_soft_mps must be finite and not negative");
        }
        self.common.rewards.resolve(&super::terms::names(TERMS))?;
        Ok(())
    }
}

/// What one navigation step produced, for its reward terms.
pub struct NavigationStep {
    /// The pose command after the step (base heading frame).
    pose: [f64; 4],
    /// The step ended in a fall.
    terminated: bool,
}

/// The reward terms in log order: R^n's two (`position_tracking_tanh` = the bracket of R_t^n,
/// `yaw_command_l1` = |ω^z_g|), then `heading_command_error_abs`, `is_terminated` and
/// `command_speed_excess_l2` (see the module comment; weight 0 gives the paper's R^n).
pub const TERMS: &[RewardTerm<NavigationTask, NavigationStep>] = &[
    RewardTerm { name: "position_tracking_tanh", f: |t, x| rewards::position_tracking_tanh(&[x.pose[0], x.pose[1]], t.cfg.reward_params.sigma1_m, t.cfg.reward_params.sigma2_m) },
    RewardTerm { name: "yaw_command_l1", f: |t, _| rewards::yaw_command_l1(&t.cmd) },
    RewardTerm { name: "heading_command_error_abs", f: |_, x| heading_command_error_abs(&x.pose) },
    RewardTerm { name: "is_terminated", f: |_, x| rewards::is_terminated(x.terminated) },
    RewardTerm { name: "command_speed_excess_l2", f: |t, _| command_speed_excess_l2(&t.cmd, t.cfg.reward_params.speed_soft_mps) },
];

/// (max(0, ‖(v_x, v_y)‖ − `soft_mps`))²: the commanded planar speed beyond `soft_mps`, (m/s)².
pub fn command_speed_excess_l2(cmd: &[f64; 3], soft_mps: f64) -> f64 {
    (cmd[0].hypot(cmd[1]) - soft_mps).max(0.0).powi(2)
}

/// |ψ_g|: the heading part of the pose command, rad (Isaac Lab `heading_command_error_abs`). Kept
/// here, next to the only task that uses it.
pub fn heading_command_error_abs(pose_command_b: &[f64; 4]) -> f64 {
    pose_command_b[3].abs()
}

/// The command bound of training env `i`: `action_clips` crossed with `slopes_deg` (each run of
/// `slopes_deg.len()` envs shares one bound, so every terrain trains under every bound), or
/// `action_clip` when `action_clips` is empty.
pub fn env_action_clip(env: &NavigationEnvConfig, i: usize) -> f64 {
    match env.action_clips.len() {
        0 => env.action_clip,
        n => env.action_clips[(i / env.rollout.slopes_deg.len().max(1)) % n],
    }
}

/// The 10-D navigation observation from ground truth.
pub fn observe(truth: &Truth, yaw: f64, p_goal_w: &[f64; 3], heading_goal_w: f64) -> Vec<f32> {
    crate::policy::navigation::observe(&truth.v_base_b, &truth.g_proj_b, &truth.p_base_w, yaw, p_goal_w, heading_goal_w)
}

/// One 50 Hz step of the frozen locomotion policy under `cmd`: observation, inference, PD at the
/// physics rate. Returns false when the policy failed or gave an unusable action.
fn walk(walker: &mut LocomotionDriver, policy: &OnnxPolicy, world: &mut World, cmd: &[f64; 3], dr: Option<&DomainRandomization>, rng: &mut ChaCha8Rng) -> bool {
    let truth = world.truth();
    let obs = walker.observation(world, &truth, cmd);
    let Ok(raw) = policy.run(&obs) else { return false };
    let Ok(targets) = walker.targets(&raw) else { return false };
    legged::step_pd(world, targets, go2::GAINS_LOCO, dr, rng);
    true
}

/// One navigation env.
pub struct NavigationTask {
    cfg: Arc<NavigationConfig>,
    reward: WeightedTerms<NavigationTask, NavigationStep>,
    policy: Arc<OnnxPolicy>,
    world: World,
    walker: LocomotionDriver,
    /// Goal, world frame (z at the nominal height above the terrain there), m.
    pub p_goal_w: [f64; 3],
    /// Goal heading, world frame, rad.
    pub heading_goal_w: f64,
    /// The velocity command in force, base frame.
    pub cmd: [f64; 3],
    /// This env's bound on each velocity command component (`env.action_clip`, or its share of
    /// `env.action_clips` in training).
    pub action_clip: f64,
    t: f64,
    obs: Vec<f32>,
    /// Observations are noise-free (evaluation).
    pub noiseless: bool,
    /// Disable randomisation (evaluation).
    pub randomize: bool,
}

impl NavigationTask {
    /// An env on `slope_rad` terrain ascending toward `slope_dir_rad`, driving `policy`.
    pub fn new(cfg: Arc<NavigationConfig>, policy: Arc<OnnxPolicy>, slope_rad: f64, slope_dir_rad: f64) -> Result<Self, NavigationError> {
        let reward = WeightedTerms::new(TERMS, &cfg.common.rewards)?;
        let world = legged::sloped_world(slope_rad, slope_dir_rad, None)?;
        let action_clip = cfg.env.action_clip;
        Ok(Self {
            cfg,
            reward,
            policy,
            world,
            walker: LocomotionDriver::default(),
            p_goal_w: [0.0; 3],
            heading_goal_w: 0.0,
            cmd: [0.0; 3],
            action_clip,
            t: 0.0,
            obs: vec![0.0; observation::NAVIGATION_DIM],
            noiseless: false,
            randomize: true,
        })
    }

    /// The envs of a training run: terrains from `env.slopes_deg` in turn, random directions, one
    /// locomotion policy shared by all.
    pub fn make_all(cfg: &Arc<NavigationConfig>, n: usize, rng: &mut impl Rng) -> Result<Vec<Self>, NavigationError> {
        cfg.validate()?;
        let policy = Arc::new(cfg.locomotion.load()?);
        (0..n)
            .map(|i| {
                let (slope_rad, slope_dir_rad) = legged::env_terrain(&cfg.env.rollout.slopes_deg, i, rng);
                let mut task = Self::new(cfg.clone(), policy.clone(), slope_rad, slope_dir_rad)?;
                task.action_clip = env_action_clip(&cfg.env, i);
                Ok(task)
            })
            .collect()
    }

    /// The world (evaluation).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Base yaw, rad.
    pub fn yaw(&self) -> f64 {
        self.world.base_rotation().euler_angles().2
    }

    /// Elapsed episode time, s.
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// Sets the goal to `xy_w` (world) with heading `heading_w` (evaluation, after a reset).
    pub fn set_goal(&mut self, xy_w: [f64; 2], heading_w: f64) {
        let z = self.world.spec.ground_height(xy_w[0], xy_w[1]) + self.cfg.env.nominal_height_m;
        self.p_goal_w = [xy_w[0], xy_w[1], z];
        self.heading_goal_w = wrap_angle(heading_w);
        let truth = self.world.truth();
        self.obs = observe(&truth, self.yaw(), &self.p_goal_w, self.heading_goal_w);
    }

    /// The pose command now (base heading frame).
    pub fn pose_command(&self) -> [f64; 4] {
        pose_command_b(&self.world.truth().p_base_w, self.yaw(), &self.p_goal_w, self.heading_goal_w)
    }

    fn refresh_obs(&mut self, truth: &Truth, rng: &mut ChaCha8Rng) {
        let mut o = observe(truth, self.yaw(), &self.p_goal_w, self.heading_goal_w);
        if self.cfg.env.rollout.obs_noise && !self.noiseless {
            for (i, v) in o.iter_mut().take(6).enumerate() {
                let b = if i < 3 { 0.1 } else { 0.05 };
                *v += rng.random_range(-b..b) as f32;
            }
        }
        self.obs = o;
    }
}

impl Task for NavigationTask {
    fn obs_dim(&self) -> usize {
        observation::NAVIGATION_DIM
    }

    fn act_dim(&self) -> usize {
        ACT_DIM
    }

    fn term_names(&self) -> Vec<&'static str> {
        self.reward.names()
    }

    fn reset(&mut self, rng: &mut ChaCha8Rng) {
        legged::reset_robot(&mut self.world, &self.cfg.common.randomization, self.randomize, &go2::LOCOMOTION_DEFAULT_POS, 0.05, rng);
        self.walker.reset();
        self.t = 0.0;
        self.cmd = [0.0; 3];
        let e = &self.cfg.env;
        let p0 = self.world.truth().p_base_w;
        let (gx, gy) = (p0[0] + legged::uniform(rng, e.goal_x_m), p0[1] + legged::uniform(rng, e.goal_y_m));
        let heading = legged::uniform(rng, e.goal_heading_deg).to_radians();
        self.set_goal([gx, gy], heading);
        let truth = self.world.truth();
        self.refresh_obs(&truth, rng);
    }

    fn observe(&self, out: &mut [f32]) {
        out.copy_from_slice(&self.obs);
    }

    fn step(&mut self, raw: &[f32], rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult {
        let e = &self.cfg.env;
        self.cmd = velocity_command(raw, e.action_scale, self.action_clip);
        let dr = self.randomize.then_some(&self.cfg.common.randomization);
        let mut ok = true;
        let mut terminated = false;
        let mut truth = self.world.truth();
        for _ in 0..NAV_DECIMATION {
            ok &= walk(&mut self.walker, &self.policy, &mut self.world, &self.cmd, dr, rng);
            truth = self.world.truth();
            if !ok || crate::sim::fall::fallen(&self.world, &truth) {
                terminated = true;
                break;
            }
        }
        let x = NavigationStep { pose: pose_command_b(&truth.p_base_w, self.yaw(), &self.p_goal_w, self.heading_goal_w), terminated };
        // Isaac Lab's scaling, by the navigation step (not the 50 Hz policy dt).
        let reward = self.reward.weigh(self, &x, NAV_DT, terms);
        self.t += NAV_DT;
        let timeout = self.t >= e.rollout.episode_s - 1e-9;
        if !terminated {
            self.refresh_obs(&truth, rng);
        }
        StepResult { reward: reward as f32, terminated, timeout }
    }
}

/// Seconds per call of `policy` on `batch` observations at once and one at a time, each averaged
/// over `reps` calls (what batching the frozen policy across envs would save).
pub fn batched_inference_cost(policy: &OnnxPolicy, batch: usize, reps: usize) -> Result<(f64, f64), PolicyError> {
    let obs = vec![0.05f32; batch * policy.obs_dim];
    policy.run_batch(&obs, batch)?;
    let t = std::time::Instant::now();
    for _ in 0..reps {
        std::hint::black_box(policy.run_batch(&obs, batch)?);
    }
    let batched = t.elapsed().as_secs_f64() / reps as f64;
    let t = std::time::Instant::now();
    for _ in 0..reps {
        for row in obs.chunks_exact(policy.obs_dim) {
            std::hint::black_box(policy.run(row)?);
        }
    }
    Ok((batched, t.elapsed().as_secs_f64() / reps as f64))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn config() -> Arc<NavigationConfig> {
        let path = assets_dir().join("train/navigation.toml");
        Arc::new(crate::train::config::load_toml(&path).unwrap())
    }

    #[test]
    fn shipped_config_parses_and_is_the_papers_reward() {
        let cfg = config();
        cfg.validate().unwrap();
        let w = WeightedTerms::new(TERMS, &cfg.common.rewards).unwrap();
        assert!(w.weight("position_tracking_tanh").unwrap() > 0.0, "position tracking must pay");
        assert!(w.weight("yaw_command_l1").unwrap() < 0.0, "the yaw command is a penalty");
        assert_eq!((cfg.reward_params.sigma1_m, cfg.reward_params.sigma2_m), (2.0, 0.2));
        assert_eq!(cfg.env.goal_x_m, [-3.0, 3.0]);
    }

    #[test]
    fn the_speed_excess_pays_only_above_the_soft_speed() {
        // (0.6, 0.8) m/s is 1.0 m/s: 0.4 over 0.6, squared 0.16; 0.3 m/s and any yaw rate pay nothing.
        assert!((command_speed_excess_l2(&[0.6, 0.8, 1.0], 0.6) - 0.16).abs() < 1e-12);
        assert_eq!(command_speed_excess_l2(&[0.3, 0.0, 1.0], 0.6), 0.0);
        assert_eq!(command_speed_excess_l2(&[0.0, -0.6, 0.0], 0.6), 0.0);
    }

    #[test]
    fn action_clips_cross_the_terrains() {
        let mut env = NavigationEnvConfig::default();
        assert_eq!(env.rollout.slopes_deg.len(), 4);
        assert_eq!((0..8).map(|i| env_action_clip(&env, i)).collect::<Vec<_>>(), vec![1.0; 8]);
        env.action_clips = vec![0.6, 1.0];
        // Envs 0–3 (0°, 0°, 4°, 8°) under 0.6, envs 4–7 (the same terrains) under 1.0, then again.
        let clips: Vec<f64> = (0..10).map(|i| env_action_clip(&env, i)).collect();
        assert_eq!(clips, vec![0.6, 0.6, 0.6, 0.6, 1.0, 1.0, 1.0, 1.0, 0.6, 0.6]);
        env.rollout.slopes_deg.clear();
        assert_eq!(env_action_clip(&env, 3), 1.0);
        let mut cfg = (*config()).clone();
        cfg.env.action_clips = vec![0.6, 0.0];
        assert!(cfg.validate().unwrap_err().to_string().contains("action_clips"));
        // The deployed contract's scale and goal height are not training's to change.
        let mut cfg = (*config()).clone();
        cfg.env.action_scale = 0.5;
        assert!(cfg.validate().unwrap_err().to_string().contains("env.action_scale"));
        let mut cfg = (*config()).clone();
        cfg.env.nominal_height_m = 0.35;
        assert!(cfg.validate().unwrap_err().to_string().contains("nominal_height_m"));
    }

    #[test]
    fn the_heading_term_is_the_pose_commands_heading_error() {
        // A goal to the right of a base facing +x, heading −3 rad.
        let c = pose_command_b(&[0.0; 3], 0.0, &[0.0, -1.0, 0.1], -3.0);
        assert_eq!(heading_command_error_abs(&c), 3.0);
    }

    fn with_policy() -> Option<(Arc<NavigationConfig>, Arc<OnnxPolicy>)> {
        let cfg = config();
        match cfg.locomotion.load() {
            Ok(p) => Some((cfg, Arc::new(p))),
            Err(e) => {
                eprintln!("skipped: {e}");
                None
            }
        }
    }

    #[test]
    fn zero_action_stands_still_and_the_reward_follows_the_distance() {
        let Some((cfg, policy)) = with_policy() else { return };
        let mut task = NavigationTask::new(cfg.clone(), policy, 4f64.to_radians(), 0.3).unwrap();
        task.randomize = false;
        task.noiseless = true;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        task.reset(&mut rng);
        let p0 = task.world().truth().p_base_w;
        // A goal 0.5 m ahead pays more than one 2.5 m ahead, per step, with the same (zero) command.
        let mut terms = vec![0.0f32; TERMS.len()];
        let mut obs = vec![0.0f32; task.obs_dim()];
        task.set_goal([p0[0] + 2.5 * task.yaw().cos(), p0[1] + 2.5 * task.yaw().sin()], task.yaw());
        let far = task.step(&[0.0; 3], &mut rng, &mut terms);
        let p = task.world().truth().p_base_w;
        task.set_goal([p[0] + 0.5 * task.yaw().cos(), p[1] + 0.5 * task.yaw().sin()], task.yaw());
        let near = task.step(&[0.0; 3], &mut rng, &mut terms);
        assert!(near.reward > far.reward, "near {} far {}", near.reward, far.reward);
        for k in 0..60 {
            let r = task.step(&[0.0; 3], &mut rng, &mut terms);
            task.observe(&mut obs);
            assert!(r.reward.is_finite() && obs.iter().all(|v| v.is_finite()), "NaN at step {k}");
            assert!(!r.terminated, "fell at step {k}");
        }
        // 62 steps of 0.08 s.
        assert!((task.time_s() - 62.0 * NAV_DT).abs() < 1e-9);
        // The observation's pose command is the task's, in the base heading frame.
        let pc = task.pose_command();
        assert!((obs[6] as f64 - pc[0]).abs() < 1e-5 && (obs[9] as f64 - pc[3]).abs() < 1e-5, "{obs:?} vs {pc:?}");
        // The yaw-command penalty sees the command, and is zero for a zero action.
        assert_eq!(terms[1], 0.0);
        let r = task.step(&[0.0, 0.0, 4.0], &mut rng, &mut terms);
        assert!(terms[1] < 0.0 && r.reward.is_finite(), "{terms:?}");
    }

    /// Prints what batching the frozen locomotion policy would save (run with --nocapture).
    #[test]
    fn batched_and_single_inference_agree_and_are_timed() {
        let Some((_, policy)) = with_policy() else { return };
        let (batched, single) = batched_inference_cost(&policy, 64, 5).unwrap();
        eprintln!("locomotion policy, 64 observations: batched {:.1} µs, one at a time {:.1} µs", batched * 1e6, single * 1e6);
        let obs: Vec<f32> = (0..3 * 49).map(|i| (i as f32 * 0.37).sin()).collect();
        let b = policy.run_batch(&obs, 3).unwrap();
        for r in 0..3 {
            let one = policy.run(&obs[r * 49..(r + 1) * 49]).unwrap();
            for j in 0..12 {
                assert!((b[r * 12 + j] - one[j]).abs() < 1e-4);
            }
        }
    }
}
