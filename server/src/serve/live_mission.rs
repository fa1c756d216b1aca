//! The mission orchestrator (issue 8, `crate::mission`) run live by `felis serve` (issue 7: the
//! console's Start / Pedipulate / Push replace the wireless controller's START / SELECT / F1, paper
//! V "Sim-to-Real"). A mission is one trial in a fresh copy of the served world (same scenario and
//! seed), ticked once per 5 ms wall tick by the sim loop; it is built off the loop's thread (the
//! policies' ONNX files load and the world compiles there) and adopted when ready.
//!
//! Here: the pure parts — the live config, the protocol's phase for a mission phase, which console
//! request gives which confirmation, and how a console request is routed while a mission runs.

use std::sync::mpsc::{self, Receiver};

use felis_shared::modes::Request;
use felis_shared::mission::MissionStage;

use crate::mission::{Confirmation, Failure, Mission, MissionConfig, NavigationMode, Phase, Policies};
use crate::sim::Scenario;

/// An operator has this long to press the next confirmation, s (the CLI's 30 s is for scripts).
pub const LIVE_CONFIRM_TIMEOUT_S: f64 = 120.0;
/// A live mission's overall limit, s (it includes the operator's waits).
pub const LIVE_MAX_MISSION_S: f64 = 300.0;

/// The mission config of a live server: `base` (the preset's, or a config file's) with the
/// mission's shipped policies (or `locomotion` when the operator gave the server one),
/// confirmations from the console, longer waits for a person.
pub fn live_config(base: &MissionConfig, locomotion: Option<&std::path::Path>) -> MissionConfig {
    let mut cfg = MissionConfig { auto_confirm: false, confirm_timeout_s: LIVE_CONFIRM_TIMEOUT_S, max_mission_s: LIVE_MAX_MISSION_S, ..base.clone() };
    if let Some(p) = locomotion {
        cfg.locomotion_onnx = p.to_path_buf();
    }
    cfg
}

/// The console's stage for a mission in `phase` (`failure`: why a Failed mission ended; an
/// operator's abort is shown as such).
pub fn stage(phase: Phase, failure: Option<&Failure>) -> MissionStage {
    match (phase, failure) {
        (Phase::Failed, Some(Failure::Aborted { .. })) => MissionStage::Aborted,
        _ => MissionStage::At(phase),
    }
}

/// The console button that gives a confirmation.
pub fn request_of(c: Confirmation) -> Request {
    match c {
        Confirmation::ArmNavigation => Request::Start,
        Confirmation::EnterPedipulation => Request::Pedipulate,
        Confirmation::TriggerPush => Request::Push,
    }
}

/// What a console request does while a mission runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Route {
    /// The confirmation the mission waits for.
    Confirm(Confirmation),
    /// An operator request for the mission's FSM (Stand, Sit, Emergency sit, Soft abort, Kill):
    /// judged by the FSM; applied, it ends the mission.
    Operator(Request),
    /// Refused with this reason.
    Refuse(String),
}

/// Routes `request` while the mission in `phase` waits for `awaiting`.
pub fn route(request: Request, phase: Phase, awaiting: Option<Confirmation>) -> Route {
    match (request, awaiting) {
        (r, Some(c)) if r == request_of(c) => Route::Confirm(c),
        (Request::Start | Request::Pedipulate | Request::Push, _) => Route::Refuse(match awaiting {
            Some(c) => format!("the mission waits for {:?}, not {request:?} (phase {phase:?})", request_of(c)),
            None => format!("the mission steps on by itself now (phase {phase:?}); {request:?} is not needed"),
        }),
        (r, _) => Route::Operator(r),
    }
}

/// Why a live mission could not be built.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The builder thread could not start.
    #[error("could not start the mission builder thread: {0}")]
    Thread(#[from] std::io::Error),
    /// The mission could not be made (world, settings).
    #[error(transparent)]
    Mission(#[from] crate::mission::MissionError),
    /// The builder thread ended without answering.
    #[error("the mission builder thread ended without a mission")]
    Vanished,
}

/// A mission being built off the loop's thread.
pub struct Pending {
    rx: Receiver<Result<Mission, crate::mission::MissionError>>,
}

impl Pending {
    /// Starts building a mission in `scenario`'s world drawn with `seed`, on the base state
    /// `state` names (with its estimator settings).
    pub fn spawn(scenario: Scenario, scenario_name: String, seed: u64, cfg: MissionConfig, state: (crate::estimation::StateSource, crate::estimation::EstimatorConfig)) -> Result<Self, BuildError> {
        let (tx, rx) = mpsc::sync_channel(1);
        std::thread::Builder::new()
            .name("felis-mission-build".into())
            .spawn(move || {
                let policies = Policies::load(&cfg);
                for (name, status) in policies.status() {
                    tracing::info!(policy = name, status = %status, "live mission policy");
                }
                let built = Mission::with_state(&scenario, &scenario_name, seed, cfg, policies, NavigationMode::Policy, state.0, &state.1);
                tx.send(built).ok();
            })
            .map(|_| Self { rx })
            .map_err(BuildError::Thread)
    }

    /// The mission once built (`Some(Err)`: it could not be; `None`: not yet).
    pub fn poll(&self) -> Option<Result<Mission, BuildError>> {
        match self.rx.try_recv() {
            Ok(r) => Some(r.map_err(BuildError::Mission)),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(Err(BuildError::Vanished)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_operators_abort_is_a_stage_of_its_own() {
        assert_eq!(stage(Phase::PlanBase, None), MissionStage::At(Phase::PlanBase));
        assert_eq!(stage(Phase::Failed, Some(&Failure::Aborted { reason: "operator".into() })), MissionStage::Aborted);
        assert_eq!(stage(Phase::Failed, Some(&Failure::TimeLimit { limit_s: 90.0 })), MissionStage::At(Phase::Failed));
        // Every phase but the end is "running" on the console.
        for p in Phase::SEQUENCE.iter().take(7) {
            assert!(stage(*p, None).is_running(), "{p:?}");
        }
        assert!(!stage(Phase::Done, None).is_running());
    }

    #[test]
    fn buttons_confirm_only_what_is_awaited() {
        assert_eq!(route(Request::Start, Phase::PlanBase, Some(Confirmation::ArmNavigation)), Route::Confirm(Confirmation::ArmNavigation));
        assert_eq!(route(Request::Push, Phase::Pedipulate, Some(Confirmation::TriggerPush)), Route::Confirm(Confirmation::TriggerPush));
        // Push while the mission waits for Start: refused, naming what it waits for.
        match route(Request::Push, Phase::PlanBase, Some(Confirmation::ArmNavigation)) {
            Route::Refuse(why) => assert!(why.contains("Start") && why.contains("PlanBase"), "{why}"),
            other => panic!("{other:?}"),
        }
        assert!(matches!(route(Request::Start, Phase::Navigate, None), Route::Refuse(_)));
        // Safety requests always go to the FSM.
        assert_eq!(route(Request::SoftAbort, Phase::Push, None), Route::Operator(Request::SoftAbort));
        assert_eq!(route(Request::Kill, Phase::PlanBase, Some(Confirmation::ArmNavigation)), Route::Operator(Request::Kill));
    }

    #[test]
    fn live_config_waits_for_a_person_and_is_valid() {
        let cfg = live_config(&MissionConfig::default(), Some(std::path::Path::new("/tmp/loco.onnx")));
        assert!(!cfg.auto_confirm);
        assert_eq!(cfg.confirm_timeout_s, LIVE_CONFIRM_TIMEOUT_S);
        assert_eq!(cfg.locomotion_onnx, std::path::PathBuf::from("/tmp/loco.onnx"));
        cfg.validate().unwrap();
        // The server's preset carries into its live missions.
        let paper = live_config(&crate::mission::Preset::Paper.config(), None);
        assert_eq!((paper.preset, paper.push_frame, paper.auto_confirm), (crate::mission::Preset::Paper, crate::mission::PushFrame::Base, false));
        assert_eq!(paper.locomotion_onnx, crate::mission::Preset::Paper.config().locomotion_onnx);
    }
}
