//! What the console knows, built from the server's messages (issue 7; paper III-C and V are what
//! the messages carry). No GUI code: the panels read this, the tests drive it with frames.

use std::collections::VecDeque;

use felis_shared::protocol::{
    self, Hello, LeaseStatus, MissionStage, Outcome, PointCloud, ProtocolError, ReplayStatus, Scene, ServerMsg, Session, Stats, Telemetry,
    TraceSample,
};

use crate::controls::Control;

/// Trace samples kept for the plots (50 Hz → 30 s).
pub const TRACE_LEN: usize = 1500;
/// Lines kept in the event log.
pub const LOG_LEN: usize = 12;

/// One line of the event log (replies, errors, faults).
#[derive(Debug, Clone, PartialEq)]
pub struct LogLine {
    /// Console time, s.
    pub at_s: f64,
    /// Text.
    pub text: String,
    /// True for refusals and errors.
    pub bad: bool,
}

/// The console's picture of the server.
#[derive(Debug, Default)]
pub struct ConsoleState {
    /// World and model info.
    pub hello: Option<Hello>,
    /// Latest telemetry.
    pub telemetry: Option<Telemetry>,
    /// Newest cloud of the current world.
    pub cloud: Option<PointCloud>,
    /// Latest scene.
    pub scene: Option<Scene>,
    /// Recent traces, oldest first.
    pub traces: VecDeque<TraceSample>,
    /// Latest counters.
    pub stats: Option<Stats>,
    /// Recent events, newest last.
    pub log: VecDeque<LogLine>,
    /// Frames that did not decode.
    pub bad_frames: u64,
    /// Telemetry frames received.
    pub telemetry_frames: u64,
    /// Last round-trip time, ms.
    pub rtt_ms: Option<f64>,
    /// Set when the server replays a recording (robot commands are then off).
    pub replay: Option<ReplayStatus>,
    /// This connection's session (`None` until the server answered the token; reset on reconnect).
    pub session: Option<Session>,
    /// The operator lease.
    pub lease: LeaseStatus,
    /// The deadman trip the operator dismissed (its count): newer ones show a banner.
    pub link_lost_dismissed: u32,
    /// Last fault time already logged.
    last_fault_logged: Option<f64>,
}

impl ConsoleState {
    /// True when the server replays a recording.
    pub fn is_replay(&self) -> bool {
        self.replay.is_some()
    }

    /// What this console may command (the lease, the token).
    pub fn control(&self) -> Control {
        crate::controls::control_of(self.session.as_ref(), &self.lease)
    }

    /// The deadman trip to show ("link lost"), unless dismissed.
    pub fn link_lost_banner(&self) -> Option<&str> {
        self.lease.link_lost.as_ref().filter(|l| l.count > self.link_lost_dismissed).map(|l| l.message.as_str())
    }

    /// A new connection: the session and the lease start over.
    pub fn reconnected(&mut self) {
        self.session = None;
        self.lease = LeaseStatus { link_lost: self.lease.link_lost.take(), ..Default::default() };
    }

    /// Mission stage (unavailable before the first telemetry).
    pub fn mission_stage(&self) -> MissionStage {
        self.telemetry.as_ref().map_or(MissionStage::Unavailable, |t| t.mission_stage)
    }

    /// Adds a log line.
    pub fn log(&mut self, at_s: f64, text: impl Into<String>, bad: bool) {
        if self.log.len() >= LOG_LEN {
            self.log.pop_front();
        }
        self.log.push_back(LogLine { at_s, text: text.into(), bad });
    }

    /// Decodes and applies one frame; a bad frame is counted and logged.
    pub fn apply_frame(&mut self, frame: &[u8], now_s: f64) -> Result<(), ProtocolError> {
        match protocol::decode_server(frame) {
            Ok(msg) => {
                self.apply(msg, now_s);
                Ok(())
            }
            Err(e) => {
                self.bad_frames += 1;
                self.log(now_s, format!("bad frame from server: {e}"), true);
                Err(e)
            }
        }
    }

    /// Applies one message.
    pub fn apply(&mut self, msg: ServerMsg, now_s: f64) {
        match msg {
            ServerMsg::Hello(h) => {
                let new_world = self.hello.as_ref().is_none_or(|old| old.world_revision != h.world_revision || old.seed != h.seed);
                if new_world {
                    self.cloud = None;
                    self.scene = None;
                    self.traces.clear();
                    self.last_fault_logged = None;
                }
                self.log(now_s, format!("world: scenario {} seed {} (revision {})", h.scenario, h.seed, h.world_revision), false);
                self.hello = Some(h);
            }
            ServerMsg::Telemetry(t) => {
                self.telemetry_frames += 1;
                if let Some(f) = &t.control.last_fault
                    && self.last_fault_logged != Some(f.time_s)
                {
                    self.last_fault_logged = Some(f.time_s);
                    let text = format!("fault at {:.2} s: {} → {}", f.time_s, f.cause, f.to.label());
                    self.log(now_s, text, true);
                }
                let fr = t.robot.feet_w[0];
                self.push_trace(TraceSample {
                    time_s: t.time_s,
                    fr_foot_w: fr,
                    fr_force_n: t.robot.fr_foot_force_n,
                    foot_target_err_m: t.metrics.foot_target_err_m,
                    vx: [t.robot.v_base_b[0], t.robot.cmd_vel[0]],
                });
                self.telemetry = Some(t);
            }
            ServerMsg::Cloud(c) => {
                // Perceived clouds may arrive after newer carried ones: keep the newest.
                if self.cloud.as_ref().is_none_or(|old| c.time_s >= old.time_s) {
                    self.cloud = Some(c);
                }
            }
            ServerMsg::Scene(s) => self.scene = Some(s),
            ServerMsg::Traces(t) => {
                self.traces = t.samples.into_iter().collect();
                while self.traces.len() > TRACE_LEN {
                    self.traces.pop_front();
                }
            }
            ServerMsg::Stats(s) => self.stats = Some(s),
            ServerMsg::Reply(r) => match r.outcome {
                Outcome::Accepted(mode) => self.log(now_s, format!("#{}: accepted → {}", r.id, mode.label()), false),
                Outcome::Refused(why) => self.log(now_s, format!("#{}: refused: {why}", r.id), true),
            },
            ServerMsg::Pong { client_ms } => self.rtt_ms = Some(now_s * 1e3 - client_ms),
            ServerMsg::Session(s) => {
                self.log(now_s, s.message.clone(), !s.authenticated);
                // A refused token leaves an earlier authentication standing.
                if s.authenticated || self.session.as_ref().is_none_or(|old| !old.authenticated) {
                    self.session = Some(s);
                }
            }
            ServerMsg::Lease(l) => {
                if let Some(lost) = &l.link_lost
                    && self.lease.link_lost.as_ref().is_none_or(|old| old.count != lost.count)
                {
                    self.log(now_s, lost.message.clone(), true);
                }
                self.lease = l;
            }
            ServerMsg::Error { message } => self.log(now_s, format!("server rejected a frame: {message}"), true),
            ServerMsg::Replay(r) => {
                if self.replay.is_none() {
                    self.log(now_s, format!("REPLAY of {}: robot commands are disabled", r.file), false);
                    for w in r.warnings.iter().take(4) {
                        self.log(now_s, format!("replay warning: {w}"), true);
                    }
                }
                // A seek backwards: the plots start over from the new playhead.
                if self.replay.as_ref().is_some_and(|old| r.position_s < old.position_s) {
                    self.traces.clear();
                }
                self.replay = Some(r);
            }
        }
    }

    fn push_trace(&mut self, s: TraceSample) {
        // Time going back means a reset we have not heard of yet: start over.
        if self.traces.back().is_some_and(|b| s.time_s < b.time_s) {
            self.traces.clear();
        }
        if self.traces.len() >= TRACE_LEN {
            self.traces.pop_front();
        }
        self.traces.push_back(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use felis_shared::modes::Mode;
    use felis_shared::protocol::{LabelSource, PointLabel, Reply, Traces};

    fn cloud(t: f64) -> ServerMsg {
        ServerMsg::Cloud(PointCloud::quantise(t, [0.0; 3], &[[1.0, 0.0, 0.0]], &[PointLabel::Ground], LabelSource::Carried))
    }

    #[test]
    fn keeps_the_newest_cloud_and_logs_replies() {
        let mut s = ConsoleState::default();
        s.apply(cloud(2.0), 0.0);
        s.apply(cloud(1.5), 0.0);
        assert_eq!(s.cloud.as_ref().unwrap().time_s, 2.0);
        s.apply(ServerMsg::Reply(Reply { id: 3, outcome: Outcome::Refused("not a good stand yet".into()) }), 1.0);
        s.apply(ServerMsg::Reply(Reply { id: 4, outcome: Outcome::Accepted(Mode::Standing) }), 1.0);
        assert!(s.log[0].bad && s.log[0].text.contains("not a good stand"));
        assert!(!s.log[1].bad && s.log[1].text.contains("STANDING"));
    }

    #[test]
    fn bad_frames_are_counted_not_fatal() {
        let mut s = ConsoleState::default();
        assert!(s.apply_frame(b"nonsense", 0.0).is_err());
        assert_eq!(s.bad_frames, 1);
        let frame = protocol::encode_server(&ServerMsg::Traces(Traces { samples: vec![] })).unwrap();
        assert!(s.apply_frame(&frame, 0.0).is_ok());
    }

    #[test]
    fn a_replay_status_marks_the_console_as_replay() {
        let mut s = ConsoleState::default();
        assert!(!s.is_replay());
        let st = ReplayStatus {
            file: "a.mcap".into(),
            start_s: 0.0,
            end_s: 4.0,
            position_s: 2.0,
            playing: true,
            speed: 1.0,
            complete: false,
            warnings: vec!["cut".into()],
        };
        s.apply(ServerMsg::Replay(st.clone()), 0.0);
        assert!(s.is_replay());
        assert!(s.log.iter().any(|l| l.text.contains("REPLAY of a.mcap")) && s.log.iter().any(|l| l.bad && l.text.contains("cut")));
        s.push_trace(TraceSample { time_s: 2.0, fr_foot_w: [0.0; 3], fr_force_n: 0.0, foot_target_err_m: None, vx: [0.0; 2] });
        s.apply(ServerMsg::Replay(ReplayStatus { position_s: 0.5, ..st }), 0.1);
        assert!(s.traces.is_empty(), "a seek back clears the plots");
    }

    #[test]
    fn the_session_and_the_lease_decide_control_and_a_link_loss_is_shown_until_dismissed() {
        use felis_shared::protocol::{LinkLost, Operator};
        let mut s = ConsoleState::default();
        assert!(matches!(s.control(), Control::Unauthenticated(_)));
        s.apply(ServerMsg::Session(Session { client: 4, authenticated: true, message: "ok".into() }), 0.0);
        assert!(matches!(s.control(), Control::Spectator(_)));
        let me = Operator { client: 4, name: "browser console".into(), peer: "p".into() };
        let lost = LinkLost { count: 1, last_heartbeat_s: 1.0, tripped_s: 1.5, message: "link lost: …".into() };
        s.apply(ServerMsg::Lease(LeaseStatus { holder: Some(me), takeover: None, link_lost: Some(lost) }), 1.0);
        assert_eq!(s.control(), Control::Holder);
        assert_eq!(s.link_lost_banner(), Some("link lost: …"));
        assert!(s.log.iter().any(|l| l.bad && l.text.contains("link lost")));
        s.link_lost_dismissed = 1;
        assert_eq!(s.link_lost_banner(), None);
        // A wrong token later does not undo the authentication; a reconnect does.
        s.apply(ServerMsg::Session(Session { client: 4, authenticated: false, message: "wrong token".into() }), 2.0);
        assert_eq!(s.control(), Control::Holder);
        s.reconnected();
        assert!(matches!(s.control(), Control::Unauthenticated(_)) && s.lease.link_lost.is_some());
    }

    #[test]
    fn traces_are_bounded() {
        let mut s = ConsoleState::default();
        for i in 0..(TRACE_LEN + 10) {
            s.push_trace(TraceSample { time_s: i as f64, fr_foot_w: [0.0; 3], fr_force_n: 0.0, foot_target_err_m: None, vx: [0.0; 2] });
        }
        assert_eq!(s.traces.len(), TRACE_LEN);
        s.push_trace(TraceSample { time_s: 0.0, fr_foot_w: [0.0; 3], fr_force_n: 0.0, foot_target_err_m: None, vx: [0.0; 2] });
        assert_eq!(s.traces.len(), 1);
    }
}
