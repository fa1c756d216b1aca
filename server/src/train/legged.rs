//! Pieces every legged training task shares (locomotion III-A, pedipulation III-A, IV-A): the
//! proprioceptive reading with Isaac Lab's observation noise, one policy step of PD control at the
//! physics rate (returning the RMS of the applied torques), the fall test, and the randomised reset.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::go2::{self, Gains, NUM_JOINTS};
use crate::policy::observation::Proprio;
use crate::robot::LowCmd;
use crate::sim::randomization::DomainRandomization;
use crate::sim::{Truth, World};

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
    world.set_command(&LowCmd::pd(targets, gains)).ok();
    if let Some(push) = dr.and_then(|dr| dr.maybe_push(rng, go2::POLICY_DT)) {
        world.push(push);
    }
    let mut tau_sq = [0.0; NUM_JOINTS];
    for _ in 0..go2::POLICY_DECIMATION {
        world.step();
        let t = world.applied_torques();
        for j in 0..NUM_JOINTS {
            tau_sq[j] += t[j] * t[j] / go2::POLICY_DECIMATION as f64;
        }
    }
    tau_sq.map(f64::sqrt)
}

/// The episode ends by failure: a robot geom other than a lower leg touches the world, the state is
/// not finite, the base is below 0.12 m over the terrain, or it is tilted past about 72°.
pub fn fallen(world: &World, t: &Truth) -> bool {
    let ground = world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
    t.fallen_contact || !world.is_finite() || t.p_base_w[2] - ground < 0.12 || t.g_proj_b[2] > -0.3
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

/// The step reward: each term times its signed weight times the policy dt (Isaac Lab's scaling),
/// written per term into `terms` for the logs; returns their sum.
pub fn weigh(values: &[f64], weights: &[f64], terms: &mut [f32]) -> f64 {
    let mut reward = 0.0;
    for (k, (v, w)) in values.iter().zip(weights).enumerate() {
        let weighted = w * v * go2::POLICY_DT;
        terms[k] = weighted as f32;
        reward += weighted;
    }
    reward
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weigh_scales_each_term_by_weight_and_dt() {
        let mut terms = [0.0f32; 2];
        let r = weigh(&[2.0, 1.0], &[1.5, -4.0], &mut terms);
        assert!((r - (3.0 - 4.0) * 0.02).abs() < 1e-12, "{r}");
        assert!((terms[0] - 0.06).abs() < 1e-7 && (terms[1] + 0.08).abs() < 1e-7, "{terms:?}");
    }
}
