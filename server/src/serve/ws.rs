//! `/ws`: one console connection (issue 7). A send task forwards the hub's frames (the client's
//! bounded stream queue, its reply queue, the latest hello and scene, 1 Hz stats); a receive task
//! decodes commands and queues them for the control loop. Whichever ends first aborts the other.
//! Written over `Sink` / `Stream` so the loop does not depend on axum's socket type.
//!
//! Flow control: a console that connects to `/ws?ack` acknowledges the frames it has processed
//! (`ClientMsg::Ack`) and gets stream frames (telemetry, clouds) only while fewer than
//! `ACK_WINDOW_FRAMES` frames are unacknowledged, from its first frame on; the others are dropped
//! (counted), so a console that draws slowly shows recent state rather than a growing backlog (a
//! software-rendered browser fell 12-29 s behind without it). Frames are counted, not credited per
//! acknowledgement, so what a browser has received but not yet delivered to the page stays
//! counted; and the window holds from the connection's start, since a slow page delivers its
//! first acknowledgement only after everything queued before it (turned on by the first
//! acknowledgement instead, the window left such a page a backlog of 100 frames to drain). Hello and
//! replies always go out. Scene, replay status and stats are latest-value frames: behind the window
//! they wait (only the newest is sent, [`Deferred`]) instead of bypassing it, since a page handed
//! fewer frames a second than they come (a software-rendered one on a loaded machine: under one)
//! otherwise queued them without bound and the telemetry behind them (measured: 42 s stale). A
//! console that never acknowledges is limited by its queue alone.
//!
//! The operator link (issue 33, `link`): the upgrade checks the client count and the Origin (403,
//! logged); on a loopback bind a console may watch unauthenticated and authenticates with
//! `ClientMsg::Auth` (a wrong token is answered and the connection, after 3, closed); off
//! loopback the first message must be a right `Auth` or the connection closes before any frame
//! of the stream. Robot commands need the token and the lease (else refused with who holds it);
//! Kill needs the token only and goes on the hub's kill lane; other commands are limited per
//! console ([`super::link::RateLimiter`]). Heartbeats of the lease holder feed the deadman.
//!
//! A bad frame (garbage, wrong version, oversized for the protocol) is answered with
//! `ServerMsg::Error` and counted; the connection stays open. Frames beyond the WebSocket limit
//! ([`WS_MAX_MESSAGE`]) are refused by the transport, which closes the connection.

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use axum::body::Bytes;
use axum::extract::{ConnectInfo, RawQuery, State};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use felis_shared::protocol::{self, ClientMsg, Command, Operator, Outcome, Reply, ServerMsg, Session, Traces};
use futures_util::{Sink, SinkExt, Stream, StreamExt};
use tokio::sync::mpsc;
use tokio::time::Instant;

use super::hub::{self, ClientCounters, ClientHandle, Hub, PendingCommand, lock};
use super::link::{self, LeaseVerdict, RateLimiter};

/// Largest WebSocket message the transport accepts, bytes (bigger ones close the connection).
pub const WS_MAX_MESSAGE: usize = 64 * 1024;
/// Rejected frames after which a client is disconnected.
pub const MAX_REJECTED: u64 = 10_000;
/// Wrong tokens after which a client is disconnected.
pub const MAX_BAD_TOKENS: u32 = 3;
/// Off loopback, how long a new connection has to authenticate, s.
pub const AUTH_WAIT_S: f64 = 10.0;
/// What an unauthenticated console is told.
pub const NOT_AUTHENTICATED: &str =
    "not authenticated: robot commands need the token (open the URL `felis serve` printed, with #token=…, or pass --token to felis ctl)";

/// Upgrades to a WebSocket: refused with 503 beyond the client limit and 403 for a foreign
/// Origin (or, on a loopback bind, a Host that is not loopback).
pub async fn ws_handler(
    ws: WebSocketUpgrade,
    State(hub): State<Arc<Hub>>,
    RawQuery(query): RawQuery,
    ConnectInfo(peer): ConnectInfo<SocketAddr>,
    headers: HeaderMap,
) -> Response {
    let text = |name| headers.get(name).and_then(|v: &axum::http::HeaderValue| v.to_str().ok());
    if let Err(why) = link::check_origin(text(header::ORIGIN), text(header::HOST), &hub.cfg.link) {
        tracing::warn!(peer = %peer, reason = %why, "WebSocket refused (403)");
        return (StatusCode::FORBIDDEN, why.to_string()).into_response();
    }
    if hub.client_count() >= hub.cfg.link.max_clients {
        tracing::warn!(peer = %peer, max = hub.cfg.link.max_clients, "WebSocket refused: too many clients (503)");
        return (StatusCode::SERVICE_UNAVAILABLE, format!("at most {} consoles may connect", hub.cfg.link.max_clients)).into_response();
    }
    let acking = query.is_some_and(|q| q.split('&').any(|kv| kv == "ack" || kv.starts_with("ack=")));
    ws.max_message_size(WS_MAX_MESSAGE).max_frame_size(WS_MAX_MESSAGE).on_upgrade(move |socket| handle_socket(socket, hub, acking, peer))
}

async fn handle_socket(socket: WebSocket, hub: Arc<Hub>, acking: bool, peer: SocketAddr) {
    let client = hub.register_from(peer.to_string());
    client.counters.acking.store(acking, Ordering::Relaxed);
    let (sink, stream) = socket.split();
    serve_connection(sink, stream, hub, client).await;
}

/// Serves one registered client over `sink` / `stream` until either side ends, then unregisters
/// it (what `/ws` does with its socket; tests drive it over channels).
pub async fn serve_connection<S, R>(sink: S, stream: R, hub: Arc<Hub>, client: ClientHandle)
where
    S: Sink<Message> + Unpin + Send + 'static,
    R: Stream<Item = Result<Message, axum::Error>> + Unpin + Send + 'static,
{
    let id = client.id;
    run_connection(sink, stream, hub.clone(), client).await;
    hub.unregister(id);
}

/// Who is on the other end of a connection.
#[derive(Debug, Clone)]
struct Peer {
    id: u64,
    peer: String,
    /// The name it gave; `None` until authenticated.
    name: Option<String>,
}

impl Peer {
    fn operator(&self) -> Operator {
        Operator { client: self.id, name: self.name.clone().unwrap_or_else(|| "console".into()), peer: self.peer.clone() }
    }
}

/// A console name as shown to others: printable, trimmed, bounded.
fn clean_name(name: &str) -> String {
    let n: String = name.chars().filter(|c| !c.is_control()).take(protocol::MAX_NAME_BYTES).collect();
    let n = n.trim();
    if n.is_empty() { "console".into() } else { n.to_string() }
}

fn frame_of(msg: &ServerMsg) -> Option<Message> {
    hub::encode(msg).map(Message::Binary)
}

/// Off loopback: the first message must be a right `Auth`, within [`AUTH_WAIT_S`]; else the
/// client is told why and the connection closes. Returns the console's name.
async fn authenticate_first<S, R>(sink: &mut S, stream: &mut R, hub: &Hub, id: u64, peer: &str) -> Option<String>
where
    S: Sink<Message> + Unpin,
    R: Stream<Item = Result<Message, axum::Error>> + Unpin,
{
    let first = tokio::time::timeout(Duration::from_secs_f64(AUTH_WAIT_S), stream.next()).await;
    let bytes = match first {
        Ok(Some(Ok(Message::Binary(b)))) => b,
        Ok(Some(Ok(Message::Text(t)))) => Bytes::from(protocol::client_frame_from_text(t.as_str())),
        _ => Bytes::new(),
    };
    let why = match protocol::decode_client(&bytes) {
        Ok(ClientMsg::Auth { token, name }) if hub.cfg.link.token.matches(&token) => {
            let name = clean_name(&name);
            tracing::info!(client = id, peer, name = %name, "console authenticated");
            return Some(name);
        }
        Ok(ClientMsg::Auth { .. }) => "wrong token",
        _ => "this server is bound off loopback: the first message must be Auth with the token",
    };
    tracing::warn!(client = id, peer, reason = why, "console refused");
    if let Some(f) = frame_of(&ServerMsg::Error { message: why.into() }) {
        sink.send(f).await.ok();
    }
    sink.send(Message::Close(None)).await.ok();
    None
}

/// Runs one connection until either side ends.
pub async fn run_connection<S, R>(mut sink: S, mut stream: R, hub: Arc<Hub>, client: ClientHandle)
where
    S: Sink<Message> + Unpin + Send + 'static,
    R: Stream<Item = Result<Message, axum::Error>> + Unpin + Send + 'static,
{
    let ClientHandle { id, peer, stream: frames, direct_tx, direct, counters } = client;
    let mut who = Peer { id, peer, name: None };
    if !hub.cfg.link.loopback {
        let Some(name) = authenticate_first(&mut sink, &mut stream, &hub, who.id, &who.peer).await else { return };
        who.name = Some(name);
    }
    let session = session_of(&who);
    let mut send_task = tokio::spawn(send_loop(sink, frames, direct, hub.clone(), counters.clone(), session));
    let mut recv_task = tokio::spawn(recv_loop(stream, direct_tx, hub, counters, who));
    tokio::select! {
        _ = &mut send_task => recv_task.abort(),
        _ = &mut recv_task => send_task.abort(),
    }
}

fn session_of(who: &Peer) -> Session {
    match &who.name {
        Some(name) => Session { client: who.id, authenticated: true, message: format!("authenticated as {name}: take control to command") },
        None => Session { client: who.id, authenticated: false, message: NOT_AUTHENTICATED.into() },
    }
}

async fn send_loop<S>(mut sink: S, mut frames: mpsc::Receiver<Bytes>, mut direct: mpsc::Receiver<Bytes>, hub: Arc<Hub>, counters: Arc<ClientCounters>, session: Session)
where
    S: Sink<Message> + Unpin,
{
    let mut hello = hub.hello.subscribe();
    let mut lease = hub.lease_frame.subscribe();
    let mut scene = hub.scene.subscribe();
    let mut replay = hub.replay.subscribe();
    // Every frame sent on this connection (what the console's acknowledgements count).
    let mut sent: u64 = 0;
    let mut first: Vec<Bytes> = Vec::new();
    // An authenticated connection (off loopback) learns its id at once; on loopback it learns it
    // when its `Auth` is answered. The lease goes out once anyone ever held it (before that the
    // console's default, nobody, is right): the flow-control window counts from these frames.
    if session.authenticated {
        first.extend(hub::encode(&ServerMsg::Session(session)));
    }
    first.extend(lease.borrow_and_update().clone());
    first.extend(hello.borrow_and_update().clone());
    first.extend(replay.borrow_and_update().clone());
    let traces = Traces { samples: lock(&hub.traces).iter().copied().collect() };
    first.extend(hub::encode(&ServerMsg::Traces(traces)));
    first.extend(scene.borrow_and_update().clone());
    for frame in first {
        if sink.send(Message::Binary(frame)).await.is_err() {
            return;
        }
        sent += 1;
    }
    let mut stats = tokio::time::interval(Duration::from_secs(1));
    let mut stop_ticks = 0u32;
    let mut deferred = Deferred::default();
    loop {
        let frame = tokio::select! {
            f = frames.recv() => match f {
                Some(f) => Some((f, true)),
                None => break,
            },
            d = direct.recv() => match d { Some(d) => Some((d, false)), None => break },
            r = hello.changed() => match r {
                Ok(()) => hello.borrow_and_update().clone().map(|h| (h, false)),
                Err(_) => break,
            },
            r = lease.changed() => match r {
                Ok(()) => lease.borrow_and_update().clone().map(|l| (l, false)),
                Err(_) => break,
            },
            r = scene.changed() => match r {
                Ok(()) => { deferred.scene = true; None }
                Err(_) => break,
            },
            r = replay.changed() => match r {
                Ok(()) => { deferred.replay = true; None }
                Err(_) => break,
            },
            _ = stats.tick() => {
                // Stopping: once the control loop has finished (its last frames, the robot damped,
                // are queued) or a second after, the queued frames go out, then the close.
                if hub.stopping() {
                    stop_ticks += 1;
                    if hub.loop_finished.load(Ordering::SeqCst) || stop_ticks > 1 {
                        while let Ok(f) = frames.try_recv() {
                            if sink.send(Message::Binary(f)).await.is_err() {
                                break;
                            }
                        }
                        sink.send(Message::Close(None)).await.ok();
                        break;
                    }
                }
                deferred.stats_since.get_or_insert_with(Instant::now);
                None
            }
        };
        let acking = counters.acking.load(Ordering::Relaxed);
        let in_flight = |sent: u64| acking.then(|| sent.saturating_sub(counters.acked.load(Ordering::Relaxed)));
        let window = protocol::ACK_WINDOW_FRAMES;
        // The deferred latest-value frames first, as the window allows, then what woke the loop.
        while let Some(kind) = deferred.next(in_flight(sent), window, Instant::now()) {
            let latest = match kind {
                DeferredKind::Scene => scene.borrow_and_update().clone(),
                DeferredKind::Replay => replay.borrow_and_update().clone(),
                DeferredKind::Stats => hub::encode(&ServerMsg::Stats(hub.stats_for(&counters))),
            };
            let Some(latest) = latest else { continue };
            if sink.send(Message::Binary(latest)).await.is_err() {
                return;
            }
            sent += 1;
        }
        let Some((frame, is_stream)) = frame else { continue };
        // Stream frames (telemetry, clouds) wait for nothing: behind the window they are dropped.
        if is_stream && acking && behind(sent, counters.acked.load(Ordering::Relaxed), window) {
            counters.dropped.fetch_add(1, Ordering::Relaxed);
            continue;
        }
        if sink.send(Message::Binary(frame)).await.is_err() {
            break;
        }
        sent += 1;
        deferred.last_was_stream |= is_stream;
    }
}

/// Whether a console that has processed `acked` of the `sent` frames is too far behind for another
/// stream frame: `window` or more unacknowledged.
pub fn behind(sent: u64, acked: u64, window: u64) -> bool {
    sent.saturating_sub(acked) >= window
}

/// Longest a due stats frame waits for a half-empty window before it may take a free slot, s.
pub const STATS_MAX_WAIT_S: f64 = 3.0;

/// The latest-value frames waiting for room in an acknowledging console's window: the scene and the
/// replay status changed, a stats frame is due (since when). Only the newest of each is ever sent.
#[derive(Debug, Default)]
pub struct Deferred {
    /// The scene changed since it was last sent.
    pub scene: bool,
    /// The replay status changed since it was last sent.
    pub replay: bool,
    /// A stats frame is due, since this instant (tokio's clock: a paused test clock governs the wait).
    pub stats_since: Option<Instant>,
    /// The last frame that took a slot of the window was a stream frame (telemetry, cloud).
    pub last_was_stream: bool,
}

/// Which deferred frame to send.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeferredKind {
    /// The newest scene.
    Scene,
    /// The newest replay status.
    Replay,
    /// Fresh stats.
    Stats,
}

impl Deferred {
    /// The deferred frame to send now with `in_flight` frames unacknowledged of `window` (`None`:
    /// a console without a window: everything at once), taken off the list; `None` when nothing waits or it
    /// must wait. Where it would leave the window more than half full, a deferred frame only follows a stream frame,
    /// so that a console handed a frame or two a second (a software-rendered page on a loaded
    /// machine) still gets every other slot's telemetry; stats then also wait
    /// [`STATS_MAX_WAIT_S`]. Scene and replay status go before stats.
    pub fn next(&mut self, in_flight: Option<u64>, window: u64, now: Instant) -> Option<DeferredKind> {
        let (room, crowded) = match in_flight {
            None => (true, false),
            // Crowded: this frame would leave the window more than half full.
            Some(n) => (n < window, 2 * (n + 1) > window),
        };
        if !room || (crowded && !self.last_was_stream) {
            return None;
        }
        let kind = if self.scene {
            self.scene = false;
            DeferredKind::Scene
        } else if self.replay {
            self.replay = false;
            DeferredKind::Replay
        } else {
            let since = self.stats_since?;
            if crowded && now.saturating_duration_since(since).as_secs_f64() < STATS_MAX_WAIT_S {
                return None;
            }
            self.stats_since = None;
            DeferredKind::Stats
        };
        self.last_was_stream = false;
        Some(kind)
    }
}

async fn recv_loop<R>(mut stream: R, direct_tx: mpsc::Sender<Bytes>, hub: Arc<Hub>, counters: Arc<ClientCounters>, mut who: Peer)
where
    R: Stream<Item = Result<Message, axum::Error>> + Unpin,
{
    let mut limiter = RateLimiter::new(hub.cfg.link.commands_per_s, hub.cfg.link.command_burst);
    let mut bad_tokens = 0u32;
    while let Some(msg) = stream.next().await {
        let bytes: Bytes = match msg {
            Ok(Message::Binary(b)) => b,
            // The browser console sends its frames as hex text (`protocol::client_frame_to_text`).
            Ok(Message::Text(t)) => Bytes::from(protocol::client_frame_from_text(t.as_str())),
            Ok(Message::Close(_)) | Err(_) => break,
            Ok(Message::Ping(_) | Message::Pong(_)) => continue,
        };
        let answer = match protocol::decode_client(&bytes) {
            Ok(ClientMsg::Command { id, cmd }) => command(&hub, &who, &mut limiter, id, cmd, &direct_tx).map(|outcome| ServerMsg::Reply(Reply { id, outcome })),
            Ok(ClientMsg::Ping { client_ms }) => Some(ServerMsg::Pong { client_ms }),
            Ok(ClientMsg::Ack { frames }) => {
                counters.acked.fetch_max(frames, Ordering::Relaxed);
                None
            }
            Ok(ClientMsg::Heartbeat) => {
                hub.heartbeat(who.id);
                None
            }
            Ok(ClientMsg::Auth { token, name }) => {
                if hub.cfg.link.token.matches(&token) {
                    let name = clean_name(&name);
                    tracing::info!(client = who.id, peer = %who.peer, name = %name, "console authenticated");
                    who.name = Some(name);
                    Some(ServerMsg::Session(session_of(&who)))
                } else {
                    bad_tokens += 1;
                    tracing::warn!(client = who.id, peer = %who.peer, attempts = bad_tokens, "wrong token");
                    if let Some(f) = hub::encode(&ServerMsg::Session(Session { client: who.id, authenticated: who.name.is_some(), message: "wrong token".into() })) {
                        direct_tx.try_send(f).ok();
                    }
                    if bad_tokens >= MAX_BAD_TOKENS {
                        tracing::warn!(client = who.id, peer = %who.peer, "too many wrong tokens; disconnecting the client");
                        break;
                    }
                    Some(ServerMsg::Error { message: "wrong token".into() })
                }
            }
            Err(e) => {
                let n = counters.rejected.fetch_add(1, Ordering::Relaxed) + 1;
                tracing::debug!(error = %e, rejected = n, "frame rejected");
                if n > MAX_REJECTED {
                    tracing::warn!(rejected = n, "too many bad frames; disconnecting the client");
                    break;
                }
                Some(ServerMsg::Error { message: e.to_string() })
            }
        };
        if let Some(frame) = answer.as_ref().and_then(hub::encode) {
            direct_tx.try_send(frame).ok();
        }
    }
}

/// Judges one command of `who`: the outcome to reply now, or `None` when the reply comes later
/// (from the control loop's tick, or when the lease holder answers a takeover).
fn command(hub: &Arc<Hub>, who: &Peer, limiter: &mut RateLimiter, id: u32, cmd: Command, reply: &mpsc::Sender<Bytes>) -> Option<Outcome> {
    let authed = who.name.is_some();
    let lease_cmd = matches!(cmd, Command::TakeControl | Command::ReleaseControl | Command::AnswerTakeover { .. });
    if (cmd.needs_lease() || lease_cmd) && !authed {
        return Some(Outcome::Refused(NOT_AUTHENTICATED.into()));
    }
    if cmd.is_kill() {
        // Any authenticated console, never rate-limited, never queued behind other commands.
        tracing::warn!(client = who.id, peer = %who.peer, "kill from the console");
        hub.submit_kill(id, reply.clone());
        return None;
    }
    if !limiter.allow() {
        return Some(Outcome::Refused(format!("rate limited: at most {} commands a second per console", hub.cfg.link.commands_per_s)));
    }
    let done = |v: LeaseVerdict| match v {
        LeaseVerdict::Done(_) => Some(Outcome::Accepted(hub.mode())),
        LeaseVerdict::Refused(why) => Some(Outcome::Refused(why)),
        LeaseVerdict::Asked(_) => None,
    };
    match cmd {
        Command::TakeControl => {
            let v = hub.take_control(who.operator(), id, reply.clone());
            if let LeaseVerdict::Asked(seq) = v {
                let (hub, wait) = (hub.clone(), Duration::from_secs_f64(hub.cfg.link.takeover_wait_s));
                tokio::spawn(async move {
                    tokio::time::sleep(wait).await;
                    hub.expire_takeover(seq);
                });
            }
            done(v)
        }
        Command::ReleaseControl => done(hub.release_control(who.id)),
        Command::AnswerTakeover { allow } => done(hub.answer_takeover(who.id, allow)),
        cmd => {
            if cmd.needs_lease()
                && let Some(why) = hub.lease_refusal(who.id)
            {
                return Some(Outcome::Refused(why));
            }
            if hub.submit(PendingCommand { id, cmd, reply: reply.clone() }) { None } else { Some(Outcome::Refused("server busy: command queue full".into())) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_closes_at_its_size() {
        let w = protocol::ACK_WINDOW_FRAMES;
        assert!(!behind(100 + w - 1, 100, w));
        assert!(behind(100 + w, 100, w));
        assert!(behind(101, 100, 1));
        assert!(!behind(50, 100, w), "an acknowledgement ahead of the count (a reconnect race) is harmless");
    }

    #[test]
    fn deferred_frames_wait_for_the_window_and_share_it_with_the_stream() {
        let w = protocol::ACK_WINDOW_FRAMES;
        let t0 = Instant::now();
        let mut d = Deferred { scene: true, replay: true, stats_since: Some(t0), last_was_stream: true };
        assert_eq!(d.next(Some(w), w, t0), None, "a full window holds everything");
        assert!(d.scene && d.replay && d.stats_since.is_some(), "and keeps it waiting");
        // A crowded window: one deferred frame after each stream frame, the scene first.
        assert_eq!(d.next(Some(w - 1), w, t0), Some(DeferredKind::Scene));
        assert_eq!(d.next(Some(w - 1), w, t0), None, "the next slot is the stream's");
        d.last_was_stream = true;
        assert_eq!(d.next(Some(w - 1), w, t0), Some(DeferredKind::Replay));
        d.last_was_stream = true;
        assert_eq!(d.next(Some(w - 1), w, t0), None, "stats wait in a crowded window …");
        let later = t0 + Duration::from_secs_f64(STATS_MAX_WAIT_S);
        assert_eq!(d.next(Some(w - 1), w, later), Some(DeferredKind::Stats), "… up to STATS_MAX_WAIT_S");
        // Room in the window: whatever waits goes at once.
        let mut d = Deferred { scene: true, replay: false, stats_since: Some(t0), last_was_stream: false };
        assert_eq!(d.next(Some(w / 2 - 1), w, t0), Some(DeferredKind::Scene));
        assert_eq!(d.next(Some(w / 2 - 1), w, t0), Some(DeferredKind::Stats));
        assert_eq!(d.next(Some(0), w, t0), None, "nothing left");
        // Without a window (plain /ws) everything goes at once.
        let mut d = Deferred { scene: true, replay: true, stats_since: Some(t0), last_was_stream: false };
        assert_eq!(d.next(None, w, t0), Some(DeferredKind::Scene));
        assert_eq!(d.next(None, w, t0), Some(DeferredKind::Replay));
        assert_eq!(d.next(None, w, t0), Some(DeferredKind::Stats));
        assert_eq!(d.next(None, w, t0), None);
        // A window of 1 (a page handed a frame a second) alternates stream and deferred frames.
        let mut d = Deferred { scene: true, replay: false, stats_since: Some(t0), last_was_stream: false };
        assert_eq!(d.next(Some(0), 1, t0), None, "the stream's turn");
        d.last_was_stream = true;
        assert_eq!(d.next(Some(0), 1, t0), Some(DeferredKind::Scene));
        d.last_was_stream = true;
        assert_eq!(d.next(Some(0), 1, t0), None, "stats wait STATS_MAX_WAIT_S");
        assert_eq!(d.next(Some(1), 1, later), None, "a full window holds them");
        assert_eq!(d.next(Some(0), 1, later), Some(DeferredKind::Stats));
    }
}
