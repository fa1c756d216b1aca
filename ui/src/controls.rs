//! The console's buttons in place of the wireless controller (paper V "Sim-to-Real"; go2-facts.md
//! §1.2): one button per FSM request, enabled only when the server says the request is allowed
//! now, with the refusal as hover text; keyboard keys as go2_rl_ws' `keyboard_buttons.py`
//! (u = UP/stand, d = DOWN/sit, e = emergency sit, s = START, x = SELECT/pedipulate, a = A/soft
//! abort, b = B/kill), plus f = F1 (push), which that node has no key for.

use felis_shared::modes::{Request, RequestVerdict};
use felis_shared::protocol::ControlStatus;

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

/// The request bound to a key (lower case), if any.
pub fn request_for_key(key: char) -> Option<Request> {
    BUTTONS.iter().find(|b| b.2 == key.to_ascii_lowercase()).map(|b| b.0)
}

/// The buttons for the FSM status (`None`: not connected, every button disabled).
pub fn buttons(status: Option<&ControlStatus>) -> Vec<ButtonSpec> {
    BUTTONS
        .iter()
        .map(|&(request, label, key, remote, what)| {
            let verdict: Option<&RequestVerdict> = status.and_then(|s| s.verdict(request));
            let (enabled, why) = match (status, verdict) {
                (None, _) => (false, "not connected to the server".to_string()),
                (Some(_), None) => (false, "the server did not say".to_string()),
                (Some(_), Some(v)) => match &v.refusal {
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

#[cfg(test)]
mod tests {
    use super::*;
    use felis_shared::modes::{Mode, Refusal};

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
        let b = buttons(Some(&s));
        let start = b.iter().find(|b| b.request == Request::Start).unwrap();
        assert!(!start.enabled);
        assert!(start.hover.contains("no fresh valid Walking policy action"), "{}", start.hover);
        let sit = b.iter().find(|b| b.request == Request::Sit).unwrap();
        assert!(sit.enabled && !sit.hover.contains("unavailable"));
        assert!(b.iter().find(|b| b.request == Request::Kill).unwrap().confirm);
    }

    #[test]
    fn disconnected_disables_everything() {
        assert!(buttons(None).iter().all(|b| !b.enabled && b.hover.contains("not connected")));
    }
}
