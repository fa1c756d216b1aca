//! The critic's privileged observations of the pedipulation task (training of paper III-A
//! "Pedipulation Policy", IV-A; the critic alone takes them, the deployed actor never does): the
//! simulator's truth of the base, the foot, the coming command and the rock, which the actor is
//! blind to, so the critic can tell a push that is blocked from a reach that is slow.

use super::{rock, PedipulationTask, Segment};
use crate::go2;
use crate::policy::foot_target::{self, COMMAND_BOX};
use crate::sim::Truth;
use crate::train::legged;

/// Seconds ahead at which the critic is shown the coming target.
pub const PRIVILEGED_LOOKAHEAD_S: f64 = 0.25;

/// Width of [`privileged`].
pub const PRIVILEGED_DIM: usize = 31;

/// The rock as the simulator knows it, for the critic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockTruth {
    /// Centroid in the command frame, m.
    pub centre_c: [f64; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Sliding friction.
    pub friction: f64,
    /// Footprint radius, m.
    pub radius_m: f64,
}

/// What [`privileged`] is made of (simulator truth, noise-free).
#[derive(Debug, Clone, PartialEq)]
pub struct PrivilegedInputs {
    /// Base linear velocity, base frame, m/s.
    pub v_base_b: [f64; 3],
    /// Base angular velocity, base frame, rad/s.
    pub w_base_b: [f64; 3],
    /// Base height over the terrain under it, m.
    pub base_height_m: f64,
    /// Front-right foot, command frame, m.
    pub foot_c: [f64; 3],
    /// Command in force, command frame, m.
    pub target_c: [f64; 3],
    /// Command [`PRIVILEGED_LOOKAHEAD_S`] on, command frame, m.
    pub target_ahead_c: [f64; 3],
    /// The rock, if the env has one.
    pub rock: Option<RockTruth>,
    /// The FR leg's force on the rock, command frame axes, N.
    pub f_rock_c: [f64; 3],
    /// The FR foot bears on the terrain.
    pub foot_grounded: bool,
    /// A spline runs (else a hold).
    pub spline: bool,
    /// Fraction of the running segment done.
    pub phase: f64,
}

/// The critic's privileged observations, in this order: base velocity 3 · angular velocity 3 ·
/// base height 1 · foot 3 · foot − command 3 · command 0.25 s on − command 3 · rock present 1 ·
/// rock centre − foot 3 · rock mass, friction, footprint radius 3 · force on the rock / 50 N 3 ·
/// foot on the ground 1 · spline running 1 · segment phase 1 · |foot − command| 1 · foot to rock
/// centre, horizontal 1 (= 31). Without a rock its seven numbers are 0.
pub fn privileged(x: &PrivilegedInputs) -> [f32; PRIVILEGED_DIM] {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let err = sub(x.foot_c, x.target_c);
    let (rock_rel, rock_facts, rock_xy) = x.rock.map_or(([0.0; 3], [0.0; 3], 0.0), |r| {
        let rel = sub(r.centre_c, x.foot_c);
        (rel, [r.mass_kg, r.friction, r.radius_m], rel[0].hypot(rel[1]))
    });
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let mut out = Vec::with_capacity(PRIVILEGED_DIM);
    out.extend(x.v_base_b);
    out.extend(x.w_base_b);
    out.push(x.base_height_m);
    out.extend(x.foot_c);
    out.extend(err);
    out.extend(sub(x.target_ahead_c, x.target_c));
    out.push(flag(x.rock.is_some()));
    out.extend(rock_rel);
    out.extend(rock_facts);
    out.extend(x.f_rock_c.map(|f| f / 50.0));
    out.push(flag(x.foot_grounded));
    out.push(flag(x.spline));
    out.push(x.phase);
    out.push((err[0] * err[0] + err[1] * err[1] + err[2] * err[2]).sqrt());
    out.push(rock_xy);
    std::array::from_fn(|i| out[i] as f32)
}

/// A world-frame vector in the command frame's axes (turned by −yaw about z).
fn world_vector_to_command(v_w: &[f64; 3], yaw: f64) -> [f64; 3] {
    let (s, c) = yaw.sin_cos();
    [c * v_w[0] + s * v_w[1], -s * v_w[0] + c * v_w[1], v_w[2]]
}

impl PedipulationTask {
    /// The critic's privileged observations now: see [`privileged`].
    pub(super) fn privileged(&self, truth: &Truth) -> [f32; PRIVILEGED_DIM] {
        let world = &self.body.world;
        let ground = world.spec.ground_height(truth.p_base_w[0], truth.p_base_w[1]);
        let yaw = rock::yaw(world);
        let foot_c = rock::foot_c(world, truth);
        let rock = world.spec.rock.as_ref().zip(rock::centre_c(world, truth)).map(|(spec, centre_c)| RockTruth {
            centre_c,
            mass_kg: spec.mass_kg,
            friction: spec.friction,
            radius_m: spec.footprint_radius(),
        });
        // The command 0.25 s on, as it will be given (held in the world when so configured).
        let ahead = self.schedule.front().map_or(foot_target::NEUTRAL, |seg| {
            let t = (self.seg_t + PRIVILEGED_LOOKAHEAD_S).min(seg.duration_s());
            self.spline_point_now(&seg.target(t))
        });
        let phase = self.schedule.front().map_or((false, 0.0), |seg| (matches!(seg, Segment::Spline(_)), self.seg_t / seg.duration_s().max(1e-6)));
        privileged(&PrivilegedInputs {
            v_base_b: truth.v_base_b,
            w_base_b: truth.w_base_b,
            base_height_m: truth.p_base_w[2] - ground,
            foot_c,
            target_c: self.target_c,
            target_ahead_c: COMMAND_BOX.clamp(&ahead).0,
            rock,
            f_rock_c: world_vector_to_command(&truth.fr_rock_force_w, yaw),
            foot_grounded: legged::bears_on_terrain(truth, go2::FR_FOOT),
            spline: phase.0,
            phase: phase.1,
        })
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::train::env::Task;
    use crate::train::pedipulation::config::shipped;

    #[test]
    fn the_privileged_observations_are_laid_out_as_documented() {
        let x = PrivilegedInputs {
            v_base_b: [0.1, 0.2, 0.3],
            w_base_b: [0.4, 0.5, 0.6],
            base_height_m: 0.3,
            foot_c: [0.30, -0.20, 0.05],
            target_c: [0.40, -0.20, 0.05],
            target_ahead_c: [0.45, -0.25, 0.05],
            rock: Some(RockTruth { centre_c: [0.60, -0.16, 0.08], mass_kg: 1.5, friction: 0.7, radius_m: 0.12 }),
            f_rock_c: [25.0, -5.0, 10.0],
            foot_grounded: true,
            spline: true,
            phase: 0.5,
        };
        let o = privileged(&x);
        let expect = [
            0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.3, // velocities, height
            0.30, -0.20, 0.05, -0.10, 0.0, 0.0, 0.05, -0.05, 0.0, // foot, foot − command, command ahead − command
            1.0, 0.30, 0.04, 0.03, 1.5, 0.7, 0.12, // rock: present, centre − foot, facts
            0.5, -0.1, 0.2, 1.0, 1.0, 0.5, 0.10, 0.302_654_919, // force / 50, grounded, spline, phase, |error|, √(0.3² + 0.04²)
        ];
        assert_eq!(o.len(), PRIVILEGED_DIM);
        for (i, (a, b)) in o.iter().zip(expect).enumerate() {
            assert!((*a as f64 - b).abs() < 1e-5, "element {i}: {a} against {b}");
        }
        // Without a rock its seven numbers (presence, offset, facts) and the distance are 0.
        let bare = privileged(&PrivilegedInputs { rock: None, ..x });
        assert!(bare[16..23].iter().chain(&bare[30..31]).all(|v| *v == 0.0), "{bare:?}");
    }

    #[test]
    fn a_privileged_critic_is_offered_only_when_configured() {
        let mut cfg = (*shipped()).clone();
        let task = PedipulationTask::new(Arc::new(cfg.clone()), 0.0, 0.0, None).unwrap();
        assert_eq!(task.privileged_dim(), 0);
        cfg.env.privileged_critic = true;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let rock = rock::draw(&cfg.env, &mut rng);
        let mut task = PedipulationTask::new(Arc::new(cfg), 0.0, 0.0, Some(rock)).unwrap();
        task.reset(&mut rng);
        let mut out = vec![0.0f32; task.privileged_dim()];
        task.observe_privileged(&mut out);
        assert_eq!(out.len(), PRIVILEGED_DIM);
        // Standing still on flat ground at the trunk's height, with its rock's mass among the facts.
        assert!(out.iter().all(|v| v.is_finite()));
        assert!(out[6] > 0.2 && out[6] < 0.45, "base height {}", out[6]);
        assert_eq!(out[16], 1.0, "the env has a rock");
        let [lo, hi] = task.cfg.env.rock_mass_kg;
        assert!(out[20] as f64 >= lo - 1e-6 && out[20] as f64 <= hi + 1e-6, "rock mass {} outside {lo}–{hi}", out[20]);
    }
}
