//! The 8-mode controller FSM: which request is allowed now, and the next mode (paper V
//! "Sim-to-Real"; go2-facts.md §1.1 `mode_state_machine.cpp`, §1.2 buttons, §1.3 entry gates).
//!
//! Pure logic: [`next_mode`] maps (mode, this tick's requests, [`Status`]) to the next mode. The
//! supervisor's fault overrides and the joint-limit guard are applied afterwards, by the controller.
//!
//! Priorities and latching are go2_rl_ws's: kill > soft_abort > emergency_sit > stand > sit >
//! pedipulate > start; Sitting and EmergencySitting end in Idle on a good sit; every other mode
//! stays latched until a request moves it. Where go2_rl_ws is loose this FSM is strict:
//! - a request not allowed now is **refused with a [`Refusal`]** instead of being silently ignored,
//!   and re-requesting the current mode is refused (`AlreadyIn`) so the console can grey it out;
//! - **Killed is left only by an operator's Stand or Sit** (go2_rl_ws accepts any stand, and a start
//!   with a good stand); SoftAbort, Start, Pedipulate and every autonomy request are refused there;
//! - Start needs Standing with a good stand (finished ramp, every joint within 0.3 rad), or
//!   Pedipulation; go2_rl_ws accepts `start && good_stand` from any mode, Idle and Damping included;
//! - Pedipulate from Standing needs a good stand; Start and Pedipulate both need a fresh valid
//!   action of their policy (go2_rl_ws gates only pedipulation, and only optionally);
//! - while a Damping fault is present (stale or invalid sensors, tilt) only Kill and SoftAbort pass;
//! - Sitting / EmergencySitting end in Idle on a good sit **once their ramp has finished**, so the
//!   motors are not switched off half-way down;
//! - the highest-priority request of the tick decides even when it is refused; lower ones are
//!   refused as `Outranked` (go2_rl_ws: a second button never acts when a higher one is held);
//! - autonomy requests are refused while autonomy is disarmed, and every autonomy request of a tick
//!   that also has an operator request is refused (`OperatorPrecedence`): the operator always wins.

pub use felis_shared::modes::{Mode, Refusal, Request, RequestSource, RequestVerdict};

/// What the FSM needs to know about the robot this tick (go2_rl_ws `StatusFlags`, extended).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Status {
    /// Every joint within 0.3 rad of StandPos.
    pub good_stand: bool,
    /// Every joint within 0.3 rad of SitPos.
    pub good_sit: bool,
    /// The current mode's stand/sit ramp has finished (true in modes without a ramp).
    pub ramp_done: bool,
    /// The locomotion policy's latest action is valid and at most 100 ms old.
    pub walking_ready: bool,
    /// The pedipulation policy's latest action is valid and at most 100 ms old.
    pub pedipulation_ready: bool,
    /// Autonomy requests are accepted.
    pub autonomy_armed: bool,
    /// A condition that forces Damping is present (its cause), e.g. stale sensors or base tilt.
    pub fault: Option<String>,
}

/// A request as submitted this tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Submitted {
    /// The request.
    pub request: Request,
    /// Who sent it.
    pub source: RequestSource,
}

impl Submitted {
    /// An operator request.
    pub fn operator(request: Request) -> Self {
        Self { request, source: RequestSource::Operator }
    }

    /// An autonomy request.
    pub fn autonomy(request: Request) -> Self {
        Self { request, source: RequestSource::Autonomy }
    }
}

/// What one FSM update decided.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Decision {
    /// The next mode.
    pub mode: Mode,
    /// The request that was applied, if any.
    pub applied: Option<Submitted>,
    /// A refusal for every submitted request that was not applied, in submission order.
    pub refused: Vec<(Submitted, Refusal)>,
    /// The push (F1) was triggered.
    pub push: bool,
}

/// Where `request` from `source` leads from `mode`, or why it is refused (ignoring other requests of
/// the same tick). Push leads to the current mode (it triggers the push, it does not move the FSM).
pub fn check(mode: Mode, request: Request, source: RequestSource, status: &Status) -> Result<Mode, Refusal> {
    use Request as R;
    if source == RequestSource::Autonomy && !status.autonomy_armed {
        return Err(Refusal::AutonomyDisarmed);
    }
    if request == R::Kill {
        return Ok(Mode::Killed);
    }
    if mode == Mode::Killed {
        if !matches!(request, R::Stand | R::Sit) || source != RequestSource::Operator {
            return Err(Refusal::Killed);
        }
    } else if request == R::SoftAbort {
        return Ok(Mode::Damping);
    }
    if let Some(cause) = &status.fault {
        return Err(Refusal::FaultActive(cause.clone()));
    }
    let target = match request {
        R::Kill | R::SoftAbort => unreachable!("handled above"),
        R::EmergencySit => Mode::EmergencySitting,
        R::Stand => Mode::Standing,
        R::Sit => Mode::Sitting,
        R::Pedipulate => {
            match mode {
                Mode::Walking => {}
                Mode::Standing if status.good_stand && status.ramp_done => {}
                Mode::Standing => return Err(Refusal::NotGoodStand),
                Mode::Pedipulation => return Err(Refusal::AlreadyIn(mode)),
                _ => return Err(Refusal::PedipulateNotFromHere(mode)),
            }
            if !status.pedipulation_ready {
                return Err(Refusal::PolicyNotReady(Mode::Pedipulation));
            }
            Mode::Pedipulation
        }
        R::Start => {
            match mode {
                Mode::Pedipulation => {}
                Mode::Standing if status.good_stand && status.ramp_done => {}
                Mode::Standing => return Err(Refusal::NotGoodStand),
                Mode::Walking => return Err(Refusal::AlreadyIn(mode)),
                _ => return Err(Refusal::StartNotFromHere(mode)),
            }
            if !status.walking_ready {
                return Err(Refusal::PolicyNotReady(Mode::Walking));
            }
            Mode::Walking
        }
        R::Push => {
            if mode != Mode::Pedipulation {
                return Err(Refusal::PushOnlyInPedipulation(mode));
            }
            return Ok(mode);
        }
    };
    if target == mode {
        return Err(Refusal::AlreadyIn(mode));
    }
    Ok(target)
}

/// For every request, highest priority first: allowed now from `source`, or why not. The console
/// enables a button only when its verdict is allowed.
pub fn allowed_requests(mode: Mode, status: &Status, source: RequestSource) -> Vec<RequestVerdict> {
    Request::BY_PRIORITY
        .iter()
        .map(|&request| RequestVerdict { request, refusal: check(mode, request, source, status).err() })
        .collect()
}

/// One FSM update (go2_rl_ws `update()`): apply the highest-priority request of the winning source,
/// else the completion transitions (Sitting / EmergencySitting → Idle on a good sit), else stay.
pub fn next_mode(mode: Mode, requests: &[Submitted], status: &Status) -> Decision {
    let operator_present = requests.iter().any(|s| s.source == RequestSource::Operator);
    let contender = |s: &Submitted| !(operator_present && s.source == RequestSource::Autonomy);
    // The first of the highest-priority requests of the winning source.
    let best = (0..requests.len())
        .filter(|&i| contender(&requests[i]))
        .min_by_key(|&i| (requests[i].request.rank(), i));
    let mut decision = Decision { mode, applied: None, refused: Vec::new(), push: false };
    for (i, &s) in requests.iter().enumerate() {
        let refusal = if !contender(&s) {
            Some(Refusal::OperatorPrecedence)
        } else if Some(i) != best {
            Some(Refusal::Outranked(best.map_or(s.request, |b| requests[b].request)))
        } else {
            match check(mode, s.request, s.source, status) {
                Ok(target) => {
                    decision.mode = target;
                    decision.applied = Some(s);
                    decision.push = s.request == Request::Push;
                    None
                }
                Err(why) => Some(why),
            }
        };
        if let Some(why) = refusal {
            decision.refused.push((s, why));
        }
    }
    let moved = decision.applied.is_some_and(|a| a.request != Request::Push);
    if !moved && matches!(mode, Mode::Sitting | Mode::EmergencySitting) && status.good_sit && status.ramp_done {
        decision.mode = Mode::Idle;
    }
    decision
}

#[cfg(test)]
mod tests {
    use super::*;
    use Mode as M;
    use Request as R;

    fn ready() -> Status {
        Status {
            good_stand: true,
            good_sit: false,
            ramp_done: true,
            walking_ready: true,
            pedipulation_ready: true,
            autonomy_armed: true,
            fault: None,
        }
    }

    fn op(mode: Mode, reqs: &[Request], status: &Status) -> Mode {
        let reqs: Vec<_> = reqs.iter().map(|&r| Submitted::operator(r)).collect();
        next_mode(mode, &reqs, status).mode
    }

    #[test]
    fn kill_wins_over_everything_from_every_mode() {
        for m in M::ALL {
            assert_eq!(op(m, &[R::Stand, R::SoftAbort, R::Kill, R::EmergencySit], &ready()), M::Killed);
        }
    }

    #[test]
    fn soft_abort_beats_emergency_sit_and_reaches_damping_except_from_killed() {
        for m in M::ALL {
            let got = op(m, &[R::EmergencySit, R::SoftAbort, R::Stand], &ready());
            assert_eq!(got, if m == M::Killed { M::Killed } else { M::Damping }, "from {m:?}");
        }
    }

    #[test]
    fn emergency_sit_beats_stand_and_sit() {
        assert_eq!(op(M::Walking, &[R::Stand, R::Sit, R::EmergencySit], &ready()), M::EmergencySitting);
    }

    #[test]
    fn stand_beats_sit_and_sit_beats_pedipulate() {
        assert_eq!(op(M::Walking, &[R::Sit, R::Stand], &ready()), M::Standing);
        assert_eq!(op(M::Walking, &[R::Pedipulate, R::Sit], &ready()), M::Sitting);
    }

    #[test]
    fn pedipulate_beats_start() {
        assert_eq!(op(M::Walking, &[R::Start, R::Pedipulate], &ready()), M::Pedipulation);
    }

    #[test]
    fn pedipulate_only_from_standing_or_walking() {
        assert_eq!(op(M::Standing, &[R::Pedipulate], &ready()), M::Pedipulation);
        assert_eq!(op(M::Walking, &[R::Pedipulate], &ready()), M::Pedipulation);
        for m in [M::Idle, M::Sitting, M::EmergencySitting, M::Damping] {
            assert_eq!(check(m, R::Pedipulate, RequestSource::Operator, &ready()), Err(Refusal::PedipulateNotFromHere(m)));
        }
        assert_eq!(check(M::Pedipulation, R::Pedipulate, RequestSource::Operator, &ready()), Err(Refusal::AlreadyIn(M::Pedipulation)));
        let no_pedi = Status { pedipulation_ready: false, ..ready() };
        assert_eq!(check(M::Walking, R::Pedipulate, RequestSource::Operator, &no_pedi), Err(Refusal::PolicyNotReady(M::Pedipulation)));
        let wobbly = Status { good_stand: false, ..ready() };
        assert_eq!(check(M::Standing, R::Pedipulate, RequestSource::Operator, &wobbly), Err(Refusal::NotGoodStand));
    }

    #[test]
    fn start_from_pedipulation_or_a_good_stand_only() {
        assert_eq!(op(M::Pedipulation, &[R::Start], &Status { good_stand: false, ..ready() }), M::Walking);
        assert_eq!(op(M::Standing, &[R::Start], &ready()), M::Walking);
        let ramping = Status { ramp_done: false, ..ready() };
        assert_eq!(check(M::Standing, R::Start, RequestSource::Operator, &ramping), Err(Refusal::NotGoodStand));
        let wobbly = Status { good_stand: false, ..ready() };
        assert_eq!(check(M::Standing, R::Start, RequestSource::Operator, &wobbly), Err(Refusal::NotGoodStand));
        // Stricter than go2_rl_ws: not from Idle or Damping even with a good stand.
        for m in [M::Idle, M::Sitting, M::EmergencySitting, M::Damping] {
            assert_eq!(check(m, R::Start, RequestSource::Operator, &ready()), Err(Refusal::StartNotFromHere(m)));
        }
        let no_loco = Status { walking_ready: false, ..ready() };
        assert_eq!(check(M::Standing, R::Start, RequestSource::Operator, &no_loco), Err(Refusal::PolicyNotReady(M::Walking)));
    }

    #[test]
    fn sitting_and_emergency_sitting_end_in_idle_on_good_sit_after_the_ramp() {
        let sat = Status { good_sit: true, good_stand: false, ..ready() };
        assert_eq!(op(M::Sitting, &[], &sat), M::Idle);
        assert_eq!(op(M::EmergencySitting, &[], &sat), M::Idle);
        assert_eq!(op(M::Sitting, &[], &Status { ramp_done: false, ..sat.clone() }), M::Sitting);
        assert_eq!(op(M::Sitting, &[], &Status { good_sit: false, ..sat.clone() }), M::Sitting);
        // A request beats the completion transition.
        assert_eq!(op(M::Sitting, &[R::Stand], &sat), M::Standing);
        // Other modes do not complete.
        for m in [M::Standing, M::Walking, M::Pedipulation, M::Damping, M::Killed, M::Idle] {
            assert_eq!(op(m, &[], &sat), m);
        }
    }

    #[test]
    fn modes_latch_without_requests() {
        for m in M::ALL {
            let st = Status { good_sit: false, ..ready() };
            assert_eq!(op(m, &[], &st), m);
        }
    }

    #[test]
    fn killed_is_left_only_by_an_operator_stand_or_sit() {
        let st = ready();
        assert_eq!(op(M::Killed, &[R::Stand], &st), M::Standing);
        assert_eq!(op(M::Killed, &[R::Sit], &st), M::Sitting);
        for r in [R::SoftAbort, R::EmergencySit, R::Start, R::Pedipulate, R::Push] {
            assert_eq!(check(M::Killed, r, RequestSource::Operator, &st), Err(Refusal::Killed), "{r:?}");
        }
        assert_eq!(check(M::Killed, R::Stand, RequestSource::Autonomy, &st), Err(Refusal::Killed));
        assert_eq!(check(M::Killed, R::Kill, RequestSource::Operator, &st), Ok(M::Killed));
    }

    #[test]
    fn re_requesting_the_current_mode_is_refused() {
        let st = ready();
        assert_eq!(check(M::Standing, R::Stand, RequestSource::Operator, &st), Err(Refusal::AlreadyIn(M::Standing)));
        assert_eq!(check(M::Sitting, R::Sit, RequestSource::Operator, &st), Err(Refusal::AlreadyIn(M::Sitting)));
        assert_eq!(
            check(M::EmergencySitting, R::EmergencySit, RequestSource::Operator, &st),
            Err(Refusal::AlreadyIn(M::EmergencySitting))
        );
        assert_eq!(check(M::Walking, R::Start, RequestSource::Operator, &st), Err(Refusal::AlreadyIn(M::Walking)));
    }

    #[test]
    fn push_only_in_pedipulation_and_keeps_the_mode() {
        let d = next_mode(M::Pedipulation, &[Submitted::operator(R::Push)], &ready());
        assert_eq!((d.mode, d.push), (M::Pedipulation, true));
        for m in M::ALL.into_iter().filter(|&m| m != M::Pedipulation && m != M::Killed) {
            let d = next_mode(m, &[Submitted::operator(R::Push)], &ready());
            assert!(!d.push);
            assert_eq!(d.refused, vec![(Submitted::operator(R::Push), Refusal::PushOnlyInPedipulation(m))]);
        }
    }

    #[test]
    fn a_present_fault_refuses_all_but_kill_and_soft_abort() {
        let st = Status { fault: Some("sensor stale".into()), ..ready() };
        for r in [R::EmergencySit, R::Stand, R::Sit, R::Pedipulate, R::Start, R::Push] {
            assert!(matches!(check(M::Damping, r, RequestSource::Operator, &st), Err(Refusal::FaultActive(_))), "{r:?}");
        }
        assert_eq!(check(M::Walking, R::SoftAbort, RequestSource::Operator, &st), Ok(M::Damping));
        assert_eq!(check(M::Damping, R::Kill, RequestSource::Operator, &st), Ok(M::Killed));
    }

    #[test]
    fn the_highest_request_decides_even_when_refused() {
        // Stand while standing is refused; the lower Sit does not act instead.
        let d = next_mode(M::Standing, &[Submitted::operator(R::Sit), Submitted::operator(R::Stand)], &ready());
        assert_eq!(d.mode, M::Standing);
        assert_eq!(
            d.refused,
            vec![
                (Submitted::operator(R::Sit), Refusal::Outranked(R::Stand)),
                (Submitted::operator(R::Stand), Refusal::AlreadyIn(M::Standing)),
            ]
        );
    }

    #[test]
    fn operator_wins_over_autonomy_in_the_same_tick() {
        let reqs = [Submitted::autonomy(R::Kill), Submitted::operator(R::Start)];
        let d = next_mode(M::Standing, &reqs, &ready());
        assert_eq!(d.mode, M::Walking);
        assert_eq!(d.applied, Some(Submitted::operator(R::Start)));
        assert_eq!(d.refused, vec![(Submitted::autonomy(R::Kill), Refusal::OperatorPrecedence)]);
    }

    #[test]
    fn autonomy_acts_when_armed_and_is_refused_when_disarmed() {
        let d = next_mode(M::Standing, &[Submitted::autonomy(R::Start)], &ready());
        assert_eq!(d.mode, M::Walking);
        let disarmed = Status { autonomy_armed: false, ..ready() };
        let d = next_mode(M::Standing, &[Submitted::autonomy(R::Kill)], &disarmed);
        assert_eq!(d.mode, M::Standing);
        assert_eq!(d.refused, vec![(Submitted::autonomy(R::Kill), Refusal::AutonomyDisarmed)]);
    }

    #[test]
    fn allowed_requests_lists_every_request_with_reasons() {
        let v = allowed_requests(M::Idle, &Status { good_stand: false, ..ready() }, RequestSource::Operator);
        assert_eq!(v.len(), 8);
        let allowed: Vec<_> = v.iter().filter(|v| v.is_allowed()).map(|v| v.request).collect();
        assert_eq!(allowed, vec![R::Kill, R::SoftAbort, R::EmergencySit, R::Stand, R::Sit]);
        let v = allowed_requests(M::Pedipulation, &ready(), RequestSource::Operator);
        let allowed: Vec<_> = v.iter().filter(|v| v.is_allowed()).map(|v| v.request).collect();
        assert_eq!(allowed, vec![R::Kill, R::SoftAbort, R::EmergencySit, R::Stand, R::Sit, R::Start, R::Push]);
        let v = allowed_requests(M::Killed, &ready(), RequestSource::Operator);
        let allowed: Vec<_> = v.iter().filter(|v| v.is_allowed()).map(|v| v.request).collect();
        assert_eq!(allowed, vec![R::Kill, R::Stand, R::Sit]);
        assert!(v.iter().all(|v| v.is_allowed() || v.refusal == Some(Refusal::Killed)));
    }
}
