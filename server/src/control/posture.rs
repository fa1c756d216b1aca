//! Posture monitor: good stand / good sit, and the joint-limit guard that overrides the FSM with
//! EmergencySitting (paper V "Sim-to-Real"; go2-facts.md §1.3 monitor behaviour, §1.6 checks).
//!
//! Pure functions over joint positions (SDK order) plus one latch, [`JointLimitGuard`]. A non-finite
//! joint reading is never a good pose, never inside the soft zone and never a hard violation: invalid
//! sensors are the supervisor's fault (→ Damping), not a joint-limit one.

use felis_shared::modes::Mode;

use crate::go2::{
    MONITOR_JOINT_MAX, MONITOR_JOINT_MIN, MONITOR_SOFT_MARGIN, NUM_JOINTS, POSTURE_TOLERANCE, SIT_POS, STAND_POS,
};

/// True when every joint is within [`POSTURE_TOLERANCE`] (0.3 rad) of `target` (only q is checked,
/// as go2_rl_ws `evaluate_pose`).
pub fn near_pose(q: &[f64; NUM_JOINTS], target: &[f64; NUM_JOINTS]) -> bool {
    q.iter().zip(target).all(|(q, t)| (q - t).abs() <= POSTURE_TOLERANCE)
}

/// Every joint within 0.3 rad of StandPos.
pub fn good_stand(q: &[f64; NUM_JOINTS]) -> bool {
    near_pose(q, &STAND_POS)
}

/// Every joint within 0.3 rad of SitPos.
pub fn good_sit(q: &[f64; NUM_JOINTS]) -> bool {
    near_pose(q, &SIT_POS)
}

/// Result of [`check_joint_limits`] (go2_rl_ws `check_joint_limits`).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct LimitCheck {
    /// Some joint is outside [Min, Max]: the first such joint (SDK index) and its position.
    pub hard_violation: Option<(usize, f64)>,
    /// Every joint is inside the soft zone [Min + 0.10, Max − 0.10].
    pub all_in_soft_zone: bool,
    /// Some joint is outside the soft zone and moving toward its limit (a warning only).
    pub soft_warning: bool,
}

/// Checks joint positions (and velocities, for the soft warning) against the monitor limits.
pub fn check_joint_limits(q: &[f64; NUM_JOINTS], dq: &[f64; NUM_JOINTS]) -> LimitCheck {
    let mut out = LimitCheck { hard_violation: None, all_in_soft_zone: true, soft_warning: false };
    for j in 0..NUM_JOINTS {
        let (lo, hi) = (MONITOR_JOINT_MIN[j], MONITOR_JOINT_MAX[j]);
        let (soft_lo, soft_hi) = (lo + MONITOR_SOFT_MARGIN, hi - MONITOR_SOFT_MARGIN);
        let (q, dq) = (q[j], dq[j]);
        // Written so that NaN is outside the soft zone but not a hard violation.
        if !(q >= soft_lo && q <= soft_hi) {
            out.all_in_soft_zone = false;
        }
        if (q < lo || q > hi) && out.hard_violation.is_none() {
            out.hard_violation = Some((j, q));
        }
        if (q < soft_lo && dq < 0.0) || (q > soft_hi && dq > 0.0) {
            out.soft_warning = true;
        }
    }
    out
}

/// The joint-limit latch. It watches Walking and Pedipulation, and every mode once it has tripped; a
/// hard violation trips it and asks for EmergencySitting. It resets only when all joints are inside
/// the soft zone **and** the mode is Idle (go2-facts.md §1.3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct JointLimitGuard {
    tripped: bool,
}

impl JointLimitGuard {
    /// True once a hard violation has been seen and the reset condition has not yet held.
    pub fn tripped(&self) -> bool {
        self.tripped
    }

    /// True when the guard watches `mode`.
    pub fn watches(&self, mode: Mode) -> bool {
        self.tripped || mode.is_policy_driven()
    }

    /// One tick: returns the violating joint when the guard orders EmergencySitting now.
    ///
    /// Killed and Damping are never overridden: both are safe modes an operator or a fault chose,
    /// and both are safer than sitting down (the latch still trips, so it keeps watching).
    pub fn check(&mut self, mode: Mode, limits: &LimitCheck) -> Option<(usize, f64)> {
        let violation = limits.hard_violation.filter(|_| self.watches(mode))?;
        self.tripped = true;
        match mode {
            Mode::Killed | Mode::Damping | Mode::EmergencySitting => None,
            _ => Some(violation),
        }
    }

    /// End of tick: resets the latch when all joints are in the soft zone and the mode is Idle.
    pub fn maybe_reset(&mut self, mode: Mode, limits: &LimitCheck) {
        if self.tripped && mode == Mode::Idle && limits.all_in_soft_zone {
            self.tripped = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ZERO: [f64; NUM_JOINTS] = [0.0; NUM_JOINTS];

    #[test]
    fn stand_and_sit_poses_are_good() {
        assert!(good_stand(&STAND_POS));
        assert!(!good_sit(&STAND_POS));
        assert!(good_sit(&SIT_POS));
        assert!(!good_stand(&SIT_POS));
    }

    #[test]
    fn tolerance_is_per_joint() {
        let mut q = STAND_POS;
        q[7] += 0.299;
        assert!(good_stand(&q));
        q[7] += 0.002;
        assert!(!good_stand(&q));
        let mut q = STAND_POS;
        q[0] = f64::NAN;
        assert!(!good_stand(&q));
    }

    #[test]
    fn stand_pose_is_inside_the_soft_zone() {
        let c = check_joint_limits(&STAND_POS, &ZERO);
        assert_eq!(c, LimitCheck { hard_violation: None, all_in_soft_zone: true, soft_warning: false });
    }

    #[test]
    fn soft_zone_warns_only_when_moving_toward_the_limit() {
        let mut q = STAND_POS;
        q[1] = -0.30; // thigh: hard min −0.35, soft min −0.25
        let mut dq = ZERO;
        let c = check_joint_limits(&q, &dq);
        assert!(c.hard_violation.is_none() && !c.all_in_soft_zone && !c.soft_warning);
        dq[1] = -0.1;
        assert!(check_joint_limits(&q, &dq).soft_warning);
        dq[1] = 0.1;
        assert!(!check_joint_limits(&q, &dq).soft_warning);
    }

    #[test]
    fn hard_violation_names_the_first_joint() {
        let mut q = STAND_POS;
        q[4] = 2.05; // FL thigh > 2.0
        q[11] = -0.5; // RL calf > −0.84
        let c = check_joint_limits(&q, &ZERO);
        assert_eq!(c.hard_violation, Some((4, 2.05)));
        assert!(!c.all_in_soft_zone);
    }

    #[test]
    fn nan_is_not_in_the_soft_zone_and_not_a_violation() {
        let mut q = STAND_POS;
        q[3] = f64::NAN;
        let c = check_joint_limits(&q, &ZERO);
        assert!(c.hard_violation.is_none() && !c.all_in_soft_zone);
    }

    fn violated() -> LimitCheck {
        let mut q = STAND_POS;
        q[1] = -0.5;
        check_joint_limits(&q, &ZERO)
    }

    #[test]
    fn guard_watches_policy_modes_only_until_tripped() {
        let mut g = JointLimitGuard::default();
        assert_eq!(g.check(Mode::Standing, &violated()), None);
        assert!(!g.tripped());
        assert_eq!(g.check(Mode::Walking, &violated()), Some((1, -0.5)));
        assert!(g.tripped());
        // Tripped: it now watches every mode.
        assert_eq!(g.check(Mode::Standing, &violated()), Some((1, -0.5)));
        assert_eq!(g.check(Mode::Idle, &violated()), Some((1, -0.5)));
    }

    #[test]
    fn guard_never_overrides_damping_or_killed() {
        let mut g = JointLimitGuard::default();
        assert_eq!(g.check(Mode::Pedipulation, &violated()), Some((1, -0.5)));
        for m in [Mode::Damping, Mode::Killed, Mode::EmergencySitting] {
            assert_eq!(g.check(m, &violated()), None);
        }
    }

    #[test]
    fn guard_resets_only_in_idle_with_all_joints_in_the_soft_zone() {
        let mut g = JointLimitGuard::default();
        g.check(Mode::Walking, &violated());
        let inside = check_joint_limits(&STAND_POS, &ZERO);
        let mut q = STAND_POS;
        q[1] = -0.30; // inside the hard limits, outside the soft zone
        let soft_only = check_joint_limits(&q, &ZERO);
        g.maybe_reset(Mode::EmergencySitting, &inside);
        assert!(g.tripped());
        g.maybe_reset(Mode::Idle, &soft_only);
        assert!(g.tripped());
        g.maybe_reset(Mode::Idle, &inside);
        assert!(!g.tripped());
        assert!(!g.watches(Mode::Standing));
    }
}
