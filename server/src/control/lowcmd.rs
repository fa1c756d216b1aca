//! Mode commands: the `LowCmd` each mode sends, with its targets, gains and transition ramps (paper V
//! "Sim-to-Real"; go2-facts.md §1.4 `lowcmd_builder.cpp`, §1.3 handoff ramp, §1.5 gains).
//!
//! | Mode | q target | gains |
//! |---|---|---|
//! | Idle, Killed | — (motors off) | 0 / 0 |
//! | Standing | hold the pose measured at entry 0.25 s, then a 1.5 s linear ramp to StandPos | stand 50 / 5 |
//! | Sitting | the same ramp to SitPos | sit 30 / 10 |
//! | EmergencySitting | a 1.5 s ramp to SitPos without the hold | emergency 10 / 10 |
//! | Walking, Pedipulation | the policy's 12 joint targets, SDK order | loco 25 / 0.5 |
//! | Damping | the pose measured at entry | damping 5 / 6 |
//!
//! dq and τ are always 0. Every target is finite and clamped to the mechanical joint range
//! (`go2::JOINT_RANGE_*`); SitPos's calves (≈ −2.79 rad, measured on the robot) lie just beyond the
//! MJCF calf range (−2.7227), so the sit target is clamped there.

use felis_shared::modes::Mode;

use crate::go2::{
    GAINS_DAMPING, GAINS_EMERGENCY_SIT, GAINS_LOCO, GAINS_SIT, GAINS_STAND, Gains, JOINT_RANGE_MAX, JOINT_RANGE_MIN,
    NUM_JOINTS, SIT_POS, STAND_POS,
};
use crate::robot::LowCmd;

/// A transition ramp: hold the entry pose for `hold_s`, then move linearly to the goal over `ramp_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    /// Hold time, s.
    pub hold_s: f64,
    /// Ramp time, s.
    pub ramp_s: f64,
}

impl Ramp {
    /// Interpolation weight of the goal at `t_s` after entry, in [0, 1] (0 for non-finite `t_s`).
    pub fn alpha(&self, t_s: f64) -> f64 {
        let a = (t_s - self.hold_s) / self.ramp_s;
        if a.is_finite() { a.clamp(0.0, 1.0) } else { 0.0 }
    }

    /// True once the ramp has reached its goal.
    pub fn done(&self, t_s: f64) -> bool {
        self.alpha(t_s) >= 1.0
    }
}

/// Stand ramp (go2_rl_ws handoff: hold 0.25 s, ramp 1.5 s).
pub const STAND_RAMP: Ramp = Ramp { hold_s: 0.25, ramp_s: 1.5 };
/// Sit ramp: the same shape as the stand ramp.
pub const SIT_RAMP: Ramp = Ramp { hold_s: 0.25, ramp_s: 1.5 };
/// Emergency sit ramp: no hold (sitting starts at once), 1.5 s down with the soft gains.
pub const EMERGENCY_SIT_RAMP: Ramp = Ramp { hold_s: 0.0, ramp_s: 1.5 };

/// The ramp (goal pose, gains) of a ramped mode.
pub fn ramp_of(mode: Mode) -> Option<(Ramp, [f64; NUM_JOINTS], Gains)> {
    match mode {
        Mode::Standing => Some((STAND_RAMP, STAND_POS, GAINS_STAND)),
        Mode::Sitting => Some((SIT_RAMP, SIT_POS, GAINS_SIT)),
        Mode::EmergencySitting => Some((EMERGENCY_SIT_RAMP, SIT_POS, GAINS_EMERGENCY_SIT)),
        _ => None,
    }
}

/// True when `mode` has no ramp or its ramp has finished `t_s` after entry.
pub fn ramp_done(mode: Mode, t_s: f64) -> bool {
    ramp_of(mode).is_none_or(|(ramp, _, _)| ramp.done(t_s))
}

/// `start·(1−α) + goal·α` with α clamped to [0, 1] (go2_rl_ws `make_stand_transition_cmd`).
pub fn blend(start: &[f64; NUM_JOINTS], goal: &[f64; NUM_JOINTS], alpha: f64) -> [f64; NUM_JOINTS] {
    let a = if alpha.is_finite() { alpha.clamp(0.0, 1.0) } else { 0.0 };
    std::array::from_fn(|j| start[j] * (1.0 - a) + goal[j] * a)
}

/// Clamps each joint to its mechanical range; a non-finite value takes `fallback`'s (itself clamped).
pub fn clamp_to_range(q: &[f64; NUM_JOINTS], fallback: &[f64; NUM_JOINTS]) -> [f64; NUM_JOINTS] {
    std::array::from_fn(|j| {
        let v = if q[j].is_finite() { q[j] } else { fallback[j] };
        let v = if v.is_finite() { v } else { STAND_POS[j] };
        v.clamp(JOINT_RANGE_MIN[j], JOINT_RANGE_MAX[j])
    })
}

/// What a mode's command depends on besides the mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeEntry {
    /// Controller time the mode was entered, s.
    pub time_s: f64,
    /// Measured joint positions at entry, finite and inside the mechanical range.
    pub q: [f64; NUM_JOINTS],
}

/// The command for `mode`, `now_s` on the controller clock. `policy_targets` are the active policy's
/// joint targets (SDK order); in Walking/Pedipulation anything but 12 finite values falls back to
/// StandPos (as go2_rl_ws does on a wrong-size action), though the supervisor never lets that happen.
pub fn build(mode: Mode, entry: &ModeEntry, now_s: f64, policy_targets: Option<&[f64]>) -> LowCmd {
    let cmd = match mode {
        Mode::Idle | Mode::Killed => return LowCmd::off(),
        Mode::Standing | Mode::Sitting | Mode::EmergencySitting => {
            let (ramp, goal, gains) = ramp_of(mode).expect("ramped mode");
            let goal = clamp_to_range(&goal, &STAND_POS);
            LowCmd::pd(blend(&entry.q, &goal, ramp.alpha(now_s - entry.time_s)), gains)
        }
        Mode::Walking | Mode::Pedipulation => {
            let targets = policy_targets
                .and_then(|t| <&[f64; NUM_JOINTS]>::try_from(t).ok())
                .filter(|t| t.iter().all(|v| v.is_finite()))
                .copied()
                .unwrap_or(STAND_POS);
            LowCmd::pd(targets, GAINS_LOCO)
        }
        Mode::Damping => LowCmd::pd(entry.q, GAINS_DAMPING),
    };
    LowCmd { q: clamp_to_range(&cmd.q, &entry.q), ..cmd }
}

/// True when `cmd` is finite, its targets are inside the mechanical range, its gains are at most the
/// largest mode gains (kp ≤ 50, kd ≤ 10), dq and τ are zero, and disabled motors have zero gains.
pub fn is_bounded(cmd: &LowCmd) -> bool {
    cmd.is_finite()
        && (0..NUM_JOINTS).all(|j| {
            let gains_ok = (0.0..=GAINS_STAND.kp).contains(&cmd.kp[j]) && (0.0..=GAINS_SIT.kd).contains(&cmd.kd[j]);
            let off_ok = cmd.enabled[j] || (cmd.kp[j] == 0.0 && cmd.kd[j] == 0.0);
            let q_ok = !cmd.enabled[j] || (JOINT_RANGE_MIN[j]..=JOINT_RANGE_MAX[j]).contains(&cmd.q[j]);
            gains_ok && off_ok && q_ok && cmd.dq[j] == 0.0 && cmd.tau[j] == 0.0
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::go2::{GAINS_KILLED, LOCOMOTION_DEFAULT_POS};

    fn entry_at(q: [f64; NUM_JOINTS]) -> ModeEntry {
        ModeEntry { time_s: 10.0, q: clamp_to_range(&q, &STAND_POS) }
    }

    fn sit_clamped() -> [f64; NUM_JOINTS] {
        clamp_to_range(&SIT_POS, &STAND_POS)
    }

    #[test]
    fn ramp_holds_then_moves_linearly() {
        let r = STAND_RAMP;
        assert_eq!(r.alpha(0.0), 0.0);
        assert_eq!(r.alpha(0.25), 0.0);
        assert!((r.alpha(1.0) - 0.5).abs() < 1e-12);
        assert_eq!(r.alpha(1.75), 1.0);
        assert_eq!(r.alpha(100.0), 1.0);
        assert_eq!(r.alpha(f64::NAN), 0.0);
        assert!(!r.done(1.74) && r.done(1.75));
    }

    #[test]
    fn stand_command_follows_the_ramp_from_the_entry_pose() {
        let e = entry_at(sit_clamped());
        let hold = build(Mode::Standing, &e, 10.2, None);
        assert_eq!(hold.q, e.q);
        assert_eq!((hold.kp[0], hold.kd[0]), (GAINS_STAND.kp, GAINS_STAND.kd));
        let mid = build(Mode::Standing, &e, 11.0, None);
        for ((m, e), s) in mid.q.iter().zip(e.q).zip(STAND_POS) {
            assert!((m - 0.5 * (e + s)).abs() < 1e-9);
        }
        assert_eq!(build(Mode::Standing, &e, 11.75, None).q, STAND_POS);
        assert!(ramp_done(Mode::Standing, 1.75) && !ramp_done(Mode::Standing, 1.0));
    }

    #[test]
    fn sit_commands_ramp_to_the_clamped_sit_pose() {
        let e = entry_at(STAND_POS);
        let sit = build(Mode::Sitting, &e, 12.0, None);
        assert_eq!(sit.q, sit_clamped());
        assert_eq!(sit.kp[0], GAINS_SIT.kp);
        // Emergency sit starts moving at once, with the soft gains.
        let es = build(Mode::EmergencySitting, &e, 10.15, None);
        assert!(es.q != e.q);
        assert_eq!((es.kp[5], es.kd[5]), (GAINS_EMERGENCY_SIT.kp, GAINS_EMERGENCY_SIT.kd));
        assert_eq!(build(Mode::EmergencySitting, &e, 11.5, None).q, sit_clamped());
        // The clamp keeps the calves inside the mechanical range.
        assert_eq!(sit_clamped()[2], JOINT_RANGE_MIN[2]);
    }

    #[test]
    fn off_modes_send_motors_off() {
        for m in [Mode::Idle, Mode::Killed] {
            let c = build(m, &entry_at(STAND_POS), 0.0, Some(&STAND_POS));
            assert_eq!(c, LowCmd::off());
            assert_eq!(c.kp[0], GAINS_KILLED.kp);
        }
    }

    #[test]
    fn damping_holds_the_entry_pose() {
        let mut q = STAND_POS;
        q[1] = 1.3;
        let c = build(Mode::Damping, &entry_at(q), 99.0, None);
        assert_eq!(c.q, q);
        assert_eq!((c.kp[0], c.kd[0]), (GAINS_DAMPING.kp, GAINS_DAMPING.kd));
    }

    #[test]
    fn policy_modes_send_clamped_targets_with_loco_gains() {
        let mut t = LOCOMOTION_DEFAULT_POS;
        t[2] = -9.0;
        let c = build(Mode::Walking, &entry_at(STAND_POS), 0.0, Some(&t));
        assert_eq!(c.q[2], JOINT_RANGE_MIN[2]);
        assert_eq!(c.q[0], t[0]);
        assert_eq!((c.kp[0], c.kd[0]), (GAINS_LOCO.kp, GAINS_LOCO.kd));
        for bad in [&[0.0; 11][..], &[f64::NAN; 12][..]] {
            assert_eq!(build(Mode::Pedipulation, &entry_at(STAND_POS), 0.0, Some(bad)).q, STAND_POS);
        }
        assert_eq!(build(Mode::Walking, &entry_at(STAND_POS), 0.0, None).q, STAND_POS);
    }

    #[test]
    fn every_mode_command_is_bounded() {
        let e = entry_at(SIT_POS);
        for m in Mode::ALL {
            for t in [0.0, 0.3, 1.0, 5.0, f64::NAN] {
                assert!(is_bounded(&build(m, &e, 10.0 + t, Some(&[f64::INFINITY; 12]))), "{m:?} {t}");
            }
        }
    }

    #[test]
    fn clamp_replaces_non_finite_by_the_fallback() {
        let mut q = STAND_POS;
        q[4] = f64::NAN;
        let mut fb = SIT_POS;
        fb[4] = 1.2;
        assert_eq!(clamp_to_range(&q, &fb)[4], 1.2);
        fb[4] = f64::NAN;
        assert_eq!(clamp_to_range(&q, &fb)[4], STAND_POS[4]);
    }
}
