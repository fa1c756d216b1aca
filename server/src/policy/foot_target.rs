//! The pedipulation policy's pose command (paper III-A, IV-A; go2-facts.md §1.7): the front-right
//! foot target, its frame, the box it is clamped into, and the fallback when it goes stale.
//!
//! Frame of the command ("command frame"): x, y in the base's heading frame (the base frame with
//! roll and pitch removed), z the height above the terrain under the base. Algorithm 2 gives z in
//! the world frame so the commanded foot height does not follow the body as it sags or rises; on
//! the robot "world" is the ground the robot stands on, which is what the height above the terrain
//! under the base measures here. The distance between two points in this frame is their world
//! distance (a rotation about z and a shift). The 7-D command the policy sees is this xyz and the
//! identity quaternion (w, x, y, z) = (1, 0, 0, 0), as the paper fixes it.

use serde::{Deserialize, Serialize};

/// The orientation part of the command: identity, (w, x, y, z).
pub const IDENTITY_QUAT: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

/// The neutral command the reach node sends when no target is fresh (go2_rl_ws rl_reach_actions).
pub const NEUTRAL: [f64; 3] = [0.20, -0.15, 0.0];

/// A command older than this is stale, s (go2_rl_ws `pose_command` timeout).
pub const STALE_AFTER_S: f64 = 0.5;

/// An axis-aligned box in the command frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetBox {
    /// Lower corner (x, y, z).
    pub min: [f64; 3],
    /// Upper corner (x, y, z).
    pub max: [f64; 3],
}

/// The paper's training box (IV-A): x ∈ [0.35, 0.55], y ∈ [−0.30, −0.10], z ∈ [0, 0.30] m.
pub const PAPER_BOX: TargetBox = TargetBox { min: [0.35, -0.30, 0.0], max: [0.55, -0.10, 0.30] };

/// The box the policy is trained and run on: the paper's box joined with the robot executor's
/// clamp ranges (x ∈ [0.20, 0.50], y ∈ [−0.30, −0.15]), so the executor's home (0.20, −0.30, 0) and
/// the start of every Algorithm-2 spline lie inside it. Every command is clamped into it.
pub const COMMAND_BOX: TargetBox = TargetBox { min: [0.20, -0.30, 0.0], max: [0.55, -0.10, 0.30] };

impl TargetBox {
    /// `p` clamped into the box, and whether it had to be (a non-finite coordinate becomes the
    /// neutral command's and counts as clamped).
    pub fn clamp(&self, p: &[f64; 3]) -> ([f64; 3], bool) {
        let mut clamped = false;
        let out = std::array::from_fn(|i| {
            let v = if p[i].is_finite() { p[i] } else { NEUTRAL[i] };
            let c = v.clamp(self.min[i], self.max[i]);
            clamped |= c != p[i];
            c
        });
        (out, clamped)
    }

    /// A uniform draw from the box.
    pub fn sample(&self, rng: &mut impl rand::Rng) -> [f64; 3] {
        std::array::from_fn(|i| if self.max[i] > self.min[i] { rng.random_range(self.min[i]..self.max[i]) } else { self.min[i] })
    }
}

/// How the command given to the policy was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetStatus {
    /// Fresh and inside the box.
    Fresh,
    /// Fresh, but clamped into the box.
    Clamped,
    /// No target, or the last one is older than [`STALE_AFTER_S`]: the neutral command.
    Stale,
}

/// The latest foot target and when it came; turns it into the command the policy may see.
#[derive(Debug, Clone, Default)]
pub struct FootTargetInput {
    last: Option<([f64; 3], f64)>,
}

impl FootTargetInput {
    /// Records a target (command frame) received at `t_s`.
    pub fn set(&mut self, p_target_c: [f64; 3], t_s: f64) {
        self.last = Some((p_target_c, t_s));
    }

    /// Forgets the target (the neutral command follows).
    pub fn clear(&mut self) {
        self.last = None;
    }

    /// The command at `now_s`: the last target clamped into `COMMAND_BOX`, or the neutral command when
    /// there is none or it is stale.
    pub fn command(&self, now_s: f64) -> ([f64; 3], TargetStatus) {
        match self.last {
            Some((p, t)) if now_s - t <= STALE_AFTER_S => match COMMAND_BOX.clamp(&p) {
                (c, false) => (c, TargetStatus::Fresh),
                (c, true) => (c, TargetStatus::Clamped),
            },
            _ => (NEUTRAL, TargetStatus::Stale),
        }
    }
}

/// A command-frame point in the world frame, for a base at `p_base_w` with heading `yaw` over
/// terrain of height `ground_z` under it.
pub fn command_to_world(p_c: &[f64; 3], p_base_w: &[f64; 3], yaw: f64, ground_z: f64) -> [f64; 3] {
    let (s, c) = yaw.sin_cos();
    [p_base_w[0] + c * p_c[0] - s * p_c[1], p_base_w[1] + s * p_c[0] + c * p_c[1], ground_z + p_c[2]]
}

/// A world point in the command frame (the inverse of [`command_to_world`]).
pub fn world_to_command(p_w: &[f64; 3], p_base_w: &[f64; 3], yaw: f64, ground_z: f64) -> [f64; 3] {
    let (s, c) = yaw.sin_cos();
    let (dx, dy) = (p_w[0] - p_base_w[0], p_w[1] - p_base_w[1]);
    [c * dx + s * dy, -s * dx + c * dy, p_w[2] - ground_z]
}

/// A base pose as the command frame needs it: base position (world), heading, terrain height under
/// the base.
pub type CommandPose = ([f64; 3], f64, f64);

/// A command-frame point of the base pose `from` re-expressed in the command frame of the base pose
/// `to` (the same world point).
pub fn rebase(p_c: &[f64; 3], from: &CommandPose, to: &CommandPose) -> [f64; 3] {
    let p_w = command_to_world(p_c, &from.0, from.1, from.2);
    world_to_command(&p_w, &to.0, to.1, to.2)
}

/// `rebase`, with the horizontal move from `p_c` limited to `max_shift_m` (its direction kept).
pub fn rebase_bounded(p_c: &[f64; 3], from: &CommandPose, to: &CommandPose, max_shift_m: f64) -> [f64; 3] {
    let p = rebase(p_c, from, to);
    let (dx, dy) = (p[0] - p_c[0], p[1] - p_c[1]);
    let n = dx.hypot(dy);
    let k = if n > max_shift_m.max(0.0) { max_shift_m.max(0.0) / n } else { 1.0 };
    [p_c[0] + k * dx, p_c[1] + k * dy, p[2]]
}

/// The straight line from `from` to `to` at `t_s` of `ramp_s`: `from` at 0, `to` from `ramp_s` on
/// (and at once when `ramp_s` ≤ 0 or `t_s` is not finite).
pub fn ramp(from: &[f64; 3], to: &[f64; 3], t_s: f64, ramp_s: f64) -> [f64; 3] {
    let k = if ramp_s > 0.0 && t_s.is_finite() { (t_s / ramp_s).clamp(0.0, 1.0) } else { 1.0 };
    std::array::from_fn(|i| from[i] + k * (to[i] - from[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_runs_from_start_to_end_and_stays() {
        let (a, b) = ([0.17, -0.15, 0.04], [0.20, -0.30, 0.0]);
        assert_eq!(ramp(&a, &b, 0.0, 0.5), a);
        let mid = ramp(&a, &b, 0.25, 0.5);
        assert!((mid[0] - 0.185).abs() < 1e-12 && (mid[1] + 0.225).abs() < 1e-12 && (mid[2] - 0.02).abs() < 1e-12, "{mid:?}");
        assert_eq!(ramp(&a, &b, 0.7, 0.5), b);
        assert_eq!(ramp(&a, &b, 0.1, 0.0), b, "no ramp");
        assert_eq!(ramp(&a, &b, f64::NAN, 0.5), b);
    }

    #[test]
    fn a_bounded_rebase_moves_the_point_at_most_the_bound() {
        // The base backed 0.30 m straight off: the world point is 0.30 m further ahead; bounded to 0.10.
        let from = ([0.0, 0.0, 0.3], 0.0, 0.0);
        let to = ([-0.30, 0.0, 0.3], 0.0, 0.0);
        let p = rebase_bounded(&[0.40, -0.20, 0.05], &from, &to, 0.10);
        assert!((p[0] - 0.50).abs() < 1e-12 && (p[1] + 0.20).abs() < 1e-12 && (p[2] - 0.05).abs() < 1e-12, "{p:?}");
        let q = rebase_bounded(&[0.40, -0.20, 0.05], &from, &to, 1.0);
        assert!((q[0] - 0.70).abs() < 1e-12, "{q:?}");
    }

    #[test]
    fn rebase_keeps_the_world_point_when_the_base_backs_off_and_turns() {
        // Base backed 0.10 m off along world x and turned 90° left; the ground under it 0.02 m lower.
        let from = ([1.0, 2.0, 0.30], 0.0, 0.0);
        let to = ([0.90, 2.0, 0.28], std::f64::consts::FRAC_PI_2, -0.02);
        // (0.40, −0.20, 0.05) of `from` is world (1.40, 1.80, 0.05), which lies (+0.50, −0.20) from
        // `to` in the world: facing +y, world +x is its right (−0.50 in y), world −y behind it
        // (−0.20 in x); 0.07 m above its lower ground.
        let p = rebase(&[0.40, -0.20, 0.05], &from, &to);
        let want = [-0.20, -0.50, 0.07];
        assert!((0..3).all(|i| (p[i] - want[i]).abs() < 1e-12), "{p:?}");
        let same = rebase(&[0.4, -0.2, 0.05], &from, &from);
        assert!((0..3).all(|i| (same[i] - [0.4, -0.2, 0.05][i]).abs() < 1e-12), "{same:?}");
    }

    #[test]
    fn clamping_reports_and_replaces_non_finite_coordinates() {
        assert_eq!(COMMAND_BOX.clamp(&[0.4, -0.2, 0.1]), ([0.4, -0.2, 0.1], false));
        assert_eq!(COMMAND_BOX.clamp(&[0.9, 0.0, -0.1]), ([0.55, -0.10, 0.0], true));
        let (c, clamped) = COMMAND_BOX.clamp(&[f64::NAN, -0.2, f64::INFINITY]);
        assert!(clamped);
        assert_eq!(c, [0.20, -0.2, 0.0], "non-finite coordinates take the neutral command's");
    }

    #[test]
    fn stale_or_missing_targets_give_the_neutral_command() {
        let mut input = FootTargetInput::default();
        assert_eq!(input.command(0.0), (NEUTRAL, TargetStatus::Stale));
        input.set([0.45, -0.2, 0.05], 10.0);
        assert_eq!(input.command(10.4), ([0.45, -0.2, 0.05], TargetStatus::Fresh));
        assert_eq!(input.command(10.6), (NEUTRAL, TargetStatus::Stale));
        input.set([0.7, -0.2, 0.05], 11.0);
        assert_eq!(input.command(11.0), ([0.55, -0.2, 0.05], TargetStatus::Clamped));
        input.clear();
        assert_eq!(input.command(11.0).1, TargetStatus::Stale);
    }

    #[test]
    fn command_frame_round_trip_and_hand_checked_point() {
        // Base at (1, 2, 0.3) facing +y (yaw 90°) on ground at 0.1: command (0.4, −0.2, 0.05) lies
        // 0.4 m along +y and 0.2 m toward +x (the robot's right), 0.05 m above the ground.
        let p = command_to_world(&[0.4, -0.2, 0.05], &[1.0, 2.0, 0.3], std::f64::consts::FRAC_PI_2, 0.1);
        for (a, b) in p.iter().zip([1.2, 2.4, 0.15]) {
            assert!((a - b).abs() < 1e-12, "{p:?}");
        }
        let back = world_to_command(&p, &[1.0, 2.0, 0.3], std::f64::consts::FRAC_PI_2, 0.1);
        for (a, b) in back.iter().zip([0.4, -0.2, 0.05]) {
            assert!((a - b).abs() < 1e-12, "{back:?}");
        }
    }
}
