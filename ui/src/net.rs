//! The console's WebSocket to `felis serve` (ewebsock: tungstenite natively, the browser's
//! WebSocket on the web), with reconnect every 2 s while down. After each poll it acknowledges the
//! frames it has applied (`ClientMsg::Ack`), so the server holds the stream back while the console
//! is behind (a slowly drawing browser sees the newest state, not a backlog).
//!
//! The operator link (issue 33): on opening it sends the server's token (`ClientMsg::Auth`; the
//! browser reads it from the page URL's fragment, the native console from `--token` / `FELIS_TOKEN`
//! / its URL's fragment); once authenticated it takes control when nobody holds it (a console
//! opened while another holds it stays a spectator until its operator asks), and it sends a
//! heartbeat every `HEARTBEAT_PERIOD_S` while open, which the server's deadman watches when this
//! console holds the lease (a browser that stops drawing, e.g. a hidden tab, stops them too).

use felis_shared::protocol::{self, ClientMsg, Command};

use crate::state::ConsoleState;

/// Seconds between reconnect attempts.
pub const RETRY_S: f64 = 2.0;

/// Connection status for the top bar.
#[derive(Debug, Clone, PartialEq)]
pub enum Link {
    /// Connecting.
    Connecting,
    /// Open.
    Open,
    /// Down, with the reason.
    Down(String),
}

/// A connection that reconnects.
pub struct Connection {
    /// ws:// URL.
    pub url: String,
    /// Status.
    pub link: Link,
    socket: Option<(ewebsock::WsSender, ewebsock::WsReceiver)>,
    down_since_s: f64,
    next_id: u32,
    /// Frames applied on this connection, and the count last acknowledged (`None`: not yet; the
    /// first acknowledgement, sent on opening, turns the server's flow control on).
    applied: u64,
    acked: Option<u64>,
    /// The server's token, if the console was given one.
    token: Option<String>,
    /// The name the other consoles see.
    name: String,
    last_heartbeat_s: f64,
    /// Control was asked for on this connection (once, when nobody held it).
    took: bool,
}

impl Connection {
    /// Connects to `url`, authenticating with `token` as `name`.
    pub fn new(url: String, token: Option<String>, name: &str, now_s: f64) -> Self {
        let mut c = Self {
            url,
            link: Link::Connecting,
            socket: None,
            down_since_s: now_s,
            next_id: 1,
            applied: 0,
            acked: None,
            token,
            name: name.to_string(),
            last_heartbeat_s: f64::NEG_INFINITY,
            took: false,
        };
        c.connect(now_s);
        c
    }

    /// (Re)connects now.
    pub fn connect(&mut self, now_s: f64) {
        let options = ewebsock::Options { max_incoming_frame_size: protocol::MAX_SERVER_FRAME_BYTES, ..Default::default() };
        // No wake-up per message: the app repaints every 33 ms anyway, and waking on each of ~70
        // messages a second would starve the browser's message tasks behind animation frames.
        match ewebsock::connect(crate::with_ack(&self.url), options) {
            Ok(s) => {
                self.socket = Some(s);
                self.link = Link::Connecting;
                (self.applied, self.acked) = (0, None);
            }
            Err(e) => {
                self.socket = None;
                self.link = Link::Down(e.to_string());
            }
        }
        self.down_since_s = now_s;
    }

    /// Applies everything received to `state`; reconnects when down for [`RETRY_S`].
    pub fn poll(&mut self, state: &mut ConsoleState, now_s: f64) {
        let mut events = Vec::new();
        if let Some((_, rx)) = &self.socket {
            while let Some(ev) = rx.try_recv() {
                events.push(ev);
            }
        }
        for ev in events {
            match ev {
                ewebsock::WsEvent::Opened => {
                    self.link = Link::Open;
                    self.took = false;
                    state.reconnected();
                    state.log(now_s, format!("connected to {}", self.url), false);
                    match self.token.clone() {
                        Some(token) => {
                            let name = self.name.clone();
                            self.send(&ClientMsg::Auth { token, name });
                        }
                        None => state.log(now_s, "no token: watching only (open the URL felis serve printed, with #token=…)", true),
                    }
                }
                ewebsock::WsEvent::Message(ewebsock::WsMessage::Binary(b)) => {
                    state.apply_frame(&b, now_s).ok();
                    self.applied += 1;
                }
                ewebsock::WsEvent::Message(_) => {}
                ewebsock::WsEvent::Error(e) => self.down(state, e, now_s),
                ewebsock::WsEvent::Closed => self.down(state, "closed by the server".into(), now_s),
            }
        }
        if let Some(frames) = crate::ack_due(self.applied, self.acked)
            && self.send(&ClientMsg::Ack { frames })
        {
            self.acked = Some(frames);
        }
        if self.link == Link::Open {
            if now_s - self.last_heartbeat_s >= protocol::HEARTBEAT_PERIOD_S && self.send(&ClientMsg::Heartbeat) {
                self.last_heartbeat_s = now_s;
            }
            let authenticated = state.session.as_ref().is_some_and(|s| s.authenticated);
            if !self.took && authenticated && state.lease.holder.is_none() && !state.is_replay() {
                self.took = true;
                self.command(Command::TakeControl);
            }
        }
        if matches!(self.link, Link::Down(_)) && now_s - self.down_since_s >= RETRY_S {
            self.connect(now_s);
        }
    }

    fn down(&mut self, state: &mut ConsoleState, why: String, now_s: f64) {
        if !matches!(self.link, Link::Down(_)) {
            state.log(now_s, format!("connection lost: {why}"), true);
        }
        self.link = Link::Down(why);
        self.socket = None;
        self.down_since_s = now_s;
    }

    /// Sends a command; returns its id, or `None` when not connected.
    pub fn command(&mut self, cmd: Command) -> Option<u32> {
        let id = self.next_id;
        self.next_id = self.next_id.wrapping_add(1);
        self.send(&ClientMsg::Command { id, cmd }).then_some(id)
    }

    /// Sends a message; `false` when not connected.
    pub fn send(&mut self, msg: &ClientMsg) -> bool {
        if self.link != Link::Open {
            return false;
        }
        let (Some((tx, _)), Ok(frame)) = (self.socket.as_mut(), protocol::encode_client(msg)) else { return false };
        // As hex text: ewebsock's binary send would switch the browser socket to receiving Blobs,
        // each read back through an asynchronous FileReader (`protocol::client_frame_to_text`).
        tx.send(ewebsock::WsMessage::Text(protocol::client_frame_to_text(&frame)));
        true
    }
}

