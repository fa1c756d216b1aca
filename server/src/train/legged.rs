//! Pieces every legged training task shares (locomotion III-A, pedipulation III-A, IV-A): the
//! proprioceptive reading with Isaac Lab's observation noise, one policy step of PD control at the
//! physics rate (returning the RMS of the applied torques), the randomised reset (falls:
//! `sim::fall`), each env's terrain, and `Body`, which holds a task's world with the memory every step
//! needs (last action, last joint velocities, episode time).

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::go2::{self, Gains, NUM_FEET, NUM_JOINTS};
use crate::policy::observation::Proprio;
use crate::robot::LowCmd;
use crate::sim::fall::{fallen, fell};
use crate::sim::randomization::DomainRandomization;
use crate::sim::rock::RockSpec;
use crate::sim::scenario::WorldSpec;
use crate::sim::{SimError, Truth, World};

/// The terrain of training env `i`: `slopes_deg[i % len]` (flat when empty), rad, ascending toward a
/// direction drawn from `rng`.
pub fn env_terrain(slopes_deg: &[f64], i: usize, rng: &mut impl Rng) -> (f64, f64) {
    let slope = if slopes_deg.is_empty() { 0.0 } else { slopes_deg[i % slopes_deg.len()] };
    (slope.to_radians(), rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
}

/// A training env's world: flat ground tilted by `slope_rad`, ascending toward `slope_dir_rad`, with
/// `rock` when given.
pub fn sloped_world(slope_rad: f64, slope_dir_rad: f64, rock: Option<RockSpec>) -> Result<World, SimError> {
    let mut spec = WorldSpec::flat();
    spec.slope_rad = slope_rad;
    spec.slope_dir_rad = slope_dir_rad;
    spec.rock = rock;
    World::new(spec)
}

/// A draw from `[r[0], r[1])`, or `r[0]` when that range is empty.
pub fn uniform(rng: &mut impl Rng, r: [f64; 2]) -> f64 {
    if r[1] > r[0] { rng.random_range(r[0]..r[1]) } else { r[0] }
}

/// Proprioception of the base and joints; with `rng`, Isaac Lab's uniform noise (lin vel ±0.1,
/// ang vel ±0.2, gravity ±0.05, q ±0.01, dq ±1.5; height ±0.02).
pub fn proprio(world: &World, t: &Truth, last_action: &[f32; NUM_JOINTS], rng: Option<&mut ChaCha8Rng>) -> Proprio {
    let mut p = crate::policy::driver::proprio_from_truth(world, t, *last_action);
    if let Some(rng) = rng {
        let mut n = |b: f64| rng.random_range(-b..b);
        p.v_base_b = p.v_base_b.map(|v| v + n(0.1));
        p.w_base_b = p.w_base_b.map(|v| v + n(0.2));
        p.g_proj_b = p.g_proj_b.map(|v| v + n(0.05));
        p.base_height += n(0.02);
        p.q = p.q.map(|v| v + n(0.01));
        p.dq = p.dq.map(|v| v + n(1.5));
    }
    p
}

/// One policy step: joint targets held with `gains` for `POLICY_DECIMATION` physics steps, with
/// the paper's random pushes when `dr` is given. Returns the RMS of each joint's applied torque.
pub fn step_pd(world: &mut World, targets: [f64; NUM_JOINTS], gains: Gains, dr: Option<&DomainRandomization>, rng: &mut ChaCha8Rng) -> [f64; NUM_JOINTS] {
    step_pd_observed(world, targets, gains, dr, rng, |_| {})
}

/// [`step_pd`], calling `after_substep` on the world after each physics step.
pub fn step_pd_observed(world: &mut World, targets: [f64; NUM_JOINTS], gains: Gains, dr: Option<&DomainRandomization>, rng: &mut ChaCha8Rng, mut after_substep: impl FnMut(&World)) -> [f64; NUM_JOINTS] {
    world.set_command(&LowCmd::pd(targets, gains)).ok();
    if let Some(push) = dr.and_then(|dr| dr.maybe_push(rng, go2::POLICY_DT)) {
        world.push(push);
    }
    let mut tau_sq = [0.0; NUM_JOINTS];
    for _ in 0..go2::POLICY_DECIMATION {
        world.step();
        after_substep(world);
        let t = world.applied_torques();
        for j in 0..NUM_JOINTS {
            tau_sq[j] += t[j] * t[j] / go2::POLICY_DECIMATION as f64;
        }
    }
    tau_sq.map(f64::sqrt)
}

/// A joint is outside the robot's joint-limit monitor range (go2_rl_ws `check_joint_limits` hard
/// violation): the deployed controller goes to EmergencySitting there.
pub fn beyond_monitor_limits(t: &Truth) -> bool {
    crate::control::posture::check_joint_limits(&t.q, &t.dq).hard_violation.is_some()
}

/// The monitor's soft-zone penalty of `t` (see [`super::rewards::joint_pos_limits`]).
pub fn monitor_limit_penalty(t: &Truth) -> f64 {
    super::rewards::joint_pos_limits(&t.q, &go2::MONITOR_JOINT_MIN, &go2::MONITOR_JOINT_MAX, go2::MONITOR_SOFT_MARGIN)
}

/// Starts an episode: body randomisation drawn anew (when `randomize`), the robot placed at a random
/// xy in [−1, 1]² m and yaw, `default_pos` ± `joint_noise` rad, zero velocity. Returns the yaw.
pub fn reset_robot(world: &mut World, dr: &DomainRandomization, randomize: bool, default_pos: &[f64; NUM_JOINTS], joint_noise: f64, rng: &mut ChaCha8Rng) -> f64 {
    if randomize {
        let body = dr.draw_body(rng);
        if let Err(e) = world.set_body_randomization(body) {
            tracing::warn!("randomisation skipped: {e}");
        }
    }
    let yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let (x, y) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    // Clear the uphill feet too: they stand about 0.25 m from the base centre.
    let z = world.spec.ground_height(x, y) + crate::sim::mjcf::SPAWN_HEIGHT + 0.25 * world.spec.slope_rad.tan();
    let q: [f64; NUM_JOINTS] = std::array::from_fn(|j| default_pos[j] + if joint_noise > 0.0 { rng.random_range(-joint_noise..joint_noise) } else { 0.0 });
    world.reset_to(&[x, y, z], yaw, &q);
    yaw
}

/// Whether foot `i` bears on the terrain: a contact force over 1 N, and for the front-right foot no
/// contact with the rock (pushing the rock is the task, standing on the ground is not).
pub fn bears_on_terrain(truth: &Truth, i: usize) -> bool {
    const CONTACT_N: f64 = 1.0;
    truth.foot_force[i] > CONTACT_N && !(i == go2::FR_FOOT && truth.fr_rock_force_n > CONTACT_N)
}

/// A task's robot: the world and the per-episode memory of one policy step to the next.
pub struct Body {
    /// The simulated world.
    pub world: World,
    /// Raw action of the previous step, Isaac order.
    pub last_action: [f32; NUM_JOINTS],
    /// Joint velocities after the previous step, SDK order, rad/s.
    pub dq_prev: [f64; NUM_JOINTS],
    /// Time into the episode, s.
    pub t: f64,
    /// Foot centres after the previous step, world frame, m (`feet_slide`'s velocities).
    pub feet_prev_w: [[f64; 3]; NUM_FEET],
    /// The trunk or a thigh touching the rock ends the episode ([`fallen`], training); when false
    /// only a fall does ([`fell`], evaluations).
    pub bump_ends: bool,
    /// A joint beyond the robot's monitor limits ends the episode as a failure too
    /// ([`beyond_monitor_limits`]; a task's `terminate_on_joint_limits`).
    pub limits_end: bool,
    /// When set, the largest FR-leg/rock force over the physics steps (5 ms) since it was last
    /// taken, N (evaluations, as the missions measure it); `None` in training, which skips the work.
    pub fr_rock_peak_n: Option<f64>,
    /// When true, every [`BodyStep`] carries the largest FR-leg/rock force over its own physics
    /// steps (`rock_touch`); off unless a reward needs it.
    pub step_peak: bool,
}

/// What one policy step of a [`Body`] produced.
pub struct BodyStep {
    /// Ground truth after the step.
    pub truth: Truth,
    /// RMS of the applied torques over the step, SDK order, N·m.
    pub tau_rms: [f64; NUM_JOINTS],
    /// The raw action applied, Isaac order.
    pub action: [f32; NUM_JOINTS],
    /// The episode ended by failure (a fall, and with [`Body::limits_end`] a joint beyond the monitor
    /// limits).
    pub terminated: bool,
    /// The largest FR-leg/rock force over this step's physics steps (5 ms), N, when
    /// [`Body::step_peak`] is on; else the force at the step's end.
    pub fr_rock_step_peak_n: f64,
}

impl Body {
    /// A body in `world`, memory cleared.
    pub fn new(world: World) -> Self {
        let feet_prev_w = world.truth().p_feet_w;
        Self { world, last_action: [0.0; NUM_JOINTS], dq_prev: [0.0; NUM_JOINTS], t: 0.0, feet_prev_w, bump_ends: true, limits_end: false, fr_rock_peak_n: None, step_peak: false }
    }

    /// [`reset_robot`] and a cleared memory. Returns the yaw.
    pub fn reset(&mut self, dr: &DomainRandomization, randomize: bool, default_pos: &[f64; NUM_JOINTS], joint_noise: f64, rng: &mut ChaCha8Rng) -> f64 {
        let yaw = reset_robot(&mut self.world, dr, randomize, default_pos, joint_noise, rng);
        self.last_action = [0.0; NUM_JOINTS];
        self.dq_prev = [0.0; NUM_JOINTS];
        self.t = 0.0;
        self.feet_prev_w = self.world.truth().p_feet_w;
        yaw
    }

    /// Applies a raw action around `default_pos` with the walking gains for one policy step; `None`
    /// when the action is refused (NaN, wrong length), which the task ends as a failure.
    pub fn step(&mut self, raw: &[f32], default_pos: &[f64; NUM_JOINTS], dr: Option<&DomainRandomization>, rng: &mut ChaCha8Rng) -> Option<BodyStep> {
        let targets = crate::policy::action::joint_targets(raw, default_pos).ok()?;
        let mut peak = self.fr_rock_peak_n;
        let mut step_peak = 0.0_f64;
        let track_step = self.step_peak;
        let tau_rms = step_pd_observed(&mut self.world, targets, go2::GAINS_LOCO, dr, rng, |w| {
            if peak.is_none() && !track_step {
                return;
            }
            let f = w.contact_forces().fr_rock_n();
            if let Some(p) = peak.as_mut() {
                *p = p.max(f);
            }
            step_peak = step_peak.max(f);
        });
        self.fr_rock_peak_n = peak;
        let truth = self.world.truth();
        let failed = if self.bump_ends { fallen(&self.world, &truth) } else { fell(&self.world, &truth) };
        let terminated = failed || (self.limits_end && beyond_monitor_limits(&truth));
        let fr_rock_step_peak_n = if track_step { step_peak.max(truth.fr_rock_force_n) } else { truth.fr_rock_force_n };
        Some(BodyStep { truth, tau_rms, action: std::array::from_fn(|i| raw[i]), terminated, fr_rock_step_peak_n })
    }

    /// Proprioception of `truth` with this body's last action (noisy with `rng`).
    pub fn proprio(&self, truth: &Truth, rng: Option<&mut ChaCha8Rng>) -> Proprio {
        proprio(&self.world, truth, &self.last_action, rng)
    }

    /// `dof_acc_l2` of this step, unweighted: ‖(q̇ − q̇_prev) / dt‖².
    pub fn dof_acc_l2(&self, s: &BodyStep) -> f64 {
        super::rewards::dof_acc_l2(&s.truth.dq, &self.dq_prev, go2::POLICY_DT)
    }

    /// `action_rate_l2` of this step, unweighted: ‖a_t − a_{t−1}‖².
    pub fn action_rate_l2(&self, s: &BodyStep) -> f64 {
        super::rewards::action_rate_l2(&s.action, &self.last_action)
    }

    /// `feet_slide` of this step, unweighted: each foot's horizontal velocity since the previous step,
    /// counted while it bears on the terrain ([`bears_on_terrain`]).
    pub fn feet_slide(&self, truth: &Truth) -> f64 {
        let dt = go2::POLICY_DT;
        let v: [[f64; 2]; NUM_FEET] = std::array::from_fn(|i| {
            [(truth.p_feet_w[i][0] - self.feet_prev_w[i][0]) / dt, (truth.p_feet_w[i][1] - self.feet_prev_w[i][1]) / dt]
        });
        let on_ground: [bool; NUM_FEET] = std::array::from_fn(|i| bears_on_terrain(truth, i));
        super::rewards::feet_slide(&v, &on_ground)
    }

    /// Ends the step: remembers the action, joint velocities and feet, advances the episode clock.
    /// Returns whether the episode of `episode_s` has run out.
    pub fn finish(&mut self, s: &BodyStep, episode_s: f64) -> bool {
        self.last_action = s.action;
        self.dq_prev = s.truth.dq;
        self.feet_prev_w = s.truth.p_feet_w;
        self.t += go2::POLICY_DT;
        self.t >= episode_s - 1e-9
    }
}
