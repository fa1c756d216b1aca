//! Operator link safety (issue 33): who may command the robot, and what happens when the link
//! dies. The pure parts live here; `ws` and `http` apply them at the connection, `hub` keeps the
//! lease, `sim_loop` runs the deadman and the watchdog.
//!
//! - **Origin**: browsers do not apply the same-origin policy to WebSockets, so `/ws` checks the
//!   `Origin` header: a page may open it only from the server's own origin (`Origin` naming the
//!   request's `Host`) or one given with `--allow-origin`. Clients without an `Origin` (not a
//!   browser: `felis ctl`, the native console, the tests) pass. On a loopback bind the `Host` must
//!   be a loopback name too, so a DNS-rebinding page (an attacker's name resolving to 127.0.0.1)
//!   is refused before it reaches the stream.
//! - **Token**: a secret drawn at start-up (or read from `--token-file`). A console sends it as
//!   its first message ([`felis_shared::protocol::ClientMsg::Auth`]), `/api/*` take it as
//!   `Authorization: Bearer …`; compared in constant time. Without it a console on a loopback
//!   bind is a spectator that cannot command; off loopback it gets nothing.
//! - **Lease** ([`LeaseTable`]): one authenticated console holds control; robot commands from
//!   the others are refused with the holder's name. Kill is accepted from any authenticated
//!   console, on its own lane (`Hub::submit_kill`).
//! - **Limits**: clients, commands a second per client ([`RateLimiter`]), world resets.

use std::net::IpAddr;
use std::path::Path;

use felis_shared::protocol::{LeaseStatus, LinkLost, Operator};
use subtle::ConstantTimeEq;
use tokio::time::Instant;

/// Bytes of a drawn token (64 hex digits).
pub const TOKEN_BYTES: usize = 32;
/// Shortest token a `--token-file` may hold, characters.
pub const MIN_TOKEN_CHARS: usize = 16;
/// Console connections at most; more are answered 503.
pub const MAX_CLIENTS: usize = 32;
/// Commands a second one console may send, sustained (Kill is never limited).
pub const COMMANDS_PER_S: f64 = 20.0;
/// Commands one console may send in a burst.
pub const COMMAND_BURST: f64 = 40.0;
/// Least time between two world resets, s (each builds a MuJoCo world).
pub const RESET_MIN_INTERVAL_S: f64 = 1.0;
/// A control tick this much later than its deadline trips the watchdog: Damping, `/api/health`
/// 503, ms.
pub const STALL_MS: f64 = 20.0;

/// Why a link setting could not be used.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The token file could not be read.
    #[error("token file {path}: {source}")]
    TokenFile {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The token file's token is too short or not printable.
    #[error("token file {0}: the token must be at least {MIN_TOKEN_CHARS} printable characters without spaces")]
    WeakToken(String),
    /// An `--allow-origin` that is not `scheme://host[:port]`.
    #[error("--allow-origin {0}: expected scheme://host[:port], e.g. http://192.168.1.5:8480")]
    BadOrigin(String),
}

/// The server's secret. `Debug` does not show it.
#[derive(Clone)]
pub struct Token(String);

impl std::fmt::Debug for Token {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Token(…)")
    }
}

impl Token {
    /// A fresh token from the operating system's generator (rand's thread generator, seeded
    /// from the OS: a cryptographic one).
    pub fn generate() -> Self {
        use rand::RngCore;
        let mut bytes = [0u8; TOKEN_BYTES];
        rand::rng().fill_bytes(&mut bytes);
        Self(bytes.iter().map(|b| format!("{b:02x}")).collect())
    }

    /// The token in `path` (surrounding whitespace ignored).
    pub fn from_file(path: &Path) -> Result<Self, LinkError> {
        let text = std::fs::read_to_string(path).map_err(|source| LinkError::TokenFile { path: path.display().to_string(), source })?;
        Self::parse(text.trim()).ok_or_else(|| LinkError::WeakToken(path.display().to_string()))
    }

    /// `text` as a token when it is long enough and printable without spaces.
    pub fn parse(text: &str) -> Option<Self> {
        let ok = text.chars().count() >= MIN_TOKEN_CHARS && text.chars().all(|c| c.is_ascii_graphic()) && text.len() <= felis_shared::protocol::MAX_TOKEN_BYTES;
        ok.then(|| Self(text.to_string()))
    }

    /// Whether `given` is this token, in time independent of where they differ.
    pub fn matches(&self, given: &str) -> bool {
        self.0.as_bytes().ct_eq(given.as_bytes()).into()
    }

    /// The secret itself (for the URL `felis serve` prints, and tests).
    pub fn expose(&self) -> &str {
        &self.0
    }
}

/// The link settings of a server.
#[derive(Debug, Clone)]
pub struct LinkConfig {
    /// The token every robot command needs.
    pub token: Token,
    /// Origins besides the server's own that may open `/ws` (`scheme://host[:port]`, lowercase).
    pub allowed_origins: Vec<String>,
    /// Bound to loopback: unauthenticated consoles may watch and `/api/*` answer without the
    /// token; the `Host` must name loopback. Off loopback everything needs the token.
    pub loopback: bool,
    /// Console connections at most.
    pub max_clients: usize,
    /// Sustained commands a second per console.
    pub commands_per_s: f64,
    /// Burst of commands per console.
    pub command_burst: f64,
    /// Least time between world resets, s.
    pub reset_min_interval_s: f64,
    /// Watchdog: a tick later than this trips it, ms.
    pub stall_ms: f64,
    /// The holder's time to refuse a takeover, s.
    pub takeover_wait_s: f64,
    /// Deadman: heartbeat silence that stops an active robot, s.
    pub deadman_s: f64,
    /// Deadman: silence after the stop that damps it, s.
    pub deadman_damping_s: f64,
}

impl LinkConfig {
    /// Defaults with a fresh token, for a loopback bind.
    pub fn new() -> Self {
        Self {
            token: Token::generate(),
            allowed_origins: Vec::new(),
            loopback: true,
            max_clients: MAX_CLIENTS,
            commands_per_s: COMMANDS_PER_S,
            command_burst: COMMAND_BURST,
            reset_min_interval_s: RESET_MIN_INTERVAL_S,
            stall_ms: STALL_MS,
            takeover_wait_s: felis_shared::protocol::TAKEOVER_WAIT_S,
            deadman_s: felis_shared::protocol::DEADMAN_S,
            deadman_damping_s: felis_shared::protocol::DEADMAN_DAMPING_S,
        }
    }
}

impl Default for LinkConfig {
    fn default() -> Self {
        Self::new()
    }
}

/// `origin` normalised (`scheme://host[:port]`, lowercase, no path), or why it is not one.
pub fn normalise_origin(origin: &str) -> Result<String, LinkError> {
    let o = origin.trim().trim_end_matches('/').to_ascii_lowercase();
    let ok = o.split_once("://").is_some_and(|(scheme, rest)| !scheme.is_empty() && !rest.is_empty() && !rest.contains('/'));
    if ok { Ok(o) } else { Err(LinkError::BadOrigin(origin.to_string())) }
}

/// Whether the host part of `host_header` (`name[:port]`, `[v6]:port`) names loopback.
pub fn is_loopback_host(host_header: &str) -> bool {
    let h = host_header.trim().to_ascii_lowercase();
    let name = if let Some(rest) = h.strip_prefix('[') { rest.split(']').next().unwrap_or("") } else { h.rsplit_once(':').map_or(h.as_str(), |(n, _)| n) };
    name == "localhost" || name.parse::<IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

/// Why a `/ws` upgrade is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OriginError {
    /// A loopback-bound server asked by another name (DNS rebinding).
    #[error("Host {0:?} is not a loopback name on a loopback-bound server")]
    ForeignHost(String),
    /// A page of another origin.
    #[error("Origin {origin:?} is neither this server's ({host}) nor allowed by --allow-origin")]
    ForeignOrigin {
        /// The page's origin.
        origin: String,
        /// The server's Host header.
        host: String,
    },
}

/// Whether a `/ws` upgrade with these `Origin` and `Host` headers may proceed (`Err`: why not).
pub fn check_origin(origin: Option<&str>, host: Option<&str>, cfg: &LinkConfig) -> Result<(), OriginError> {
    if cfg.loopback
        && let Some(h) = host
        && !is_loopback_host(h)
    {
        return Err(OriginError::ForeignHost(h.to_string()));
    }
    let Some(origin) = origin else { return Ok(()) };
    let o = origin.trim().trim_end_matches('/').to_ascii_lowercase();
    let own = host.is_some_and(|h| {
        let h = h.trim().to_ascii_lowercase();
        o == format!("http://{h}") || o == format!("https://{h}")
    });
    if own || cfg.allowed_origins.contains(&o) {
        Ok(())
    } else {
        Err(OriginError::ForeignOrigin { origin: origin.to_string(), host: host.unwrap_or("no Host header").to_string() })
    }
}

/// The token of an `Authorization: Bearer …` header value.
pub fn bearer(value: &str) -> Option<&str> {
    let (scheme, token) = value.trim().split_once(' ')?;
    scheme.eq_ignore_ascii_case("bearer").then(|| token.trim())
}

/// A token bucket on tokio's clock (a paused test clock governs it).
#[derive(Debug, Clone)]
pub struct RateLimiter {
    per_s: f64,
    burst: f64,
    tokens: f64,
    last: Instant,
}

impl RateLimiter {
    /// `per_s` sustained, `burst` at once.
    pub fn new(per_s: f64, burst: f64) -> Self {
        Self { per_s, burst, tokens: burst, last: Instant::now() }
    }

    /// Takes one token now; `false` when none is left.
    pub fn allow(&mut self) -> bool {
        let now = Instant::now();
        self.tokens = (self.tokens + now.saturating_duration_since(self.last).as_secs_f64() * self.per_s).min(self.burst);
        self.last = now;
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

/// A takeover waiting for the holder's answer.
#[derive(Debug)]
pub struct PendingTakeover {
    /// Who asks.
    pub by: Operator,
    /// Its command id and reply queue.
    pub id: u32,
    /// Where its reply goes.
    pub reply: tokio::sync::mpsc::Sender<axum::body::Bytes>,
    /// Which takeover this is (the timeout resolves only its own).
    pub seq: u64,
}

/// A takeover answered by the holder, with what to tell its asker (`Err`: refused, why).
pub type Answered = (PendingTakeover, Result<String, String>);

/// What a lease operation decided.
#[derive(Debug)]
pub enum LeaseVerdict {
    /// Done (granted, released, answered).
    Done(String),
    /// Refused, with the reason.
    Refused(String),
    /// The holder was asked; the reply comes when it answers or the wait ends (takeover `seq`).
    Asked(u64),
}

/// The operator lease: who holds control, who asks for it, the deadman's last trip.
#[derive(Debug, Default)]
pub struct LeaseTable {
    /// The holder.
    pub holder: Option<Operator>,
    /// A takeover waiting for the holder.
    pub takeover: Option<PendingTakeover>,
    /// The deadman's last trip.
    pub link_lost: Option<LinkLost>,
    next_seq: u64,
}

impl LeaseTable {
    /// The lease as the consoles see it.
    pub fn status(&self) -> LeaseStatus {
        LeaseStatus { holder: self.holder.clone(), takeover: self.takeover.as_ref().map(|t| t.by.clone()), link_lost: self.link_lost.clone() }
    }

    /// Whether `client` holds the lease.
    pub fn holds(&self, client: u64) -> bool {
        self.holder.as_ref().is_some_and(|h| h.client == client)
    }

    /// Why `client` may not command the robot now (`None`: it holds the lease).
    pub fn refusal(&self, client: u64) -> Option<String> {
        match &self.holder {
            Some(h) if h.client == client => None,
            Some(h) => Some(format!("spectator: {} holds control (Take control to ask for it)", h.label())),
            None => Some("spectator: nobody holds control (Take control first)".into()),
        }
    }

    /// `by` asks for control (`id`, `reply`: its command, answered later when the holder is asked).
    pub fn take(&mut self, by: Operator, id: u32, reply: tokio::sync::mpsc::Sender<axum::body::Bytes>) -> LeaseVerdict {
        match &self.holder {
            None => {
                tracing::info!(console = %by.label(), "operator lease granted");
                self.holder = Some(by);
                LeaseVerdict::Done("control granted".into())
            }
            Some(h) if h.client == by.client => LeaseVerdict::Done("you already hold control".into()),
            Some(h) => {
                if let Some(t) = &self.takeover {
                    return LeaseVerdict::Refused(format!("{} is already asking {} for control", t.by.label(), h.label()));
                }
                self.next_seq += 1;
                tracing::info!(console = %by.label(), holder = %h.label(), "takeover asked");
                self.takeover = Some(PendingTakeover { by, id, reply, seq: self.next_seq });
                LeaseVerdict::Asked(self.next_seq)
            }
        }
    }

    /// The holder `client` answers the pending takeover; returns the verdict for the holder and,
    /// when there was one, the takeover with what to tell the asker.
    pub fn answer(&mut self, client: u64, allow: bool) -> (LeaseVerdict, Option<Answered>) {
        if !self.holds(client) {
            return (LeaseVerdict::Refused("only the holder answers a takeover".into()), None);
        }
        let Some(t) = self.takeover.take() else { return (LeaseVerdict::Refused("no takeover is pending".into()), None) };
        let holder = self.holder.as_ref().map(Operator::label).unwrap_or_default();
        if allow {
            tracing::info!(console = %t.by.label(), "takeover allowed by the holder");
            self.holder = Some(t.by.clone());
            (LeaseVerdict::Done("control handed over".into()), Some((t, Ok(format!("control granted by {holder}")))))
        } else {
            tracing::info!(console = %t.by.label(), "takeover refused by the holder");
            (LeaseVerdict::Done("takeover refused".into()), Some((t, Err(format!("{holder} refused to hand control over")))))
        }
    }

    /// The takeover `seq` waited its time without an answer: granted. `None` when it was answered
    /// or withdrawn meanwhile.
    pub fn expire(&mut self, seq: u64) -> Option<PendingTakeover> {
        if self.takeover.as_ref().is_none_or(|t| t.seq != seq) {
            return None;
        }
        let t = self.takeover.take()?;
        tracing::info!(console = %t.by.label(), "takeover granted: the holder did not answer");
        self.holder = Some(t.by.clone());
        Some(t)
    }

    /// `client` gives control up; `None` when it did not hold it, else the takeover granted by
    /// the release (a takeover asked of the holder is granted at once), for its reply.
    pub fn release(&mut self, client: u64) -> Option<Option<PendingTakeover>> {
        if !self.holds(client) {
            return None;
        }
        self.holder = None;
        let granted = self.takeover.take();
        if let Some(t) = &granted {
            tracing::info!(console = %t.by.label(), "takeover granted: the holder released control");
            self.holder = Some(t.by.clone());
        }
        Some(granted)
    }

    /// `client` is gone: its lease and its takeover request end. Returns whether anything
    /// changed and the takeover its departure granted.
    pub fn forget(&mut self, client: u64) -> (bool, Option<PendingTakeover>) {
        let mut changed = false;
        if self.takeover.as_ref().is_some_and(|t| t.by.client == client) {
            self.takeover = None;
            changed = true;
        }
        if self.holds(client) {
            tracing::warn!(client, "the operator's console disconnected; control is free");
            return (true, self.release(client).flatten());
        }
        (changed, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn op(client: u64) -> Operator {
        Operator { client, name: format!("c{client}"), peer: "127.0.0.1:1".into() }
    }

    #[test]
    fn tokens_compare_whole_and_files_must_hold_a_strong_one() {
        let t = Token::generate();
        assert_eq!(t.expose().len(), 2 * TOKEN_BYTES);
        assert!(t.matches(t.expose()));
        assert!(!t.matches(&t.expose()[..10]), "a prefix is not the token");
        assert!(!t.matches(""));
        assert_ne!(Token::generate().expose(), t.expose(), "fresh each time");
        assert!(Token::parse("short").is_none());
        assert!(Token::parse("with a space in the middle").is_none());
        assert!(Token::parse("0123456789abcdef").is_some());
        assert_eq!(format!("{t:?}"), "Token(…)");
    }

    #[test]
    fn origins_same_host_or_allowed() {
        let mut cfg = LinkConfig::new();
        assert!(check_origin(None, Some("127.0.0.1:8480"), &cfg).is_ok(), "not a browser");
        assert!(check_origin(Some("http://127.0.0.1:8480"), Some("127.0.0.1:8480"), &cfg).is_ok());
        assert!(check_origin(Some("http://evil.example"), Some("127.0.0.1:8480"), &cfg).is_err());
        assert!(check_origin(Some("http://127.0.0.1:9999"), Some("127.0.0.1:8480"), &cfg).is_err(), "another port is another origin");
        // DNS rebinding: the attacker's name in both headers, on a loopback bind.
        assert!(check_origin(Some("http://evil.example:8480"), Some("evil.example:8480"), &cfg).is_err());
        assert!(check_origin(None, Some("localhost:8480"), &cfg).is_ok());
        assert!(check_origin(None, Some("[::1]:8480"), &cfg).is_ok());
        cfg.allowed_origins.push(normalise_origin("http://Dev.Example:3000/").unwrap());
        assert!(check_origin(Some("http://dev.example:3000"), Some("127.0.0.1:8480"), &cfg).is_ok());
        cfg.loopback = false;
        assert!(check_origin(Some("http://192.168.1.5:8480"), Some("192.168.1.5:8480"), &cfg).is_ok());
        assert!(normalise_origin("dev.example").is_err());
        assert_eq!(bearer("Bearer abc"), Some("abc"));
        assert_eq!(bearer("basic abc"), None);
    }

    #[tokio::test(start_paused = true)]
    async fn the_rate_limit_refills() {
        let mut r = RateLimiter::new(10.0, 3.0);
        assert!(r.allow() && r.allow() && r.allow());
        assert!(!r.allow(), "burst spent");
        tokio::time::advance(std::time::Duration::from_millis(100)).await;
        assert!(r.allow() && !r.allow(), "one more after 0.1 s at 10/s");
    }

    #[test]
    fn one_holder_takeovers_ask_it() {
        let (tx, mut rx) = tokio::sync::mpsc::channel(4);
        let mut l = LeaseTable::default();
        assert!(l.refusal(1).is_some());
        assert!(matches!(l.take(op(1), 1, tx.clone()), LeaseVerdict::Done(_)));
        assert!(l.holds(1) && l.refusal(1).is_none());
        assert!(l.refusal(2).unwrap().contains("console 1"), "the spectator is told who holds it");
        let LeaseVerdict::Asked(seq) = l.take(op(2), 7, tx.clone()) else { panic!() };
        assert!(matches!(l.take(op(3), 8, tx.clone()), LeaseVerdict::Refused(_)), "one takeover at a time");
        assert!(matches!(l.answer(2, true).0, LeaseVerdict::Refused(_)), "only the holder answers");
        let (_, t) = l.answer(1, false);
        assert!(t.unwrap().1.is_err() && l.holds(1), "refused: the holder keeps it");
        assert_eq!(l.expire(seq).map(|t| t.id), None, "an answered takeover does not expire");
        let LeaseVerdict::Asked(seq) = l.take(op(2), 9, tx.clone()) else { panic!() };
        assert_eq!(l.expire(seq).map(|t| t.id), Some(9), "unanswered: granted");
        assert!(l.holds(2));
        assert!(l.forget(2).0 && l.holder.is_none(), "a vanished holder frees the lease");
        assert!(rx.try_recv().is_err(), "the table itself replies to nobody");
    }
}
