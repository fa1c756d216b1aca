//! The robot's own remote as the mission's operator (issue 32; go2-facts.md §1.2): on a Go2 over
//! DDS the wireless controller's keys confirm the mission's steps exactly as the console's
//! buttons do — START arms navigation, SELECT enters pedipulation, F1 triggers the push — and
//! A (soft abort), B (kill), UP (stand) and DOWN (sit) go to the FSM as operator requests.
//!
//! A key acts on its press (a bit that was clear in the previous sample), so holding it down
//! sends it once; a remote sample older than [`REMOTE_TIMEOUT_S`] counts as no input, as
//! go2_rl_ws' 0.5 s timeout does.

use felis_shared::modes::Request;

use super::phase::Confirmation;
use crate::robot::Remote;

/// A remote sample older than this is no input, s.
pub const REMOTE_TIMEOUT_S: f64 = 0.5;

/// Key bits of `WirelessController_::keys` (go2-facts.md §1.2).
pub mod keys {
    /// START.
    pub const START: u16 = 1 << 2;
    /// SELECT.
    pub const SELECT: u16 = 1 << 3;
    /// F1.
    pub const F1: u16 = 1 << 6;
    /// A.
    pub const A: u16 = 1 << 8;
    /// B.
    pub const B: u16 = 1 << 9;
    /// UP.
    pub const UP: u16 = 1 << 12;
    /// DOWN.
    pub const DOWN: u16 = 1 << 14;
}

/// The FSM requests the keys pressed between two samples, highest priority first.
pub fn pressed(prev_keys: u16, keys: u16) -> Vec<Request> {
    let down = keys & !prev_keys;
    let map = [(keys::B, Request::Kill), (keys::A, Request::SoftAbort), (keys::UP, Request::Stand), (keys::DOWN, Request::Sit), (keys::SELECT, Request::Pedipulate), (keys::START, Request::Start), (keys::F1, Request::Push)];
    map.iter().filter(|(bit, _)| down & bit != 0).map(|(_, r)| *r).collect()
}

/// The mission step a request confirms, if it confirms one.
pub fn confirmation_of(r: Request) -> Option<Confirmation> {
    match r {
        Request::Start => Some(Confirmation::ArmNavigation),
        Request::Pedipulate => Some(Confirmation::EnterPedipulation),
        Request::Push => Some(Confirmation::TriggerPush),
        _ => None,
    }
}

/// Turns the robot's remote samples into presses, tick by tick (`Mission::tick` applies them).
#[derive(Debug, Default)]
pub struct RemoteOperator {
    prev_keys: u16,
}

impl RemoteOperator {
    /// The presses in `remote`, or none when it is stale.
    pub fn presses(&mut self, remote: &Remote) -> Vec<Request> {
        if remote.age_s > REMOTE_TIMEOUT_S {
            self.prev_keys = 0;
            return Vec::new();
        }
        let p = pressed(self.prev_keys, remote.keys);
        self.prev_keys = remote.keys;
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_acts_once_on_its_press() {
        assert_eq!(pressed(0, keys::START), vec![Request::Start]);
        assert_eq!(pressed(keys::START, keys::START), vec![]);
        assert_eq!(pressed(keys::START, 0), vec![]);
        // Values as go2_rl_ws compares them: START = 4, SELECT = 8, A = 256, B = 512, UP = 4096, DOWN = 16384.
        assert_eq!(pressed(0, 4), vec![Request::Start]);
        assert_eq!(pressed(0, 8), vec![Request::Pedipulate]);
        assert_eq!(pressed(0, 64), vec![Request::Push]);
        assert_eq!(pressed(0, 256), vec![Request::SoftAbort]);
        assert_eq!(pressed(0, 4096), vec![Request::Stand]);
        assert_eq!(pressed(0, 16384), vec![Request::Sit]);
    }

    #[test]
    fn a_chord_gives_every_press_kill_first() {
        assert_eq!(pressed(0, keys::B | keys::START | keys::F1), vec![Request::Kill, Request::Start, Request::Push]);
    }

    #[test]
    fn the_mission_steps_are_confirmed_by_their_keys() {
        assert_eq!(confirmation_of(Request::Start), Some(Confirmation::ArmNavigation));
        assert_eq!(confirmation_of(Request::Pedipulate), Some(Confirmation::EnterPedipulation));
        assert_eq!(confirmation_of(Request::Push), Some(Confirmation::TriggerPush));
        assert_eq!(confirmation_of(Request::Kill), None);
    }

    #[test]
    fn a_stale_remote_is_no_input_and_forgets_held_keys() {
        let mut op = RemoteOperator::default();
        assert_eq!(op.presses(&Remote { keys: keys::F1, sticks: [0.0; 4], age_s: 0.1 }), vec![Request::Push]);
        assert_eq!(op.presses(&Remote { keys: keys::F1, sticks: [0.0; 4], age_s: 0.1 }), vec![]);
        assert_eq!(op.presses(&Remote { keys: keys::F1, sticks: [0.0; 4], age_s: 0.6 }), vec![]);
        assert_eq!(op.presses(&Remote { keys: keys::F1, sticks: [0.0; 4], age_s: 0.1 }), vec![Request::Push]);
    }
}
