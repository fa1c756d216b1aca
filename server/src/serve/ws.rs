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
//! A bad frame (garbage, wrong version, oversized for the protocol) is answered with
//! `ServerMsg::Error` and counted; the connection stays open. Frames beyond the WebSocket limit
//! ([`WS_MAX_MESSAGE`]) are refused by the transport, which closes the connection.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use axum::body::Bytes;
use axum::extract::{RawQuery, State};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::response::Response;
use felis_shared::protocol::{self, ClientMsg, Outcome, Reply, ServerMsg, Traces};
use futures_util::{Sink, SinkExt, Stream, StreamExt};
use tokio::sync::mpsc;
use tokio::time::Instant;

use super::hub::{self, ClientCounters, ClientHandle, Hub, PendingCommand, lock};

/// Largest WebSocket message the transport accepts, bytes (bigger ones close the connection).
pub const WS_MAX_MESSAGE: usize = 64 * 1024;
/// Rejected frames after which a client is disconnected.
pub const MAX_REJECTED: u64 = 10_000;

/// Upgrades to a WebSocket.
pub async fn ws_handler(ws: WebSocketUpgrade, State(hub): State<Arc<Hub>>, RawQuery(query): RawQuery) -> Response {
    let acking = query.is_some_and(|q| q.split('&').any(|kv| kv == "ack" || kv.starts_with("ack=")));
    ws.max_message_size(WS_MAX_MESSAGE).max_frame_size(WS_MAX_MESSAGE).on_upgrade(move |socket| handle_socket(socket, hub, acking))
}

async fn handle_socket(socket: WebSocket, hub: Arc<Hub>, acking: bool) {
    let client = hub.register();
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

/// Runs one connection until either side ends.
pub async fn run_connection<S, R>(sink: S, stream: R, hub: Arc<Hub>, client: ClientHandle)
where
    S: Sink<Message> + Unpin + Send + 'static,
    R: Stream<Item = Result<Message, axum::Error>> + Unpin + Send + 'static,
{
    let ClientHandle { stream: frames, direct_tx, direct, counters, .. } = client;
    let mut send_task = tokio::spawn(send_loop(sink, frames, direct, hub.clone(), counters.clone()));
    let mut recv_task = tokio::spawn(recv_loop(stream, direct_tx, hub, counters));
    tokio::select! {
        _ = &mut send_task => recv_task.abort(),
        _ = &mut recv_task => send_task.abort(),
    }
}

async fn send_loop<S>(mut sink: S, mut frames: mpsc::Receiver<Bytes>, mut direct: mpsc::Receiver<Bytes>, hub: Arc<Hub>, counters: Arc<ClientCounters>)
where
    S: Sink<Message> + Unpin,
{
    let mut hello = hub.hello.subscribe();
    let mut scene = hub.scene.subscribe();
    let mut replay = hub.replay.subscribe();
    // Every frame sent on this connection (what the console's acknowledgements count).
    let mut sent: u64 = 0;
    let mut first: Vec<Bytes> = Vec::new();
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
            r = scene.changed() => match r {
                Ok(()) => { deferred.scene = true; None }
                Err(_) => break,
            },
            r = replay.changed() => match r {
                Ok(()) => { deferred.replay = true; None }
                Err(_) => break,
            },
            _ = stats.tick() => {
                if hub.stopping() {
                    sink.send(Message::Close(None)).await.ok();
                    break;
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

async fn recv_loop<R>(mut stream: R, direct_tx: mpsc::Sender<Bytes>, hub: Arc<Hub>, counters: Arc<ClientCounters>)
where
    R: Stream<Item = Result<Message, axum::Error>> + Unpin,
{
    while let Some(msg) = stream.next().await {
        let bytes: Bytes = match msg {
            Ok(Message::Binary(b)) => b,
            // The browser console sends its frames as hex text (`protocol::client_frame_to_text`).
            Ok(Message::Text(t)) => Bytes::from(protocol::client_frame_from_text(t.as_str())),
            Ok(Message::Close(_)) | Err(_) => break,
            Ok(Message::Ping(_) | Message::Pong(_)) => continue,
        };
        let answer = match protocol::decode_client(&bytes) {
            Ok(ClientMsg::Command { id, cmd }) => {
                if hub.submit(PendingCommand { id, cmd, reply: direct_tx.clone() }) {
                    None
                } else {
                    Some(ServerMsg::Reply(Reply { id, outcome: Outcome::Refused("server busy: command queue full".into()) }))
                }
            }
            Ok(ClientMsg::Ping { client_ms }) => Some(ServerMsg::Pong { client_ms }),
            Ok(ClientMsg::Ack { frames }) => {
                counters.acked.fetch_max(frames, Ordering::Relaxed);
                None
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
