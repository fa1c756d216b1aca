//! The console's buttons in place of the wireless controller (paper V "Sim-to-Real"; go2-facts.md
//! §1.2): one button per FSM request, enabled only when the server says the request is allowed
//! now, with the refusal as hover text; keyboard keys as go2_rl_ws' `keyboard_buttons.py`
//! (u = UP/stand, d = DOWN/sit, e = emergency sit, s = START, x = SELECT/pedipulate, a = A/soft
//! abort, b = B/kill), plus f = F1 (push), which that node has no key for.
//!
//! Velocity (the wireless remote's sticks; issue 7): that keyboard node has no velocity keys (the
//! deployed stack takes velocity from the joystick), so the console uses the arrow keys — ↑/↓
//! forward/back (vx), ←/→ turn (wz), Shift+←/→ sidestep (vy), Space stop — at a per-axis speed the
//! operator sets, within the protocol's bounds ([`MAX_VELOCITY`]). [`Teleop`] turns held keys
//! into commands: re-sent every [`TELEOP_RESEND_S`] while held (the server drops a command after
//! 0.5 s), one zero command on release, nothing while the server would refuse it
//! ([`velocity_refusal`]: Walking only; the server checks again).

use felis_shared::modes::{Mode, Request, RequestVerdict};
use felis_shared::protocol::{ControlStatus, LeaseStatus, MAX_VELOCITY, MissionStage, Session, velocity_refusal};

/// What this console may command (issue 33): the lease holder everything, an authenticated
/// spectator Kill only, a console without the token nothing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Control {
    /// This console holds the lease.
    Holder,
    /// Authenticated, another console (or nobody) holds the lease: why it cannot command.
    Spectator(String),
    /// Without (or with a wrong) token.
    Unauthenticated(String),
}

impl Control {
    /// Why robot commands other than Kill are disabled (`None`: this console holds the lease).
    pub fn refusal(&self) -> Option<&str> {
        match self {
            Control::Holder => None,
            Control::Spectator(why) | Control::Unauthenticated(why) => Some(why),
        }
    }

    /// Kill is possible (any authenticated console).
    pub fn may_kill(&self) -> bool {
        !matches!(self, Control::Unauthenticated(_))
    }
}

/// What a console with `session` may command under `lease`.
pub fn control_of(session: Option<&Session>, lease: &LeaseStatus) -> Control {
    let Some(s) = session.filter(|s| s.authenticated) else {
        let why = session.map_or("no token: open the URL `felis serve` printed (…/#token=…)".to_string(), |s| s.message.clone());
        return Control::Unauthenticated(why);
    };
    match &lease.holder {
        Some(h) if h.client == s.client => Control::Holder,
        Some(h) => Control::Spectator(format!("spectator: {} holds control", h.label())),
        None => Control::Spectator("spectator: nobody holds control (Take control)".into()),
    }
}

/// One mode button.
#[derive(Debug, Clone, PartialEq)]
pub struct ButtonSpec {
    /// The request it sends.
    pub request: Request,
    /// Its caption.
    pub label: &'static str,
    /// Its keyboard key.
    pub key: char,
    /// The wireless-controller button it replaces.
    pub remote: &'static str,
    /// Enabled now.
    pub enabled: bool,
    /// Hover text: what it does, and why it is disabled.
    pub hover: String,
    /// Asks for confirmation first (Kill).
    pub confirm: bool,
}

/// The buttons in display order: (request, caption, key, remote button, what it does).
pub const BUTTONS: [(Request, &str, char, &str, &str); 8] = [
    (Request::Stand, "Stand", 'u', "UP", "ramp to the stand pose"),
    (Request::Sit, "Sit", 'd', "DOWN", "ramp to the sit pose, then motors off"),
    (Request::EmergencySit, "Emergency sit", 'e', "emergency sit", "slow, soft sit"),
    (Request::Start, "Start", 's', "START", "walk (locomotion policy) / arm navigation; from pedipulation: back to walking"),
    (Request::Pedipulate, "Pedipulate", 'x', "SELECT", "enter pedipulation (front-right foot)"),
    (Request::Push, "Push", 'f', "F1", "run the push spline (in pedipulation)"),
    (Request::SoftAbort, "Soft abort", 'a', "A", "damping: soft hold of the current pose"),
    (Request::Kill, "Kill", 'b', "B", "motors off: the robot collapses"),
];

/// What the console says while the mission waits for the operator's `request`.
pub fn awaiting_text(request: Request) -> String {
    let (what, key) = match request {
        Request::Start => ("Start: arm navigation to the goal", 's'),
        Request::Pedipulate => ("Pedipulate: enter pedipulation at the goal", 'x'),
        Request::Push => ("Push: run the push spline", 'f'),
        other => return format!("waiting for {other:?}"),
    };
    format!("press {what}  [{key}]")
}

/// Why Start mission and Abort mission are disabled now (`None`: enabled).
pub fn mission_refusals(phase: MissionStage, connected: bool, replay: bool, control: &Control) -> (Option<String>, Option<String>) {
    let common = if replay {
        Some("replay of a recording: robot commands are disabled".to_string())
    } else if !connected {
        Some("not connected to the server".to_string())
    } else if let Some(why) = control.refusal() {
        Some(why.to_string())
    } else if phase == MissionStage::Unavailable {
        Some("no mission orchestrator on this server".to_string())
    } else {
        None
    };
    if let Some(why) = common {
        return (Some(why.clone()), Some(why));
    }
    if phase.is_running() {
        (Some(format!("a mission is running ({})", phase.label())), None)
    } else {
        (None, Some("no mission is running".to_string()))
    }
}

/// The request bound to a key (lower case), if any.
pub fn request_for_key(key: char) -> Option<Request> {
    BUTTONS.iter().find(|b| b.2 == key.to_ascii_lowercase()).map(|b| b.0)
}

/// The buttons for the FSM status (`None`: not connected, every button disabled) as `control`
/// allows them (a spectator: Kill only; without the token: none).
pub fn buttons(status: Option<&ControlStatus>, control: &Control) -> Vec<ButtonSpec> {
    BUTTONS
        .iter()
        .map(|&(request, label, key, remote, what)| {
            let verdict: Option<&RequestVerdict> = status.and_then(|s| s.verdict(request));
            let gate = match control {
                Control::Unauthenticated(why) => Some(why.as_str()),
                c if request != Request::Kill => c.refusal(),
                _ => None,
            };
            let (enabled, why) = match (status, verdict, gate) {
                (None, _, _) => (false, "not connected to the server".to_string()),
                (Some(_), _, Some(why)) => (false, why.to_string()),
                (Some(_), None, None) => (false, "the server did not say".to_string()),
                (Some(_), Some(v), None) => match &v.refusal {
                    None => (true, String::new()),
                    Some(r) => (false, r.to_string()),
                },
            };
            let mut hover = format!("{label} [{key}] ({remote}): {what}");
            if !enabled {
                hover.push_str("\nunavailable: ");
                hover.push_str(&why);
            }
            ButtonSpec { request, label, key, remote, enabled, hover, confirm: request == Request::Kill }
        })
        .collect()
}

/// Seconds between repeats of a held velocity command (the server's timeout is 0.5 s).
pub const TELEOP_RESEND_S: f64 = 0.1;

/// The velocity keys held now.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct VelocityKeys {
    /// ↑: forward.
    pub forward: bool,
    /// ↓: back.
    pub back: bool,
    /// ←: turn left (with Shift: step left).
    pub left: bool,
    /// →: turn right (with Shift: step right).
    pub right: bool,
    /// Shift: ←/→ sidestep instead of turning.
    pub sidestep: bool,
}

/// Keyboard / on-screen teleoperation state.
#[derive(Debug, Clone, PartialEq)]
pub struct Teleop {
    /// Speed per axis the keys command: vx m/s, vy m/s, wz rad/s (kept within [`MAX_VELOCITY`]).
    pub speed: [f32; 3],
    last_sent: [f32; 3],
    last_sent_s: f64,
}

impl Default for Teleop {
    fn default() -> Self {
        Self { speed: [0.5, 0.3, 0.6], last_sent: [0.0; 3], last_sent_s: f64::NEG_INFINITY }
    }
}

impl Teleop {
    /// Clamps the speed settings into the protocol's bounds (NaN → 0).
    pub fn clamp_speed(&mut self) {
        for (speed, max) in self.speed.iter_mut().zip(MAX_VELOCITY) {
            let v = if speed.is_finite() { speed.abs() } else { 0.0 };
            *speed = v.min(max);
        }
    }

    /// The command of the held keys (base frame: vx forward, vy left, wz counter-clockwise).
    pub fn command(&self, k: &VelocityKeys) -> [f32; 3] {
        let axis = |plus: bool, minus: bool| (plus as i8 - minus as i8) as f32;
        let turn = axis(k.left, k.right);
        let mut v = [self.speed[0] * axis(k.forward, k.back), 0.0, 0.0];
        if k.sidestep {
            v[1] = self.speed[1] * turn;
        } else {
            v[2] = self.speed[2] * turn;
        }
        for (i, x) in v.iter_mut().enumerate() {
            *x = x.clamp(-MAX_VELOCITY[i], MAX_VELOCITY[i]);
        }
        v
    }

    /// What to send this frame, if anything, for command `v` in `mode` (`None` mode: not
    /// connected). A refused command is not sent; `Err` carries the reason for the panel.
    pub fn tick(&mut self, now_s: f64, v: [f32; 3], mode: Option<Mode>) -> Result<Option<[f32; 3]>, String> {
        let Some(mode) = mode else {
            self.last_sent = [0.0; 3];
            return Err("not connected to the server".into());
        };
        if let Some(why) = velocity_refusal(mode, v) {
            self.last_sent = [0.0; 3];
            return Err(why);
        }
        let moving = v.iter().any(|x| *x != 0.0);
        let was_moving = self.last_sent.iter().any(|x| *x != 0.0);
        let due = v != self.last_sent || now_s - self.last_sent_s >= TELEOP_RESEND_S;
        if (moving && due) || (!moving && was_moving) {
            self.last_sent = v;
            self.last_sent_s = now_s;
            return Ok(Some(v));
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use felis_shared::modes::{Mode, Refusal};
    use felis_shared::protocol::Phase;

    fn status(refuse: &[(Request, Refusal)]) -> ControlStatus {
        ControlStatus {
            mode: Mode::Standing,
            allowed: Request::BY_PRIORITY
                .iter()
                .map(|&r| RequestVerdict { request: r, refusal: refuse.iter().find(|x| x.0 == r).map(|x| x.1.clone()) })
                .collect(),
            last_fault: None,
            good_stand: true,
            walking_ready: false,
            pedipulation_ready: false,
            autonomy_armed: false,
        }
    }

    #[test]
    fn keys_match_the_keyboard_node() {
        assert_eq!(request_for_key('u'), Some(Request::Stand));
        assert_eq!(request_for_key('D'), Some(Request::Sit));
        assert_eq!(request_for_key('e'), Some(Request::EmergencySit));
        assert_eq!(request_for_key('s'), Some(Request::Start));
        assert_eq!(request_for_key('x'), Some(Request::Pedipulate));
        assert_eq!(request_for_key('a'), Some(Request::SoftAbort));
        assert_eq!(request_for_key('b'), Some(Request::Kill));
        assert_eq!(request_for_key('f'), Some(Request::Push));
        assert_eq!(request_for_key('q'), None);
        // Every request has exactly one button.
        for r in Request::BY_PRIORITY {
            assert_eq!(BUTTONS.iter().filter(|b| b.0 == r).count(), 1, "{r:?}");
        }
    }

    #[test]
    fn buttons_follow_the_verdicts_with_reasons() {
        let s = status(&[(Request::Start, Refusal::PolicyNotReady(Mode::Walking)), (Request::Stand, Refusal::AlreadyIn(Mode::Standing))]);
        let b = buttons(Some(&s), &Control::Holder);
        let start = b.iter().find(|b| b.request == Request::Start).unwrap();
        assert!(!start.enabled);
        assert!(start.hover.contains("no fresh valid Walking policy action"), "{}", start.hover);
        let sit = b.iter().find(|b| b.request == Request::Sit).unwrap();
        assert!(sit.enabled && !sit.hover.contains("unavailable"));
        assert!(b.iter().find(|b| b.request == Request::Kill).unwrap().confirm);
    }

    #[test]
    fn held_keys_become_bounded_velocity_commands() {
        let mut t = Teleop { speed: [5.0, f32::NAN, -0.4], ..Teleop::default() };
        t.clamp_speed();
        assert_eq!(t.speed, [MAX_VELOCITY[0], 0.0, 0.4]);
        let t = Teleop::default();
        let fwd_left = VelocityKeys { forward: true, left: true, ..Default::default() };
        assert_eq!(t.command(&fwd_left), [0.5, 0.0, 0.6]);
        let step_right = VelocityKeys { right: true, sidestep: true, back: true, ..Default::default() };
        assert_eq!(t.command(&step_right), [-0.5, -0.3, 0.0]);
        assert_eq!(t.command(&VelocityKeys { forward: true, back: true, ..Default::default() }), [0.0; 3]);
    }

    #[test]
    fn teleop_sends_while_held_stops_once_and_never_outside_walking() {
        let mut t = Teleop::default();
        let v = [0.5, 0.0, 0.0];
        assert_eq!(t.tick(0.0, v, Some(Mode::Walking)), Ok(Some(v)));
        assert_eq!(t.tick(0.05, v, Some(Mode::Walking)), Ok(None), "not due yet");
        assert_eq!(t.tick(0.11, v, Some(Mode::Walking)), Ok(Some(v)), "held: re-sent before the server's 0.5 s timeout");
        assert_eq!(t.tick(0.12, [0.5, 0.0, 0.6], Some(Mode::Walking)), Ok(Some([0.5, 0.0, 0.6])), "a change goes at once");
        assert_eq!(t.tick(0.13, [0.0; 3], Some(Mode::Walking)), Ok(Some([0.0; 3])), "release: one stop command");
        assert_eq!(t.tick(0.5, [0.0; 3], Some(Mode::Walking)), Ok(None), "then silence");
        let why = t.tick(0.6, v, Some(Mode::Standing)).unwrap_err();
        assert!(why.contains("Walking only"), "{why}");
        assert!(t.tick(0.7, v, None).unwrap_err().contains("not connected"));
        assert!(t.tick(0.8, [2.0, 0.0, 0.0], Some(Mode::Walking)).unwrap_err().contains("beyond"));
    }

    #[test]
    fn disconnected_disables_everything() {
        assert!(buttons(None, &Control::Holder).iter().all(|b| !b.enabled && b.hover.contains("not connected")));
    }

    #[test]
    fn a_spectator_may_kill_only_and_says_who_holds_control() {
        use felis_shared::protocol::Operator;
        let me = Session { client: 2, authenticated: true, message: String::new() };
        let other = Operator { client: 1, name: "browser console".into(), peer: "127.0.0.1:5000".into() };
        let lease = LeaseStatus { holder: Some(other), ..Default::default() };
        let c = control_of(Some(&me), &lease);
        assert!(c.refusal().unwrap().contains("console 1 (browser console"), "{c:?}");
        let s = status(&[]);
        let b = buttons(Some(&s), &c);
        for x in &b {
            assert_eq!(x.enabled, x.request == Request::Kill, "{:?}", x.request);
        }
        assert!(b.iter().find(|x| x.request == Request::Stand).unwrap().hover.contains("spectator"));
        assert!(mission_refusals(MissionStage::Idle, true, false, &c).0.unwrap().contains("spectator"));
        // Holding the lease: everything the FSM allows.
        let mine = LeaseStatus { holder: Some(Operator { client: 2, name: "me".into(), peer: "p".into() }), ..Default::default() };
        assert_eq!(control_of(Some(&me), &mine), Control::Holder);
        // Without the token: nothing, Kill included.
        let c = control_of(None, &mine);
        assert!(!c.may_kill() && buttons(Some(&s), &c).iter().all(|x| !x.enabled));
    }

    #[test]
    fn mission_buttons_follow_the_phase() {
        let h = &Control::Holder;
        assert_eq!(mission_refusals(MissionStage::Idle, true, false, h), (None, Some("no mission is running".to_string())));
        let (start, abort) = mission_refusals(MissionStage::At(Phase::Navigate), true, false, h);
        assert!(start.unwrap().contains("NAVIGATING") && abort.is_none());
        assert_eq!(mission_refusals(MissionStage::At(Phase::Failed), true, false, h).0, None, "a new mission after a failed one");
        let (start, abort) = mission_refusals(MissionStage::Idle, false, false, h);
        assert!(start.unwrap().contains("not connected") && abort.unwrap().contains("not connected"));
        assert!(mission_refusals(MissionStage::Idle, true, true, h).0.unwrap().contains("replay"));
        assert!(mission_refusals(MissionStage::Unavailable, true, false, h).0.unwrap().contains("no mission orchestrator"));
        assert_eq!(awaiting_text(Request::Push), "press Push: run the push spline  [f]");
    }
}
