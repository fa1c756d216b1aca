//! The pedipulation task (paper III-A "Pedipulation Policy", IV-A; issue "Policies II"): the
//! front-right foot follows a target given in the command frame (`policy::foot_target`) while the
//! other three legs keep the base still, with the 53-D observation, 12 joint targets at 50 Hz, the
//! reward R^p and the paper's randomisation.
//!
//! Targets come in segments: static targets drawn from the paper's box and held for a while, and
//! moving targets along Algorithm-2 splines (home → push point → offset → home, as the executor
//! runs them), both clamped into `COMMAND_BOX`. A share of the envs carries a rock that is put in
//! front of the foot in part of the episodes, so the policy learns to push against contact.
//!
//! The config lives in [`config`], the rock's geometry in [`rock`] (the evaluation's too) and the
//! critic's privileged observations in [`privileged`]; this file holds the task and its reward table.

pub mod config;
pub mod privileged;
pub mod rock;

use std::sync::Arc;

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::env::{StepResult, Task};
use super::legged;
use super::rewards;
use super::terms::{RewardTerm, WeightedTerms};
use crate::affordance::spline::PushSpline;
use crate::go2::reach::FrontRightReach;
use crate::go2::{self, NUM_JOINTS};
use crate::policy::foot_target::{self, COMMAND_BOX, IDENTITY_QUAT, PAPER_BOX};
use crate::policy::observation;
use crate::sim::rock::RockSpec;
use crate::sim::{SimError, Truth, World};

pub use config::{PedipulationConfig, PedipulationEnvConfig, PedipulationRewardParams};
pub use privileged::{PrivilegedInputs, RockTruth, PRIVILEGED_DIM};
pub use rock::ContactHeight;

/// What one pedipulation step produced, for its reward terms.
pub struct PedipulationStep {
    /// The body's step.
    s: legged::BodyStep,
    /// The front-right foot, command frame, m.
    foot_c: [f64; 3],
    /// The foot's distance to the command in force, m.
    d: f64,
}

impl PedipulationStep {
    fn truth(&self) -> &Truth {
        &self.s.truth
    }
}

/// The reward terms of R^p in log order, then ten that are not in R^p: `is_terminated` (see the
/// locomotion task), `base_height_l2` (posture), `joint_pos_limits` (the soft zone of the robot's
/// joint-limit monitor), `base_drift_l2` (the base stays where the command found it), `feet_slide`
/// (no foot slides along the ground), `foot_height_l1` (the foot's height error on its own),
/// `foot_grounded` (the front-right foot stands on the ground away from its target), `rock_push`
/// (the leg pushes the rock away from the foot), `base_turn_l2` (the base keeps the heading the
/// command found it at) and `rock_touch` (the leg hits the rock with paper V's touch force); weight
/// 0 on these gives the paper's sum.
pub const TERMS: &[RewardTerm<PedipulationTask, PedipulationStep>] = &[
    RewardTerm { name: "foot_bonus", f: |t, x| rewards::foot_bonus(x.d, t.time_in_range, t.cfg.reward_params.delta_ee_m, t.cfg.reward_params.t_min_s) },
    RewardTerm { name: "foot_tracking", f: |t, x| rewards::foot_tracking(x.d, t.cfg.reward_params.sigma_ee_m) },
    RewardTerm { name: "lin_vel_l2", f: |_, x| rewards::lin_vel_l2(&x.truth().v_base_b) },
    RewardTerm { name: "ang_vel_l2", f: |_, x| rewards::ang_vel_l2(&x.truth().w_base_b) },
    RewardTerm { name: "dof_torques_l2", f: |_, x| rewards::dof_torques_l2(&x.s.tau_rms) },
    RewardTerm { name: "dof_acc_l2", f: |t, x| t.body.dof_acc_l2(&x.s) },
    RewardTerm { name: "action_rate_l2", f: |t, x| t.body.action_rate_l2(&x.s) },
    RewardTerm { name: "is_terminated", f: |_, x| rewards::is_terminated(x.s.terminated) },
    RewardTerm { name: "base_height_l2", f: |t, x| rewards::base_height_l2(t.base_height_m(x.truth()), t.cfg.reward_params.base_height_target_m) },
    RewardTerm { name: "joint_pos_limits", f: |_, x| legged::monitor_limit_penalty(x.truth()) },
    RewardTerm { name: "base_drift_l2", f: |t, x| rewards::base_drift_l2(&x.truth().p_base_w, &[t.anchor.0[0], t.anchor.0[1]]) },
    RewardTerm { name: "feet_slide", f: |t, x| t.body.feet_slide(x.truth()) },
    RewardTerm { name: "foot_height_l1", f: |t, x| rewards::foot_height_l1(x.foot_c[2], t.target_c[2]) },
    RewardTerm { name: "foot_grounded", f: |t, x| rewards::foot_grounded(legged::bears_on_terrain(x.truth(), go2::FR_FOOT), x.d, t.cfg.reward_params.delta_ee_m) },
    RewardTerm { name: "rock_push", f: |t, x| rock_push(x.truth(), t.cfg.reward_params.rock_push_cap_n) },
    RewardTerm { name: "base_turn_l2", f: |t, _| rewards::base_turn_l2(t.yaw(), t.anchor.1) },
    RewardTerm { name: "rock_touch", f: |t, x| rewards::rock_touch(x.s.fr_rock_step_peak_n, t.cfg.reward_params.rock_touch_force_n) },
];

/// `rock_push` of a step: the front-right leg's push on the rock, 0 without a rock.
fn rock_push(truth: &Truth, cap_n: f64) -> f64 {
    truth.p_rock_w.map_or(0.0, |p_rock_w| rewards::rock_push(&truth.fr_rock_force_w, &truth.p_feet_w[go2::FR_FOOT], &p_rock_w, cap_n))
}

/// Draws of a free push point before the best of them is taken, in reach or not.
pub const PUSH_DRAWS: usize = 100;
/// A command counts as reachable when its floor ([`PedipulationTask::reach_floor`]) is at most this, m.
pub const REACHABLE_M: f64 = 0.005;

/// A start pose with the front-right foot lifted, SDK order, rad: the pedipulation default with the
/// FR thigh at 0.3 and calf at −1.6 rad, which puts that foot about 0.15 m ahead of and 0.05 m
/// above where it stands (planar two-link leg, 0.213 m links).
pub const LIFTED_START_POS: [f64; NUM_JOINTS] = {
    let mut q = go2::PEDIPULATION_DEFAULT_POS;
    q[1] = 0.3;
    q[2] = -1.6;
    q
};

/// A stretch of the command schedule.
#[derive(Debug, Clone)]
pub enum Segment {
    /// Hold a fixed target (command frame) for `duration_s`.
    Hold {
        /// Target, command frame, m.
        target: [f64; 3],
        /// Duration, s.
        duration_s: f64,
    },
    /// Follow an Algorithm-2 spline from its start.
    Spline(PushSpline),
}

impl Segment {
    fn duration_s(&self) -> f64 {
        match self {
            Segment::Hold { duration_s, .. } => *duration_s,
            Segment::Spline(s) => s.duration_s(),
        }
    }

    /// The raw target `t` seconds into the segment (before clamping).
    fn target(&self, t: f64) -> [f64; 3] {
        match self {
            Segment::Hold { target, .. } => *target,
            Segment::Spline(s) => s.at(t).into(),
        }
    }
}

/// One pedipulation env.
pub struct PedipulationTask {
    cfg: Arc<PedipulationConfig>,
    reward: WeightedTerms<PedipulationTask, PedipulationStep>,
    body: legged::Body,
    has_rock: bool,
    /// Schedule of the episode; the front one runs.
    schedule: std::collections::VecDeque<Segment>,
    seg_t: f64,
    /// Scripted schedules are not refilled at random (evaluation).
    scripted: bool,
    /// Command in force (command frame, clamped).
    pub target_c: [f64; 3],
    /// The command had to be clamped.
    pub target_clamped: bool,
    time_in_range: f64,
    /// Base pose (position, yaw, terrain height under it) when the running segment began: the anchor
    /// of `base_drift_l2` and `base_turn_l2`, and the pose a spline held in the world is fixed at.
    anchor: foot_target::CommandPose,
    obs: Vec<f32>,
    /// The critic's privileged observations ([`privileged::privileged`]; empty unless `privileged_critic`).
    priv_obs: Vec<f32>,
    /// Rock centroid at the episode start, world frame.
    pub rock_start_w: Option<[f64; 3]>,
    /// The rock was put in front of the foot this episode.
    rock_in_front: bool,
    /// Observations are noise-free (evaluation).
    pub noiseless: bool,
    /// Disable randomisation (evaluation).
    pub randomize: bool,
}

impl PedipulationTask {
    /// An env on `slope_rad` terrain ascending toward `slope_dir_rad`, with a rock when `rock` is given.
    pub fn new(cfg: Arc<PedipulationConfig>, slope_rad: f64, slope_dir_rad: f64, rock: Option<RockSpec>) -> Result<Self, SimError> {
        let reward = WeightedTerms::new(TERMS, &cfg.common.rewards).map_err(|e| SimError::Model(e.to_string()))?;
        let has_rock = rock.is_some();
        let mut body = legged::Body::new(legged::sloped_world(slope_rad, slope_dir_rad, rock)?);
        body.limits_end = cfg.env.terminate_on_joint_limits;
        body.step_peak = reward.weight("rock_touch").is_some_and(|w| w != 0.0);
        let priv_dim = if cfg.env.privileged_critic { PRIVILEGED_DIM } else { 0 };
        Ok(Self {
            cfg,
            reward,
            body,
            has_rock,
            schedule: Default::default(),
            seg_t: 0.0,
            scripted: false,
            target_c: foot_target::NEUTRAL,
            target_clamped: false,
            time_in_range: 0.0,
            anchor: ([0.0; 3], 0.0, 0.0),
            obs: vec![0.0; observation::PEDIPULATION_DIM],
            priv_obs: vec![0.0; priv_dim],
            rock_start_w: None,
            rock_in_front: false,
            noiseless: false,
            randomize: true,
        })
    }

    /// The envs of a training run: terrains from `env.slopes_deg` in turn, random directions, rocks in
    /// `rock_env_fraction` of them.
    pub fn make_all(cfg: &Arc<PedipulationConfig>, n: usize, rng: &mut impl Rng) -> Result<Vec<Self>, SimError> {
        let every = if cfg.env.rock_env_fraction > 0.0 { (1.0 / cfg.env.rock_env_fraction).round().max(1.0) as usize } else { usize::MAX };
        (0..n)
            .map(|i| {
                let rock = (i % every == 0).then(|| rock::draw(&cfg.env, rng));
                let (slope_rad, slope_dir_rad) = legged::env_terrain(&cfg.env.rollout.slopes_deg, i, rng);
                Self::new(cfg.clone(), slope_rad, slope_dir_rad, rock)
            })
            .collect()
    }

    /// The world (evaluation).
    pub fn world(&self) -> &World {
        &self.body.world
    }

    /// Whether the trunk or a thigh touching the rock ends the episode (training: yes; the
    /// evaluation counts falls only and turns it off).
    pub fn set_bump_ends(&mut self, on: bool) {
        self.body.bump_ends = on;
    }

    /// Starts tracking the largest FR-leg/rock force over every physics step (evaluation).
    pub fn track_rock_peak(&mut self) {
        self.body.fr_rock_peak_n = Some(0.0);
    }

    /// The largest FR-leg/rock force over the physics steps since the last call (tracking on),
    /// N, and restarts the count; `None` when not tracking.
    pub fn take_rock_peak(&mut self) -> Option<f64> {
        self.body.fr_rock_peak_n.as_mut().map(std::mem::take)
    }

    /// Replaces the random schedule with a fixed one (evaluation); it restarts at the next reset
    /// and the last segment is held once it ends.
    pub fn set_schedule(&mut self, segments: Vec<Segment>) {
        self.schedule = segments.into();
        self.seg_t = 0.0;
        self.scripted = true;
        // The new front segment begins here: a spline held in the world is held where the base is now.
        self.anchor_here();
    }

    /// A point of the running spline's command frame (where the segment began) in the command frame
    /// now, as the command is given: held in the world when `spline_world_max_shift_m` is set and a
    /// spline runs, else unchanged. Not clamped.
    pub fn spline_point_now(&self, p_c: &[f64; 3]) -> [f64; 3] {
        match (self.schedule.front(), self.cfg.env.spline_world_max_shift_m) {
            (Some(Segment::Spline(_)), Some(max_shift_m)) => {
                let t = self.body.world.truth();
                let now = (t.p_base_w, self.yaw(), self.body.world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]));
                foot_target::rebase_bounded(p_c, &self.anchor, &now, max_shift_m)
            }
            _ => *p_c,
        }
    }

    /// The segment running now.
    pub fn segment(&self) -> Option<&Segment> {
        self.schedule.front()
    }

    /// Seconds into the running segment.
    pub fn segment_time(&self) -> f64 {
        self.seg_t
    }

    /// Front-right foot centre in the command frame, m.
    pub fn foot_c(&self, truth: &Truth) -> [f64; 3] {
        rock::foot_c(&self.body.world, truth)
    }

    /// Base yaw, rad.
    pub fn yaw(&self) -> f64 {
        rock::yaw(&self.body.world)
    }

    /// Base height over the terrain under it, m.
    fn base_height_m(&self, truth: &Truth) -> f64 {
        truth.p_base_w[2] - self.body.world.spec.ground_height(truth.p_base_w[0], truth.p_base_w[1])
    }

    /// The least foot error at command `p_c` (command frame) with the trunk where it is now
    /// ([`FrontRightReach::floor_w`]).
    pub fn reach_floor(&self, reach: &FrontRightReach, p_c: &[f64; 3]) -> f64 {
        let world = &self.body.world;
        let t = world.truth();
        let r_wb = world.base_rotation();
        let ground = world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        let p_w = foot_target::command_to_world(p_c, &t.p_base_w, r_wb.euler_angles().2, ground);
        reach.floor_w(&p_w, &t.p_base_w, &r_wb, world.spec.ground_height(p_w[0], p_w[1]), world.spec.slope_rad)
    }

    /// `p_c` raised, where it lies lower, to the lowest the foot's centre can be over the terrain
    /// under it (the sphere's radius above it along the terrain's normal), in the command frame of now.
    pub fn onto_terrain(&self, p_c: &[f64; 3]) -> [f64; 3] {
        let lowest_c = rock::terrain_c(&self.body.world, [p_c[0], p_c[1]]) + go2::reach::FOOT_RADIUS_M / self.body.world.spec.slope_rad.cos();
        [p_c[0], p_c[1], p_c[2].max(lowest_c)]
    }

    /// A push point whose spline stays in reach: `first` when it and its offset point (clamped, as
    /// commanded) lie in the leg's reach from where the trunk is now (floors ≤ [`REACHABLE_M`]), else
    /// the best of `first` and up to `draws` points from `draw`.
    pub fn push_in_reach(&self, reach: &FrontRightReach, first: [f64; 3], draws: usize, rng: &mut ChaCha8Rng, mut draw: impl FnMut(&mut ChaCha8Rng) -> [f64; 3]) -> [f64; 3] {
        let offset = self.cfg.spline.offset;
        let floor = |p: &[f64; 3]| {
            let p_offset = COMMAND_BOX.clamp(&std::array::from_fn(|i| p[i] + offset[i])).0;
            self.reach_floor(reach, p).max(self.reach_floor(reach, &p_offset))
        };
        let mut best = (floor(&first), first);
        for _ in 0..draws {
            if best.0 <= REACHABLE_M {
                break;
            }
            let p = draw(rng);
            let f = floor(&p);
            if f < best.0 {
                best = (f, p);
            }
        }
        best.1
    }

    /// A free push point whose spline stays in reach: `first` raised onto the terrain, else the best
    /// of up to [`PUSH_DRAWS`] draws from the command box at heights `z_m`, each raised onto the
    /// terrain ([`Self::push_in_reach`]); the evaluation's rule, and training's with
    /// `free_push_in_reach`.
    pub fn free_push_in_reach<R: rand::distr::uniform::SampleRange<f64> + Clone>(&self, reach: &FrontRightReach, first: [f64; 3], z_m: R, rng: &mut ChaCha8Rng) -> [f64; 3] {
        self.push_in_reach(reach, self.onto_terrain(&first), PUSH_DRAWS, rng, |rng| {
            let mut p = COMMAND_BOX.sample(rng);
            p[2] = rng.random_range(z_m.clone());
            self.onto_terrain(&p)
        })
    }

    fn random_segment(&self, rng: &mut ChaCha8Rng) -> Segment {
        let e = &self.cfg.env;
        if rng.random_bool(e.spline_fraction.clamp(0.0, 1.0)) {
            let mut push = PAPER_BOX.sample(rng);
            push[2] = rng.random_range(e.push_point_z_m[0]..=e.push_point_z_m[1]);
            let mut on_rock = false;
            if self.rock_in_front && rng.random_bool(e.rock_push_fraction.clamp(0.0, 1.0)) {
                let toward_base = e.rock_push_toward_base_fraction > 0.0 && rng.random_bool(e.rock_push_toward_base_fraction.clamp(0.0, 1.0));
                let height = if e.rock_push_on_surface { ContactHeight::OnRock(push[2]) } else { ContactHeight::Command(push[2]) };
                let (world, spline) = (&self.body.world, &self.cfg.spline);
                let surface = if toward_base { rock::surface_toward_base(world, spline, height) } else { rock::surface_toward_foot(world, spline, height) };
                if let Some(p) = surface {
                    push = p;
                    on_rock = true;
                }
            }
            if e.free_push_in_reach && !on_rock {
                push = self.free_push_in_reach(FrontRightReach::shared(), push, e.push_point_z_m[0]..=e.push_point_z_m[1], rng);
            }
            let s = &self.cfg.spline;
            let duration_s = e.spline_duration_s.map_or(s.duration_s, |[lo, hi]| rng.random_range(lo..=hi));
            match PushSpline::new(&Vector3::from(s.home), &Vector3::from(push), &Vector3::from(s.offset), duration_s, s.z_cap_m) {
                Ok(spline) => return Segment::Spline(spline),
                Err(e) => tracing::warn!("spline refused ({e}); holding a static target"),
            }
        }
        self.static_hold(rng)
    }

    /// A static target from the paper's box, held for a random `static_hold_s`.
    fn static_hold(&self, rng: &mut ChaCha8Rng) -> Segment {
        let e = &self.cfg.env;
        Segment::Hold { target: PAPER_BOX.sample(rng), duration_s: rng.random_range(e.static_hold_s[0]..=e.static_hold_s[1]) }
    }

    fn home_hold(&self, rng: &mut ChaCha8Rng) -> Segment {
        let e = &self.cfg.env;
        Segment::Hold { target: self.cfg.spline.home, duration_s: rng.random_range(e.home_hold_s[0]..=e.home_hold_s[1]) }
    }

    /// Advances the schedule by `dt` and sets the clamped command.
    fn advance_command(&mut self, dt: f64, rng: &mut ChaCha8Rng) {
        self.seg_t += dt;
        while let Some(seg) = self.schedule.front() {
            if self.seg_t < seg.duration_s() || (self.scripted && self.schedule.len() == 1) {
                break;
            }
            self.seg_t -= seg.duration_s();
            let was_spline = matches!(seg, Segment::Spline(_));
            self.schedule.pop_front();
            self.anchor_here();
            if !self.scripted && self.schedule.is_empty() {
                let next = if was_spline { self.home_hold(rng) } else { self.random_segment(rng) };
                self.schedule.push_back(next);
            }
        }
        if self.schedule.is_empty() {
            let next = self.random_segment(rng);
            self.schedule.push_back(next);
        }
        // A spline is held in the world at the pose it began at when so configured, as the missions hold it.
        let raw = match self.schedule.front() {
            Some(seg) => self.spline_point_now(&seg.target(self.seg_t)),
            None => foot_target::NEUTRAL,
        };
        (self.target_c, self.target_clamped) = COMMAND_BOX.clamp(&raw);
    }

    fn place_rock(&mut self, rng: &mut ChaCha8Rng) {
        self.rock_in_front = false;
        if !self.has_rock {
            self.rock_start_w = None;
            return;
        }
        let e = &self.cfg.env;
        let truth = self.body.world.truth();
        let yaw = self.yaw();
        self.rock_in_front = rng.random_bool(e.rock_in_front_fraction.clamp(0.0, 1.0));
        let xy = if self.rock_in_front {
            let mut ahead = rng.random_range(e.rock_ahead_m[0]..=e.rock_ahead_m[1]);
            let side = rng.random_range(e.rock_side_m[0]..=e.rock_side_m[1]);
            if let (Some(clearance), Some(spec)) = (e.rock_foot_clearance_m, self.body.world.spec.rock.as_ref()) {
                let foot_c = self.foot_c(&truth);
                ahead = rock::ahead_clear_of_foot([ahead, side], spec.footprint_radius(), [foot_c[0], foot_c[1]], clearance);
            }
            let p = foot_target::command_to_world(&[ahead, side, 0.0], &truth.p_base_w, yaw, 0.0);
            [p[0], p[1]]
        } else {
            let a = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            [truth.p_base_w[0] + 6.0 * a.cos(), truth.p_base_w[1] + 6.0 * a.sin()]
        };
        let rock_yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        rock::rest_at(&mut self.body.world, xy, rock_yaw);
        self.rock_start_w = self.body.world.truth().p_rock_w;
    }

    /// Puts the rock at `xy` (world) with `yaw`, resting on the terrain (evaluation).
    pub fn put_rock(&mut self, xy: [f64; 2], yaw: f64) -> bool {
        if !rock::rest_at(&mut self.body.world, xy, yaw) {
            return false;
        }
        self.rock_start_w = self.body.world.truth().p_rock_w;
        self.rock_in_front = true;
        true
    }

    /// The base's position now becomes `base_drift_l2`'s anchor.
    fn anchor_here(&mut self) {
        let p = self.body.world.truth().p_base_w;
        self.anchor = (p, self.yaw(), self.body.world.spec.ground_height(p[0], p[1]));
    }

    fn refresh_obs(&mut self, truth: &Truth, rng: &mut ChaCha8Rng) {
        let noisy = self.cfg.env.rollout.obs_noise && !self.noiseless;
        let p = self.body.proprio(truth, noisy.then_some(rng));
        self.obs = observation::pedipulation(&p, &self.target_c, &IDENTITY_QUAT);
        if self.cfg.env.privileged_critic {
            self.priv_obs = self.privileged(truth).to_vec();
        }
    }


}

impl Task for PedipulationTask {
    fn obs_dim(&self) -> usize {
        observation::PEDIPULATION_DIM
    }

    fn act_dim(&self) -> usize {
        NUM_JOINTS
    }

    fn term_names(&self) -> Vec<&'static str> {
        self.reward.names()
    }

    fn reset(&mut self, rng: &mut ChaCha8Rng) {
        let e = &self.cfg.env;
        // No draw when lifted starts are off: a config without them draws its episodes as one without the key.
        let lifted = e.start_lifted_fraction > 0.0 && rng.random_bool(e.start_lifted_fraction.min(1.0));
        let pose = if lifted {
            LIFTED_START_POS
        } else if rng.random_bool(e.start_from_default_fraction.clamp(0.0, 1.0)) {
            go2::PEDIPULATION_DEFAULT_POS
        } else {
            e.walking_stand_pos.unwrap_or(go2::LOCOMOTION_DEFAULT_POS)
        };
        self.body.reset(&self.cfg.common.randomization, self.randomize, &pose, e.joint_noise_rad, rng);
        self.place_rock(rng);
        self.time_in_range = 0.0;
        self.seg_t = 0.0;
        self.anchor_here();
        if !self.scripted {
            self.schedule.clear();
            // A lifted start begins with a target off the ground, so the foot is held up, not put down.
            let first = if lifted { self.static_hold(rng) } else { self.home_hold(rng) };
            self.schedule.push_back(first);
        }
        self.advance_command(0.0, rng);
        let truth = self.body.world.truth();
        self.refresh_obs(&truth, rng);
    }

    fn observe(&self, out: &mut [f32]) {
        out.copy_from_slice(&self.obs);
    }

    fn privileged_dim(&self) -> usize {
        self.priv_obs.len()
    }

    fn observe_privileged(&self, out: &mut [f32]) {
        out.copy_from_slice(&self.priv_obs);
    }

    fn step(&mut self, raw: &[f32], rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult {
        let dt = go2::POLICY_DT;
        let dr = self.randomize.then_some(&self.cfg.common.randomization);
        let Some(s) = self.body.step(raw, &go2::PEDIPULATION_DEFAULT_POS, dr, rng) else {
            return StepResult::REFUSED;
        };
        let foot_c = self.foot_c(&s.truth);
        let d = (0..3).map(|i| (foot_c[i] - self.target_c[i]).powi(2)).sum::<f64>().sqrt();
        let p = &self.cfg.reward_params;
        self.time_in_range = rewards::time_in_range(self.time_in_range, d, p.delta_ee_m, dt);
        let x = PedipulationStep { s, foot_c, d };
        let reward = self.reward.weigh(self, &x, dt, terms);
        let s = x.s;
        let timeout = self.body.finish(&s, self.cfg.env.rollout.episode_s);
        self.advance_command(dt, rng);
        if !s.terminated {
            self.refresh_obs(&s.truth, rng);
        }
        StepResult { reward: reward as f32, terminated: s.terminated, timeout }
    }
}


#[cfg(test)]
mod tests {
    use super::*;
    use crate::affordance::spline::PushSplineConfig;
    use rand::SeedableRng;

    #[test]
    fn the_rock_force_peak_is_tracked_only_when_asked_and_restarts_when_taken() {
        let cfg = config::shipped();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let rock = rock::draw(&cfg.env, &mut rng);
        let mut task = PedipulationTask::new(cfg.clone(), 0.0, 0.0, Some(rock)).unwrap();
        task.randomize = false;
        task.reset(&mut rng);
        let mut terms = vec![0.0f32; TERMS.len()];
        let zero = [0.0f32; NUM_JOINTS];
        task.step(&zero, &mut rng, &mut terms);
        assert_eq!(task.take_rock_peak(), None, "training does not track it");
        task.track_rock_peak();
        // A rock put onto the front-right foot: the leg bears on it from the first step.
        let t = task.world().truth();
        let foot = t.p_feet_w[go2::FR_FOOT];
        let yaw = task.world().base_rotation().euler_angles().2;
        assert!(task.put_rock([foot[0] + 0.03 * yaw.cos(), foot[1] + 0.03 * yaw.sin()], 0.0));
        let mut peak: f64 = 0.0;
        let mut instant: f64 = 0.0;
        for _ in 0..10 {
            task.step(&zero, &mut rng, &mut terms);
            instant = instant.max(task.world().truth().fr_rock_force_n);
            peak = peak.max(task.take_rock_peak().unwrap());
        }
        assert!(peak > 0.0 && peak >= instant, "peak {peak} N, policy-rate samples {instant} N");
        assert_eq!(task.take_rock_peak(), Some(0.0), "taking it restarts the count");
    }

    /// A task (no randomisation) with `rock` put 0.03 m ahead of the front-right foot, so the leg
    /// bears on it from the first step.
    fn task_with_rock_at_the_foot(cfg: &PedipulationConfig, rock: RockSpec, rng: &mut ChaCha8Rng) -> PedipulationTask {
        let mut task = PedipulationTask::new(Arc::new(cfg.clone()), 0.0, 0.0, Some(rock)).unwrap();
        task.randomize = false;
        task.reset(rng);
        let t = task.world().truth();
        let (foot, yaw) = (t.p_feet_w[go2::FR_FOOT], task.world().base_rotation().euler_angles().2);
        assert!(task.put_rock([foot[0] + 0.03 * yaw.cos(), foot[1] + 0.03 * yaw.sin()], 0.0));
        task
    }

    #[test]
    fn rock_touch_pays_for_the_legs_peak_force_on_the_rock_over_each_step() {
        let mut cfg = (*config::shipped()).clone();
        assert!(!PedipulationTask::new(Arc::new(cfg.clone()), 0.0, 0.0, None).unwrap().body.step_peak, "off at weight 0");
        cfg.common.rewards.0.insert("rock_touch".into(), 1.0);
        let k = TERMS.iter().position(|t| t.name == "rock_touch").unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let rock = rock::draw(&cfg.env, &mut rng);
        // A leg bearing on the rock meets a threshold of 0.5 N at once; nothing meets 1 MN.
        for (threshold, pays) in [(0.5, true), (1.0e6, false)] {
            cfg.reward_params.rock_touch_force_n = threshold;
            let mut task = task_with_rock_at_the_foot(&cfg, rock.clone(), &mut rng);
            assert!(task.body.step_peak);
            let mut terms = vec![0.0f32; TERMS.len()];
            let mut paid = 0.0;
            for _ in 0..10 {
                task.step(&[0.0f32; NUM_JOINTS], &mut rng, &mut terms);
                paid += f64::from(terms[k]);
            }
            assert_eq!(paid > 0.0, pays, "threshold {threshold} N: paid {paid}");
            assert!(paid <= 10.0 * go2::POLICY_DT + 1e-6, "at most 1 per step, times dt: {paid}");
        }
        // What it pays on is the peak over the step's physics steps, not the force at its end: never
        // below it, and above it in some step while the leg settles against the rock.
        let mut task = task_with_rock_at_the_foot(&cfg, rock, &mut rng);
        let mut above = 0;
        for _ in 0..10 {
            let s = task.body.step(&[0.0f32; NUM_JOINTS], &go2::PEDIPULATION_DEFAULT_POS, None, &mut rng).unwrap();
            assert!(s.fr_rock_step_peak_n >= s.truth.fr_rock_force_n, "peak {} below the end's {}", s.fr_rock_step_peak_n, s.truth.fr_rock_force_n);
            above += usize::from(s.fr_rock_step_peak_n > s.truth.fr_rock_force_n + 1e-6);
        }
        assert!(above > 0, "the step peak never exceeded the end-of-step force: it is not the peak");
    }

    #[test]
    fn with_a_clearance_no_rock_in_front_starts_on_the_front_right_foot() {
        let mut env = PedipulationConfig::clone(&config::shipped());
        env.env.rock_size_m = [0.34, 0.35];
        env.env.rock_ahead_m = [0.25, 0.30];
        env.env.rock_in_front_fraction = 1.0;
        env.env.rock_foot_clearance_m = Some(0.03);
        let cfg = Arc::new(env);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..4 {
            let rock = rock::draw(&cfg.env, &mut rng);
            let radius = rock.footprint_radius();
            let mut task = PedipulationTask::new(cfg.clone(), 0.0, 0.3, Some(rock)).unwrap();
            task.randomize = false;
            task.reset(&mut rng);
            let truth = task.world().truth();
            let foot_w = truth.p_feet_w[go2::FR_FOOT];
            let rock_w = truth.p_rock_w.unwrap();
            let d = (rock_w[0] - foot_w[0]).hypot(rock_w[1] - foot_w[1]);
            assert!(d >= radius + 0.03 - 0.005, "rock centre {d:.3} m from the foot, radius {radius:.3}");
        }
    }

    #[test]
    fn shipped_config_parses_and_names_known_terms() {
        let cfg = config::shipped();
        let reward = WeightedTerms::new(TERMS, &cfg.common.rewards).unwrap();
        assert!(reward.weight("foot_tracking").unwrap() > 0.0, "foot tracking must pay");
        cfg.env.validate().unwrap();
    }

    #[test]
    fn zero_action_stands_and_the_command_stays_in_the_box() {
        let cfg = config::shipped();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let rock = rock::draw(&cfg.env, &mut rng);
        let mut task = PedipulationTask::new(cfg.clone(), 8f64.to_radians(), 0.4, Some(rock)).unwrap();
        task.randomize = false;
        task.reset(&mut rng);
        let mut terms = vec![0.0f32; TERMS.len()];
        let mut obs = vec![0.0f32; task.obs_dim()];
        for k in 0..200 {
            let r = task.step(&[0.0; 12], &mut rng, &mut terms);
            task.observe(&mut obs);
            assert!(r.reward.is_finite() && obs.iter().all(|v| v.is_finite()), "NaN at step {k}");
            assert!(!r.terminated, "terminated at step {k}");
            for i in 0..3 {
                assert!((COMMAND_BOX.min[i]..=COMMAND_BOX.max[i]).contains(&task.target_c[i]), "{:?}", task.target_c);
            }
            // The pose command sits at [10..17]: the target, then the identity quaternion.
            assert_eq!(&obs[10..13], &task.target_c.map(|v| v as f32));
            assert_eq!(&obs[13..17], &[1.0, 0.0, 0.0, 0.0]);
        }
    }

    #[test]
    fn a_lifted_start_holds_the_front_right_foot_above_and_ahead_of_the_others() {
        let mut cfg = (*config::shipped()).clone();
        cfg.env.start_lifted_fraction = 1.0;
        cfg.env.joint_noise_rad = 0.0;
        let mut task = PedipulationTask::new(Arc::new(cfg), 0.0, 0.0, None).unwrap();
        task.randomize = false;
        task.reset(&mut ChaCha8Rng::seed_from_u64(4));
        let t = task.world().truth();
        let (fr, fl) = (task.foot_c(&t), {
            let ground = task.world().spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
            foot_target::world_to_command(&t.p_feet_w[1], &t.p_base_w, task.yaw(), ground) // FL foot
        });
        assert!(fr[2] - fl[2] > 0.03 && fr[0] - fl[0] > 0.10, "FR {fr:?} FL {fl:?}");
    }

    #[test]
    fn a_scripted_spline_is_followed_then_its_end_held() {
        let cfg = config::shipped();
        let s = &cfg.spline;
        let spline = PushSpline::new(&Vector3::from(s.home), &Vector3::new(0.45, -0.2, 0.05), &Vector3::from(s.offset), 4.0, s.z_cap_m).unwrap();
        let mut task = PedipulationTask::new(cfg.clone(), 0.0, 0.0, None).unwrap();
        task.randomize = false;
        task.set_schedule(vec![Segment::Hold { target: s.home, duration_s: 1.0 }, Segment::Spline(spline.clone())]);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        task.reset(&mut rng);
        let mut terms = vec![0.0f32; TERMS.len()];
        let mut seen_push = false;
        for _ in 0..(7.0 / go2::POLICY_DT) as usize {
            task.step(&[0.0; 12], &mut rng, &mut terms);
            let want = COMMAND_BOX.clamp(&spline.at(4.0 / 3.0).into()).0;
            seen_push |= (0..3).all(|i| (task.target_c[i] - want[i]).abs() < 0.01);
        }
        assert!(seen_push, "the push waypoint was never commanded");
        let home = COMMAND_BOX.clamp(&s.home).0;
        assert!((0..3).all(|i| (task.target_c[i] - home[i]).abs() < 1e-9), "the spline's end (home) is held: {:?}", task.target_c);
    }

    #[test]
    fn spline_durations_are_drawn_from_the_configured_range() {
        let mut cfg = (*config::shipped()).clone();
        cfg.env.spline_fraction = 1.0;
        let durations = |cfg: &PedipulationConfig| {
            let task = PedipulationTask::new(Arc::new(cfg.clone()), 0.0, 0.0, None).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            (0..200).map(|_| task.random_segment(&mut rng).duration_s()).collect::<Vec<_>>()
        };
        assert!(durations(&cfg).iter().all(|&t| t == cfg.spline.duration_s), "unset: the [spline] section's T");
        cfg.env.spline_duration_s = Some([1.5, 4.0]);
        let t = durations(&cfg);
        assert!(t.iter().all(|&t| (1.5..=4.0).contains(&t)), "{t:?}");
        let (lo, hi) = (t.iter().copied().fold(f64::MAX, f64::min), t.iter().copied().fold(f64::MIN, f64::max));
        assert!(lo < 1.7 && hi > 3.8, "spread over the range: {lo}..{hi}");
    }

    #[test]
    fn walking_stand_starts_begin_from_the_configured_stance() {
        let mut cfg = (*config::shipped()).clone();
        cfg.env.start_from_default_fraction = 0.0;
        cfg.env.start_lifted_fraction = 0.0;
        cfg.env.joint_noise_rad = 0.0;
        let stance = [0.004, 0.759, -1.325, -0.051, 0.566, -1.378, 0.113, 1.018, -1.411, 0.160, 0.776, -1.294];
        for (pos, want) in [(None, go2::LOCOMOTION_DEFAULT_POS), (Some(stance), stance)] {
            cfg.env.walking_stand_pos = pos;
            let mut task = PedipulationTask::new(Arc::new(cfg.clone()), 0.0, 0.0, None).unwrap();
            task.randomize = false;
            task.reset(&mut ChaCha8Rng::seed_from_u64(5));
            let q = task.world().truth().q;
            assert!((0..NUM_JOINTS).all(|j| (q[j] - want[j]).abs() < 1e-9), "{q:?} against {want:?}");
        }
    }

    /// A task whose splines are held in the world (no randomisation, no noise) and a spline with
    /// its push waypoint inside the command box.
    fn world_held_task() -> (PedipulationTask, PushSpline, PushSplineConfig) {
        let mut cfg = (*config::shipped()).clone();
        cfg.env.spline_world_max_shift_m = Some(1.0);
        let s = cfg.spline.clone();
        let spline = PushSpline::new(&Vector3::from(s.home), &Vector3::new(0.40, -0.2, 0.05), &Vector3::from(s.offset), 4.0, s.z_cap_m).unwrap();
        let mut task = PedipulationTask::new(Arc::new(cfg), 0.0, 0.0, None).unwrap();
        task.randomize = false;
        task.noiseless = true;
        (task, spline, s)
    }

    /// `steps` policy steps with the four thighs bent (Isaac order: actions 4..8), which move and
    /// pitch the base.
    fn step_thighs_bent(task: &mut PedipulationTask, steps: usize, rng: &mut ChaCha8Rng) {
        let mut terms = vec![0.0f32; TERMS.len()];
        let mut action = [0.0f32; NUM_JOINTS];
        action[4..8].copy_from_slice(&[1.5; 4]);
        for _ in 0..steps {
            task.step(&action, rng, &mut terms);
        }
    }

    /// The command now is the spline's point `steps` policy steps in, in the world frame of the
    /// base pose `pose` (flat ground).
    fn assert_commanded_at(task: &PedipulationTask, spline: &PushSpline, steps: usize, pose: &([f64; 3], f64, f64)) {
        let t = task.world().truth();
        let want_w = foot_target::command_to_world(&spline.at(steps as f64 * go2::POLICY_DT).into(), &pose.0, pose.1, pose.2);
        let got_w = foot_target::command_to_world(&task.target_c, &t.p_base_w, task.yaw(), 0.0);
        assert!((0..3).all(|i| (got_w[i] - want_w[i]).abs() < 1e-9), "commanded {got_w:?}, the spline's world point {want_w:?}");
    }

    /// Steps to the push waypoint at T/3 (inside the command box, so the command is not clamped).
    const TO_PUSH_STEPS: usize = 67;

    #[test]
    fn a_spline_held_in_the_world_keeps_its_world_point_as_the_base_moves() {
        let (mut task, spline, _) = world_held_task();
        task.set_schedule(vec![Segment::Spline(spline.clone())]);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        task.reset(&mut rng);
        let t0 = task.world().truth();
        let pose0 = (t0.p_base_w, task.yaw(), 0.0);
        step_thighs_bent(&mut task, TO_PUSH_STEPS, &mut rng);
        let t = task.world().truth();
        let moved = (t.p_base_w[0] - t0.p_base_w[0]).hypot(t.p_base_w[1] - t0.p_base_w[1]);
        assert!(moved > 0.005 || (task.yaw() - pose0.1).abs() > 0.01, "the base hardly moved ({moved} m): no test");
        assert_commanded_at(&task, &spline, TO_PUSH_STEPS, &pose0);
    }

    #[test]
    fn a_spline_set_after_the_base_moved_is_held_where_the_base_was_when_it_was_set() {
        // The evaluation's way: a start hold, then the spline set while the base stands elsewhere
        // than at the reset. The spline's frame is the base pose at `set_schedule`, not at the reset.
        let (mut task, spline, s) = world_held_task();
        task.set_schedule(vec![Segment::Hold { target: s.home, duration_s: 1.0 }]);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        task.reset(&mut rng);
        let t_reset = task.world().truth();
        step_thighs_bent(&mut task, 25, &mut rng);
        let t_set = task.world().truth();
        let pose_set = (t_set.p_base_w, task.yaw(), 0.0);
        let moved = (t_set.p_base_w[0] - t_reset.p_base_w[0]).hypot(t_set.p_base_w[1] - t_reset.p_base_w[1]);
        assert!(moved > 0.005, "the base hardly moved before the spline ({moved} m): no test");
        task.set_schedule(vec![Segment::Spline(spline.clone())]);
        step_thighs_bent(&mut task, TO_PUSH_STEPS, &mut rng);
        assert_commanded_at(&task, &spline, TO_PUSH_STEPS, &pose_set);
        // The evaluation's waypoints go through the same rebase: WP0 now is the home point of then.
        let t = task.world().truth();
        let wp0_w = foot_target::command_to_world(&task.spline_point_now(&s.home), &t.p_base_w, task.yaw(), 0.0);
        let home_w = foot_target::command_to_world(&s.home, &pose_set.0, pose_set.1, pose_set.2);
        assert!((0..3).all(|i| (wp0_w[i] - home_w[i]).abs() < 1e-9), "{wp0_w:?} against {home_w:?}");
    }

    #[test]
    fn free_splines_stay_in_reach_when_asked() {
        // Free splines only (no rock), from the reset stance on flat ground: with the option, every
        // push point and its offset point lie in reach, within 2.5 cm (this trunk stands on four legs
        // as reset, and reaches less far than one settled on three; the best of the draws is taken);
        // without it, most offset points lie more than 3 cm out of reach.
        let reach = FrontRightReach::shared();
        let floors_of = |in_reach: bool| {
            let mut cfg = (*config::shipped()).clone();
            cfg.env.spline_fraction = 1.0;
            cfg.env.free_push_in_reach = in_reach;
            let mut task = PedipulationTask::new(Arc::new(cfg), 0.0, 0.0, None).unwrap();
            task.randomize = false;
            let mut rng = ChaCha8Rng::seed_from_u64(8);
            task.reset(&mut rng);
            let floors: Vec<(f64, f64)> = (0..8)
                .map(|_| match task.random_segment(&mut rng) {
                    Segment::Spline(spline) => {
                        let [_, push, offset, _] = spline.waypoints().map(|w| COMMAND_BOX.clamp(&w.into()).0);
                        (task.reach_floor(reach, &push), task.reach_floor(reach, &offset))
                    }
                    Segment::Hold { .. } => panic!("spline_fraction 1 gave a hold"),
                })
                .collect();
            floors
        };
        let on = floors_of(true);
        assert!(on.iter().all(|&(p, o)| p.max(o) <= 0.025), "{on:?}");
        let off = floors_of(false);
        assert!(off.iter().filter(|&&(_, o)| o > 0.03).count() >= 4, "the paper's box kept its offsets in reach: {off:?}");
    }

    /// On a 10° slope rising along the base's heading, a point (x, y) of the command frame lies
    /// x · tan 10° above the terrain under the base: 0.45 m ahead, 0.0793 m. A contact point 0.03 m
    /// up the rock lies that much above its own ground (the command frame's z counts from the
    /// base's); one asked higher than the rock stops 0.01 m under its top.
    #[test]
    fn a_contact_point_on_the_rock_counts_its_height_from_the_rocks_ground() {
        let cfg = config::shipped();
        // The reset's heading, then the same reset on a slope that rises along it.
        let task_on = |slope_dir: f64| {
            let mut rng = ChaCha8Rng::seed_from_u64(4);
            let rock = rock::draw(&cfg.env, &mut rng);
            let mut task = PedipulationTask::new(cfg.clone(), 10f64.to_radians(), slope_dir, Some(rock)).unwrap();
            task.randomize = false;
            task.reset(&mut rng);
            task
        };
        let heading = task_on(0.0).world().base_rotation().euler_angles().2;
        let mut task = task_on(heading);
        let t = task.world().truth();
        let yaw = task.world().base_rotation().euler_angles().2;
        assert!((yaw - heading).abs() < 1e-6, "{yaw} vs {heading}");
        assert!((rock::terrain_c(task.world(), [0.45, 0.0]) - 0.0793).abs() < 1e-4, "{}", rock::terrain_c(task.world(), [0.45, 0.0]));
        assert!(rock::terrain_c(task.world(), [0.0, 0.0]).abs() < 1e-12 && rock::terrain_c(task.world(), [0.0, -0.3]).abs() < 1e-9);
        let ground = task.world().spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        let c_w = foot_target::command_to_world(&[0.45, -0.20, 0.0], &t.p_base_w, yaw, ground);
        assert!(task.put_rock([c_w[0], c_w[1]], 0.3));
        let on = rock::surface_toward_foot(task.world(), &cfg.spline, ContactHeight::OnRock(0.03)).unwrap();
        let cmd = rock::surface_toward_foot(task.world(), &cfg.spline, ContactHeight::Command(0.03)).unwrap();
        assert_eq!([on[0], on[1]], [cmd[0], cmd[1]], "the height moves the point up, not across");
        assert!((on[2] - (rock::terrain_c(task.world(), [on[0], on[1]]) + 0.03)).abs() < 1e-9, "{on:?}");
        assert_eq!(cmd[2], 0.03);
        assert!(on[2] > 0.07, "uphill, the rock's ground lies higher than the base's: {on:?}");
        // Higher than the rock: its top, less the margin.
        let t = task.world().truth();
        let c = foot_target::world_to_command(&t.p_rock_w.unwrap(), &t.p_base_w, yaw, ground);
        let q = t.q_rock_w.unwrap();
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        let top = c[2] + task.world().spec.rock.as_ref().unwrap().vertices.iter().map(|v| (q * Vector3::from(*v)).z).fold(f64::MIN, f64::max);
        let high = rock::surface_toward_foot(task.world(), &cfg.spline, ContactHeight::OnRock(1.0)).unwrap();
        assert!((high[2] - (top - rock::ROCK_TOP_MARGIN_M)).abs() < 1e-9, "{high:?}, top {top}");
    }

    #[test]
    fn the_rock_surface_point_lies_between_the_rocks_centre_and_the_foot() {
        let cfg = config::shipped();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let rock = rock::draw(&cfg.env, &mut rng);
        let radius = rock.vertices.iter().map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt()).fold(0.0, f64::max);
        let mut task = PedipulationTask::new(cfg.clone(), 0.0, 0.0, Some(rock)).unwrap();
        task.randomize = false;
        task.reset(&mut rng);
        let t = task.world().truth();
        let yaw = task.world().base_rotation().euler_angles().2;
        // The rock's centre 0.50 m ahead and 0.20 m right of the base.
        let c_w = foot_target::command_to_world(&[0.50, -0.20, 0.0], &t.p_base_w, yaw, 0.0);
        assert!(task.put_rock([c_w[0], c_w[1]], 0.3));
        let t = task.world().truth();
        let ground = task.world().spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        let c = foot_target::world_to_command(&t.p_rock_w.unwrap(), &t.p_base_w, yaw, ground);
        let foot = task.foot_c(&t);
        let p = rock::surface_toward_foot(task.world(), &cfg.spline, ContactHeight::Command(0.05)).unwrap();
        assert_eq!(p[2], 0.05);
        // Within the hull's horizontal radius of the centre, on the foot's side of it.
        let (d_cp, d_cf, d_pf) = (
            ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt(),
            ((foot[0] - c[0]).powi(2) + (foot[1] - c[1]).powi(2)).sqrt(),
            ((foot[0] - p[0]).powi(2) + (foot[1] - p[1]).powi(2)).sqrt(),
        );
        assert!(d_cp > 0.02 && d_cp <= radius + 1e-6, "{d_cp} vs radius {radius}");
        assert!(d_pf < d_cf, "the point faces the foot: {p:?}, centre {c:?}, foot {foot:?}");
        // Toward the base: on the base's side of the centre, and left of the foot's point (the base
        // lies left of the line from the rock to the foot).
        let b = rock::surface_toward_base(task.world(), &cfg.spline, ContactHeight::Command(0.05)).unwrap();
        let (d_cb, d_b0) = (((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt(), b[0].hypot(b[1]));
        assert!(d_cb > 0.02 && d_cb <= radius + 1e-6 && d_b0 < c[0].hypot(c[1]), "{b:?}, centre {c:?}");
        assert!(b[1] > p[1], "closest-to-base {b:?} lies left of the foot's point {p:?}");
        // The outline: the centre and a point just short of the surface point are inside, one just
        // beyond it and the foot are not.
        let along = |f: f64| [c[0] + f * (p[0] - c[0]), c[1] + f * (p[1] - c[1]), 0.05];
        assert!(rock::covers_xy(task.world(), &along(0.0)) && rock::covers_xy(task.world(), &along(0.95)), "{p:?}, centre {c:?}");
        assert!(!rock::covers_xy(task.world(), &along(1.05)) && !rock::covers_xy(task.world(), &foot), "{p:?}, centre {c:?}");
        // No rock, no point.
        let mut bare = PedipulationTask::new(cfg.clone(), 0.0, 0.0, None).unwrap();
        bare.reset(&mut rng);
        assert!(rock::surface_toward_foot(bare.world(), &cfg.spline, ContactHeight::Command(0.05)).is_none());
        assert!(!rock::covers_xy(bare.world(), &[0.5, -0.2, 0.05]));
    }
}
