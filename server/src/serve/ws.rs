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
//! acknowledgement instead, the window left such a page a backlog of 100 frames to drain). Hello, scene, replies and stats always go out. A console
//! that never acknowledges is limited by its queue alone.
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
    let id = client.id;
    let (sink, stream) = socket.split();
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
    loop {
        let frame = tokio::select! {
            f = frames.recv() => match f {
                Some(_) if counters.acking.load(Ordering::Relaxed) && behind(sent, counters.acked.load(Ordering::Relaxed)) => {
                    counters.dropped.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
                Some(f) => f,
                None => break,
            },
            d = direct.recv() => match d { Some(d) => d, None => break },
            r = hello.changed() => match r {
                Ok(()) => match hello.borrow_and_update().clone() { Some(f) => f, None => continue },
                Err(_) => break,
            },
            r = scene.changed() => match r {
                Ok(()) => match scene.borrow_and_update().clone() { Some(f) => f, None => continue },
                Err(_) => break,
            },
            r = replay.changed() => match r {
                Ok(()) => match replay.borrow_and_update().clone() { Some(f) => f, None => continue },
                Err(_) => break,
            },
            _ = stats.tick() => {
                if hub.stopping() {
                    sink.send(Message::Close(None)).await.ok();
                    break;
                }
                match hub::encode(&ServerMsg::Stats(hub.stats_for(&counters))) { Some(f) => f, None => continue }
            }
        };
        if sink.send(Message::Binary(frame)).await.is_err() {
            break;
        }
        sent += 1;
    }
}

/// Whether a console that has processed `acked` of the `sent` frames is too far behind for another
/// stream frame: `ACK_WINDOW_FRAMES` or more unacknowledged.
pub fn behind(sent: u64, acked: u64) -> bool {
    sent.saturating_sub(acked) >= protocol::ACK_WINDOW_FRAMES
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
        assert!(!behind(100 + w - 1, 100));
        assert!(behind(100 + w, 100));
        assert!(!behind(50, 100), "an acknowledgement ahead of the count (a reconnect race) is harmless");
    }
}
