//! The mission's phase logic as a pure function (paper IV "Testing", V "Sim-to-Real"): given what
//! one control tick established ([`Tick`]), [`next`] says whether the mission stays, waits for an
//! operator's confirmation, asks the FSM for a mode, enters the next phase or fails, and how the
//! robot is brought to rest then. The orchestrator gathers the facts (perception, goal error, the
//! controller's report) and carries the transition out; this file holds every rule of the
//! sequence Perceive → PlanBase → Navigate → Settle → Pedipulate → Push → ReturnHome → Done, and
//! is tested without a simulator.

use felis_shared::modes::{Mode, Request};

use super::config::MissionConfig;
use super::phase::{Confirmation, Failure, Phase};
use super::policies::NavigationMode;

/// The stand ramp (1.75 s) must have ended in a good stand by then, s.
pub const STAND_TIMEOUT_S: f64 = 6.0;

/// How the robot is brought to rest when a mission fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// Nothing to stop: the robot stands or the safe mode is already chosen.
    None,
    /// SoftAbort when a policy drives the robot (walking, pedipulating), else nothing.
    PolicyDriven,
    /// Back to Standing.
    Stand,
}

/// What the mission does after this tick.
#[derive(Debug, Clone, PartialEq)]
pub enum Transition {
    /// Stay in the phase.
    Stay,
    /// Wait for the operator's confirmation.
    Await(Confirmation),
    /// Ask the FSM for a mode, staying in the phase.
    Ask(Request),
    /// Enter the phase (with its entry actions: the FSM request, the foot's ramp, ...).
    Enter(Phase),
    /// End the mission.
    Fail(Failure, Stop),
}

/// The outcome of a perception run this tick, in Perceive.
#[derive(Debug, Clone, PartialEq)]
pub enum Perceived {
    /// No run this tick (not due, or no cloud yet).
    Nothing,
    /// The pipeline failed on the cloud.
    Error(String),
    /// A target with a plan.
    Plan,
    /// No target yet.
    NoTarget,
    /// The cloud rules the push out (several objects, no contact point).
    Refused(Failure),
}

/// What one control tick established, for [`next`].
#[derive(Debug, Clone)]
pub struct Tick<'a> {
    /// Mission time, s.
    pub now_s: f64,
    /// Time in the current phase, s.
    pub in_phase_s: f64,
    /// Controller mode after this tick.
    pub mode: Mode,
    /// The controller's stand status: the ramp ended and the stand is good.
    pub good_stand: bool,
    pub ramp_done: bool,
    /// Since when the robot has stood well, s (Perceive).
    pub stood_since_s: Option<f64>,
    /// The perception run of this tick (Perceive).
    pub perceived: Perceived,
    /// The operator's confirmation given for this tick (every one with `auto_confirm`).
    pub confirmed: Option<Confirmation>,
    /// Distance to the base-pose goal when planned, m (PlanBase).
    pub goal_distance_m: f64,
    /// A walking policy (locomotion, navigation) that is missing, and why (PlanBase).
    pub missing_walk_policy: Option<(&'static str, String)>,
    /// Why the pedipulation policy is missing (Settle).
    pub missing_pedipulation_policy: Option<String>,
    /// Distance and heading error to the goal now, m and rad (Navigate).
    pub goal_error: (f64, f64),
    /// The goal counts as reached (route behind, within the reach thresholds) since then, s.
    pub reached_since_s: Option<f64>,
    /// Horizontal base speed, m/s (Settle).
    pub speed_mps: f64,
    /// The docking command holds the base at the goal while the operator is awaited (Settle).
    pub holding_goal: bool,
    /// The push spline, or why it could not be built (Pedipulate).
    pub spline: Option<Result<(), Failure>>,
    /// Time since the push trigger, s, and the spline's duration, s (Push).
    pub since_push_s: f64,
    pub spline_duration_s: f64,
    /// A request of the mission's is still waiting for the FSM's verdict.
    pub request_pending: bool,
    /// How the base gets to the goal.
    pub nav_mode: NavigationMode,
    /// The mission's settings.
    pub cfg: &'a MissionConfig,
}

impl Tick<'_> {
    fn confirmed(&self, c: Confirmation) -> bool {
        self.cfg.auto_confirm || self.confirmed == Some(c)
    }

    /// Within `d_max` of the goal and `yaw_max_deg` of its heading.
    fn within(&self, d_max: f64, yaw_max_deg: f64) -> bool {
        let (d, yaw) = self.goal_error;
        d <= d_max && yaw.abs() <= yaw_max_deg.to_radians()
    }
}

/// The transition of `phase` after the tick `t`.
pub fn next(phase: Phase, t: &Tick) -> Transition {
    let cfg = t.cfg;
    match phase {
        Phase::Perceive => {
            let Some(stood_since) = t.stood_since_s else {
                return if t.now_s > STAND_TIMEOUT_S {
                    Transition::Fail(Failure::Refused { request: "Stand".into(), reason: format!("no good stand after {STAND_TIMEOUT_S} s") }, Stop::None)
                } else {
                    Transition::Stay
                };
            };
            match &t.perceived {
                Perceived::Nothing => Transition::Stay,
                Perceived::Error(e) => Transition::Fail(Failure::NoPlan { reason: e.clone() }, Stop::None),
                Perceived::Plan => Transition::Enter(Phase::PlanBase),
                Perceived::NoTarget if t.now_s - stood_since > cfg.perceive_timeout_s => {
                    Transition::Fail(Failure::NoObject { waited_s: t.now_s - stood_since }, Stop::None)
                }
                Perceived::NoTarget => Transition::Stay,
                Perceived::Refused(f) => Transition::Fail(f.clone(), Stop::None),
            }
        }
        Phase::PlanBase => {
            if t.goal_distance_m > cfg.max_goal_distance_m {
                return Transition::Fail(Failure::OutOfReach { distance_m: t.goal_distance_m, limit_m: cfg.max_goal_distance_m }, Stop::None);
            }
            if !t.confirmed(Confirmation::ArmNavigation) {
                return Transition::Await(Confirmation::ArmNavigation);
            }
            match (t.nav_mode, &t.missing_walk_policy) {
                (NavigationMode::Teleport, _) => Transition::Enter(Phase::Settle),
                (NavigationMode::Policy, Some((name, reason))) => {
                    Transition::Fail(Failure::PolicyUnavailable { policy: (*name).into(), reason: reason.clone() }, Stop::None)
                }
                (NavigationMode::Policy, None) => Transition::Enter(Phase::Navigate),
            }
        }
        Phase::Navigate => {
            if t.mode != Mode::Walking {
                return Transition::Stay; // Start is applied on the next tick.
            }
            let converged = t.reached_since_s.is_some_and(|since| t.within(cfg.fine_position_m, cfg.fine_yaw_deg) || t.now_s - since >= cfg.converge_s);
            if converged {
                Transition::Enter(Phase::Settle)
            } else if t.in_phase_s > cfg.navigate_timeout_s {
                let (d, yaw) = t.goal_error;
                Transition::Fail(Failure::NavigationTimeout { timeout_s: cfg.navigate_timeout_s, distance_m: d, yaw_deg: yaw.to_degrees() }, Stop::Stand)
            } else {
                Transition::Stay
            }
        }
        Phase::Settle => {
            if t.in_phase_s < cfg.settle_s {
                return Transition::Stay;
            }
            if !settled(t) {
                return if t.in_phase_s > cfg.settle_timeout_s {
                    Transition::Fail(Failure::NotSettled { timeout_s: cfg.settle_timeout_s, speed_mps: t.speed_mps, good_stand: t.good_stand }, Stop::PolicyDriven)
                } else {
                    Transition::Stay
                };
            }
            if !t.confirmed(Confirmation::EnterPedipulation) {
                return Transition::Await(Confirmation::EnterPedipulation);
            }
            match &t.missing_pedipulation_policy {
                Some(reason) => Transition::Fail(Failure::PolicyUnavailable { policy: "pedipulation".into(), reason: reason.clone() }, Stop::Stand),
                None => Transition::Enter(Phase::Pedipulate),
            }
        }
        Phase::Pedipulate => {
            if !pedipulation_held(t) {
                return Transition::Stay;
            }
            match &t.spline {
                Some(Err(f)) => Transition::Fail(f.clone(), Stop::PolicyDriven),
                None => Transition::Stay,
                Some(Ok(())) if !t.confirmed(Confirmation::TriggerPush) => Transition::Await(Confirmation::TriggerPush),
                Some(Ok(())) => Transition::Enter(Phase::Push),
            }
        }
        Phase::Push => {
            if t.since_push_s >= t.spline_duration_s {
                Transition::Enter(Phase::ReturnHome)
            } else {
                Transition::Stay
            }
        }
        Phase::ReturnHome => {
            if t.in_phase_s < cfg.return_hold_s {
                Transition::Stay
            } else if t.mode == Mode::Pedipulation && !t.request_pending {
                Transition::Ask(Request::Stand)
            } else if t.mode == Mode::Standing {
                Transition::Enter(Phase::Done)
            } else {
                Transition::Stay
            }
        }
        Phase::Done | Phase::Failed => Transition::Stay,
    }
}

/// Settle: the base is ready for Pedipulate. From Standing that needs a good stand (FSM), from
/// Walking a still base; while the docking command holds the goal for the operator, the base
/// counts as settled.
pub fn settled(t: &Tick) -> bool {
    let steady = t.mode != Mode::Standing || (t.good_stand && t.ramp_done);
    t.holding_goal || (t.speed_mps <= t.cfg.settled_speed_mps && steady)
}

/// Pedipulate: the FSM is in Pedipulation and the foot has been held at home long enough.
pub fn pedipulation_held(t: &Tick) -> bool {
    t.mode == Mode::Pedipulation && t.in_phase_s >= t.cfg.pedipulate_hold_s
}

/// Whether the stand counts (Perceive): the report's status is the previous mode's, so the first
/// Standing tick still carries Idle's; both modes must be Standing.
pub fn stood(prev_mode: Mode, mode: Mode, ramp_done: bool, good_stand: bool) -> bool {
    prev_mode == Mode::Standing && mode == Mode::Standing && ramp_done && good_stand
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tick(cfg: &MissionConfig) -> Tick<'_> {
        Tick {
            now_s: 10.0,
            in_phase_s: 1.0,
            mode: Mode::Standing,
            good_stand: true,
            ramp_done: true,
            stood_since_s: Some(2.0),
            perceived: Perceived::Nothing,
            confirmed: None,
            goal_distance_m: 1.0,
            missing_walk_policy: None,
            missing_pedipulation_policy: None,
            goal_error: (1.0, 0.0),
            reached_since_s: None,
            speed_mps: 0.0,
            holding_goal: false,
            spline: None,
            since_push_s: 0.0,
            spline_duration_s: 1.0,
            request_pending: false,
            nav_mode: NavigationMode::Policy,
            cfg,
        }
    }

    fn manual() -> MissionConfig {
        MissionConfig { auto_confirm: false, ..MissionConfig::default() }
    }

    #[test]
    fn perceive_waits_for_a_stand_then_plans_or_times_out() {
        let cfg = manual();
        let t = Tick { stood_since_s: None, now_s: 5.0, ..tick(&cfg) };
        assert_eq!(next(Phase::Perceive, &t), Transition::Stay);
        let t = Tick { now_s: STAND_TIMEOUT_S + 0.1, ..t };
        assert!(matches!(next(Phase::Perceive, &t), Transition::Fail(Failure::Refused { .. }, Stop::None)));
        let t = Tick { perceived: Perceived::Plan, ..tick(&cfg) };
        assert_eq!(next(Phase::Perceive, &t), Transition::Enter(Phase::PlanBase));
        // No target: keep scanning until the perceive timeout after the stand.
        let t = Tick { perceived: Perceived::NoTarget, now_s: 2.0 + cfg.perceive_timeout_s, ..tick(&cfg) };
        assert_eq!(next(Phase::Perceive, &t), Transition::Stay);
        let t = Tick { now_s: 2.1 + cfg.perceive_timeout_s, ..t };
        assert!(matches!(next(Phase::Perceive, &t), Transition::Fail(Failure::NoObject { .. }, Stop::None)));
        let t = Tick { perceived: Perceived::Refused(Failure::SeveralObjects { count: 2 }), ..tick(&cfg) };
        assert_eq!(next(Phase::Perceive, &t), Transition::Fail(Failure::SeveralObjects { count: 2 }, Stop::None));
    }

    #[test]
    fn plan_base_checks_reach_then_waits_for_start_then_needs_both_walking_policies() {
        let cfg = manual();
        let t = Tick { goal_distance_m: cfg.max_goal_distance_m + 0.1, ..tick(&cfg) };
        assert!(matches!(next(Phase::PlanBase, &t), Transition::Fail(Failure::OutOfReach { .. }, Stop::None)));
        assert_eq!(next(Phase::PlanBase, &tick(&cfg)), Transition::Await(Confirmation::ArmNavigation));
        // A confirmation for another step does not arm navigation.
        let t = Tick { confirmed: Some(Confirmation::TriggerPush), ..tick(&cfg) };
        assert_eq!(next(Phase::PlanBase, &t), Transition::Await(Confirmation::ArmNavigation));
        let t = Tick { confirmed: Some(Confirmation::ArmNavigation), ..tick(&cfg) };
        assert_eq!(next(Phase::PlanBase, &t), Transition::Enter(Phase::Navigate));
        let t = Tick { missing_walk_policy: Some(("navigation", "no file".into())), ..t };
        assert!(matches!(next(Phase::PlanBase, &t), Transition::Fail(Failure::PolicyUnavailable { .. }, Stop::None)));
        let t = Tick { nav_mode: NavigationMode::Teleport, ..t };
        assert_eq!(next(Phase::PlanBase, &t), Transition::Enter(Phase::Settle));
    }

    #[test]
    fn navigate_settles_once_converged_and_times_out_into_a_stand() {
        let cfg = manual();
        let walking = Tick { mode: Mode::Walking, ..tick(&cfg) };
        assert_eq!(next(Phase::Navigate, &Tick { mode: Mode::Standing, in_phase_s: 1e6, ..walking.clone() }), Transition::Stay, "not walking yet");
        assert_eq!(next(Phase::Navigate, &walking), Transition::Stay);
        // Reached but neither fine nor converged for long enough.
        let coarse = Tick { goal_error: (cfg.fine_position_m * 2.0, 0.0), reached_since_s: Some(10.0 - cfg.converge_s / 2.0), ..walking.clone() };
        assert_eq!(next(Phase::Navigate, &coarse), Transition::Stay);
        let long = Tick { reached_since_s: Some(10.0 - cfg.converge_s), ..coarse.clone() };
        assert_eq!(next(Phase::Navigate, &long), Transition::Enter(Phase::Settle));
        let fine = Tick { goal_error: (cfg.fine_position_m / 2.0, 0.0), ..coarse };
        assert_eq!(next(Phase::Navigate, &fine), Transition::Enter(Phase::Settle));
        let late = Tick { in_phase_s: cfg.navigate_timeout_s + 0.1, ..walking };
        assert!(matches!(next(Phase::Navigate, &late), Transition::Fail(Failure::NavigationTimeout { .. }, Stop::Stand)));
    }

    #[test]
    fn settle_waits_for_a_still_base_then_the_operator() {
        let cfg = manual();
        let t = Tick { in_phase_s: cfg.settle_s / 2.0, ..tick(&cfg) };
        assert_eq!(next(Phase::Settle, &t), Transition::Stay);
        let moving = Tick { in_phase_s: cfg.settle_s, speed_mps: cfg.settled_speed_mps * 2.0, mode: Mode::Walking, ..tick(&cfg) };
        assert_eq!(next(Phase::Settle, &moving), Transition::Stay);
        let stuck = Tick { in_phase_s: cfg.settle_timeout_s + 0.1, ..moving.clone() };
        assert!(matches!(next(Phase::Settle, &stuck), Transition::Fail(Failure::NotSettled { .. }, Stop::PolicyDriven)));
        // Holding the goal for the operator counts as settled.
        let held = Tick { holding_goal: true, ..moving };
        assert_eq!(next(Phase::Settle, &held), Transition::Await(Confirmation::EnterPedipulation));
        // From Standing, a bad stand is not settled.
        let wobbly = Tick { in_phase_s: cfg.settle_s, good_stand: false, ..tick(&cfg) };
        assert_eq!(next(Phase::Settle, &wobbly), Transition::Stay);
        let ready = Tick { in_phase_s: cfg.settle_s, confirmed: Some(Confirmation::EnterPedipulation), ..tick(&cfg) };
        assert_eq!(next(Phase::Settle, &ready), Transition::Enter(Phase::Pedipulate));
        let t = Tick { missing_pedipulation_policy: Some("no file".into()), ..ready };
        assert!(matches!(next(Phase::Settle, &t), Transition::Fail(Failure::PolicyUnavailable { .. }, Stop::Stand)));
    }

    #[test]
    fn pedipulate_holds_then_needs_a_spline_and_the_trigger() {
        let cfg = manual();
        let early = Tick { mode: Mode::Pedipulation, in_phase_s: cfg.pedipulate_hold_s / 2.0, spline: Some(Ok(())), ..tick(&cfg) };
        assert_eq!(next(Phase::Pedipulate, &early), Transition::Stay);
        let held = Tick { in_phase_s: cfg.pedipulate_hold_s, ..early };
        assert_eq!(next(Phase::Pedipulate, &held), Transition::Await(Confirmation::TriggerPush));
        let bad = Tick { spline: Some(Err(Failure::NoPlan { reason: "no contact point".into() })), ..held.clone() };
        assert!(matches!(next(Phase::Pedipulate, &bad), Transition::Fail(Failure::NoPlan { .. }, Stop::PolicyDriven)));
        let go = Tick { confirmed: Some(Confirmation::TriggerPush), ..held.clone() };
        assert_eq!(next(Phase::Pedipulate, &go), Transition::Enter(Phase::Push));
        let auto = MissionConfig { auto_confirm: true, ..manual() };
        assert_eq!(next(Phase::Pedipulate, &Tick { cfg: &auto, ..held }), Transition::Enter(Phase::Push));
    }

    #[test]
    fn push_runs_the_spline_then_return_home_asks_for_a_stand_once() {
        let cfg = manual();
        let t = Tick { since_push_s: 0.5, spline_duration_s: 1.0, ..tick(&cfg) };
        assert_eq!(next(Phase::Push, &t), Transition::Stay);
        assert_eq!(next(Phase::Push, &Tick { since_push_s: 1.0, ..t }), Transition::Enter(Phase::ReturnHome));
        let back = Tick { mode: Mode::Pedipulation, in_phase_s: cfg.return_hold_s, ..tick(&cfg) };
        assert_eq!(next(Phase::ReturnHome, &back), Transition::Ask(Request::Stand));
        assert_eq!(next(Phase::ReturnHome, &Tick { request_pending: true, ..back.clone() }), Transition::Stay);
        assert_eq!(next(Phase::ReturnHome, &Tick { in_phase_s: 0.0, ..back.clone() }), Transition::Stay);
        assert_eq!(next(Phase::ReturnHome, &Tick { mode: Mode::Standing, ..back }), Transition::Enter(Phase::Done));
    }

    #[test]
    fn the_first_standing_tick_does_not_count_as_a_stand() {
        assert!(!stood(Mode::Idle, Mode::Standing, true, true));
        assert!(stood(Mode::Standing, Mode::Standing, true, true));
        assert!(!stood(Mode::Standing, Mode::Standing, false, true));
    }
}
