//! A console connection over in-process channels instead of TCP: `ws::serve_connection` (what
//! `/ws` runs for each socket) runs on the test's runtime over a pair of tokio channels, and the
//! test publishes into the [`Hub`] itself, as the sim loop does. Run on a paused clock
//! (`#[tokio::test(start_paused = true)]`), nothing depends on the machine's speed: the clock
//! moves only when every task waits ([`settle`]) or when the test sleeps, so the send loop's 1 Hz
//! stats and its waits are virtual time.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use axum::extract::ws::Message;
use felis_server::serve::hub::ClientCounters;
use felis_server::serve::{Hub, ServeConfig, ws};
use felis_shared::protocol::{self, ClientMsg, LabelSource, PointCloud, ServerMsg};
use tokio::sync::mpsc;

/// A hub without a sim loop: `queue` stream frames per client.
pub fn hub(queue: usize) -> Arc<Hub> {
    let mut cfg = ServeConfig::new("default", 1);
    cfg.policy = None;
    cfg.client_queue = queue;
    Arc::new(Hub::new(cfg))
}

/// A stream frame numbered `seq` (an empty cloud whose time is `seq` s).
pub fn frame(seq: u32) -> ServerMsg {
    ServerMsg::Cloud(PointCloud::quantise(f64::from(seq), [0.0; 3], &[], &[], LabelSource::None))
}

/// The numbers of the stream frames among `msgs`, in order.
pub fn seqs(msgs: &[ServerMsg]) -> Vec<u32> {
    msgs.iter().filter_map(|m| if let ServerMsg::Cloud(c) = m { Some(c.time_s as u32) } else { None }).collect()
}

/// The stats frames among `msgs`.
pub fn stats(msgs: &[ServerMsg]) -> Vec<protocol::Stats> {
    msgs.iter().filter_map(|m| if let ServerMsg::Stats(s) = m { Some(*s) } else { None }).collect()
}

/// Returns once every task of the runtime waits: on a paused clock a sleep ends only when nothing
/// else can run (the clock then moves 1 ms, far from the next 1 Hz stats tick).
pub async fn settle() {
    tokio::time::sleep(Duration::from_millis(1)).await;
}

/// One console on a channel transport.
pub struct ChannelConsole {
    /// Its client id in the hub.
    pub id: u64,
    /// Its counters in the hub.
    pub counters: Arc<ClientCounters>,
    /// Frames received so far (what its acknowledgements count).
    pub seen: u64,
    to_server: mpsc::UnboundedSender<Result<Message, axum::Error>>,
    from_server: mpsc::Receiver<Message>,
    /// The connection's task (ends when either side ends; the client is then unregistered).
    pub task: tokio::task::JoinHandle<()>,
}

impl ChannelConsole {
    /// Connects to `hub` as `/ws?ack` (`acking`) or `/ws`; the transport holds `buffer` frames
    /// the console has not read before the server's send waits (a socket's buffers).
    pub fn connect(hub: &Arc<Hub>, acking: bool, buffer: usize) -> Self {
        let client = hub.register();
        client.counters.acking.store(acking, Ordering::Relaxed);
        let (id, counters) = (client.id, client.counters.clone());
        let (out_tx, from_server) = mpsc::channel::<Message>(buffer);
        let sink = Box::pin(futures_util::sink::unfold(out_tx, |tx, m: Message| async move { tx.send(m).await.map(|()| tx) }));
        let (to_server, mut in_rx) = mpsc::unbounded_channel();
        let stream = futures_util::stream::poll_fn(move |cx| in_rx.poll_recv(cx));
        let task = tokio::spawn(ws::serve_connection(sink, stream, hub.clone(), client));
        Self { id, counters, seen: 0, to_server, from_server, task }
    }

    /// The frames that have arrived, decoded, without waiting.
    pub fn take(&mut self) -> Vec<ServerMsg> {
        let mut out = Vec::new();
        while let Ok(m) = self.from_server.try_recv() {
            if let Message::Binary(b) = m {
                out.push(protocol::decode_server(&b).expect("server frames decode"));
                self.seen += 1;
            }
        }
        out
    }

    /// [`settle`], then [`Self::take`].
    pub async fn settled(&mut self) -> Vec<ServerMsg> {
        settle().await;
        self.take()
    }

    /// Everything the server sends until it has nothing more to send without the clock moving
    /// past the next stats tick (reading frees the transport for the next frame).
    pub async fn drain(&mut self) -> Vec<ServerMsg> {
        let mut all = Vec::new();
        loop {
            let got = self.settled().await;
            if got.is_empty() {
                return all;
            }
            all.extend(got);
        }
    }

    /// Sends a client message and lets the server handle it.
    pub async fn send(&mut self, msg: &ClientMsg) {
        let frame = protocol::encode_client(msg).unwrap();
        self.to_server.send(Ok(Message::Binary(frame.into()))).expect("connection open");
        settle().await;
    }

    /// Sends raw bytes as a binary frame (a client's bad frame) and lets the server handle them.
    pub async fn send_bytes(&mut self, bytes: Vec<u8>) {
        self.to_server.send(Ok(Message::Binary(bytes.into()))).expect("connection open");
        settle().await;
    }

    /// Acknowledges every frame received so far.
    pub async fn ack(&mut self) {
        self.send(&ClientMsg::Ack { frames: self.seen }).await;
        assert_eq!(self.counters.acked.load(Ordering::Relaxed), self.seen, "the acknowledgement was handled");
    }

    /// Frames dropped for this console so far.
    pub fn dropped(&self) -> u64 {
        self.counters.dropped.load(Ordering::Relaxed)
    }

    /// Stream frames queued for this console so far.
    pub fn queued(&self) -> u64 {
        self.counters.sent.load(Ordering::Relaxed)
    }

    /// The console vanishes: both ends of its transport close.
    pub fn vanish(self) -> tokio::task::JoinHandle<()> {
        self.task
    }
}
