//! The hub between the real-time threads and the WebSocket clients (issue 7: "the simulation and
//! control loop never wait on a client").
//!
//! Streams (telemetry, clouds) go to each client through its own bounded queue with `try_send`: a
//! full queue drops the frame for that client only and counts it; a closed one removes the client.
//! Values where only the latest matters (hello, scene) sit in `watch` channels, so a slow client
//! still ends up with the newest scene. Replies go through a second small per-client queue so a
//! flooded stream never eats them. The publishing side never blocks: one short mutex over the
//! client list, taken by the publisher and on connect/disconnect.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use axum::body::Bytes;
use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{self, BaseGoal, Command, FaultInfo, LeaseStatus, LinkLost, MissionMetrics, Operator, Phase, ReplayStatus, ServerMsg, Stats, TraceSample};
use crate::record::samples::{PerceptionSnapshot, Sample};
use crate::record::RecordHandle;
use serde::Serialize;
use tokio::sync::{mpsc, watch};

use super::ServeConfig;
use super::link::{self, LeaseTable, LeaseVerdict};

/// Trace history kept for late clients, samples (50 Hz → 20 s).
pub const TRACE_HISTORY: usize = 1000;
/// Replies / errors queued per client.
const DIRECT_QUEUE: usize = 32;
/// Commands queued for the control loop.
const COMMAND_QUEUE: usize = 256;
/// Kill replies waiting for the control loop's next tick (the kill itself is a flag: never full).
const KILL_REPLIES: usize = 256;

/// Locks a mutex, recovering the data if a holder panicked (the data here stays consistent: each
/// holder only replaces values).
pub fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Per-client counters.
#[derive(Debug, Default)]
pub struct ClientCounters {
    /// Stream frames queued.
    pub sent: AtomicU64,
    /// Stream frames dropped because the queue was full or the console was more than
    /// `ACK_WINDOW_FRAMES` behind its acknowledgements.
    pub dropped: AtomicU64,
    /// Frames the console has acknowledged processing (`ClientMsg::Ack`).
    pub acked: AtomicU64,
    /// The console acknowledges (it connected to `/ws?ack`): the window applies.
    pub acking: AtomicBool,
    /// Frames from the client that were rejected.
    pub rejected: AtomicU64,
}

struct ClientSlot {
    id: u64,
    stream: mpsc::Sender<Bytes>,
    counters: Arc<ClientCounters>,
}

/// What a connection gets when it registers.
pub struct ClientHandle {
    /// Client id.
    pub id: u64,
    /// Its address as the server saw it (`in-process` for channel connections).
    pub peer: String,
    /// Stream frames.
    pub stream: mpsc::Receiver<Bytes>,
    /// Sender of replies and errors to this client.
    pub direct_tx: mpsc::Sender<Bytes>,
    /// Replies and errors.
    pub direct: mpsc::Receiver<Bytes>,
    /// Its counters.
    pub counters: Arc<ClientCounters>,
}

/// A console command on its way to the control loop.
#[derive(Debug)]
pub struct PendingCommand {
    /// The client's id for it.
    pub id: u32,
    /// The command.
    pub cmd: Command,
    /// Where the reply goes.
    pub reply: mpsc::Sender<Bytes>,
}

/// Control-loop counters.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct LoopStats {
    /// Ticks run since start.
    pub ticks: u64,
    /// Ticks that woke more than one period late.
    pub overruns: u64,
    /// Median tick lateness over the last second, µs.
    pub lateness_p50_us: f32,
    /// 99th percentile tick lateness over the last second, µs.
    pub lateness_p99_us: f32,
    /// Longest tick body (sim step + controller + publishing) over the last second, µs.
    pub busy_max_us: f32,
}

/// One request's verdict in `/api/state`.
#[derive(Debug, Clone, Serialize)]
pub struct ApiVerdict {
    /// The request.
    pub request: Request,
    /// Allowed now.
    pub allowed: bool,
    /// Why not.
    pub reason: Option<String>,
}

/// The robot pose in `/api/state`.
#[derive(Debug, Clone, Serialize)]
pub struct ApiPose {
    /// Base position, world frame, m.
    pub p: [f32; 3],
    /// Base orientation (w, x, y, z).
    pub q_wxyz: [f32; 4],
    /// Yaw, rad.
    pub yaw_rad: f32,
}

/// `/api/state`.
#[derive(Debug, Clone, Serialize)]
pub struct ApiState {
    /// Scenario.
    pub scenario: String,
    /// World seed.
    pub seed: u64,
    /// Resets so far.
    pub world_revision: u32,
    /// Control tick.
    pub tick: u64,
    /// Controller time, s.
    pub time_s: f64,
    /// FSM mode.
    pub mode: Mode,
    /// Every request with its verdict for an operator now.
    pub allowed_requests: Vec<ApiVerdict>,
    /// The mission's phase (its snake_case name), null when none runs or ran.
    pub mission_phase: Option<Phase>,
    /// The console's label of the mission stage (`READY`, `NAVIGATING`, `ABORTED`, …).
    pub mission_stage: &'static str,
    /// The running (or last) mission's figures: goal distance, awaited button, peak force, failure.
    pub mission: MissionMetrics,
    /// The preset live missions start from (`felis serve --preset`; none in a replay).
    pub mission_preset: Option<crate::mission::Preset>,
    /// Robot pose.
    pub robot_pose: ApiPose,
    /// Last fault.
    pub last_fault: Option<FaultInfo>,
    /// Loop counters.
    pub control_loop: LoopStats,
    /// Connected clients.
    pub clients: u32,
    /// Who holds control, who asks for it, the deadman's last trip.
    pub lease: LeaseStatus,
    /// Where the replay stands (`felis replay --bind` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replay: Option<ReplayStatus>,
    /// The session recording (`felis serve --record DIR` only): the file, or why there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<RecordingState>,
    /// The robot's link: `kind` (`sim`, `dds`, `replay`), `connected`, `lowstate_hz`,
    /// `lowstate_age_ms`, `crc_errors`, `listen_only`, `fault`.
    pub robot: crate::robot::LinkHealth,
}

/// The live session's recording, in `/api/state`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordingState {
    /// The file being written (none when the recorder could not start).
    pub file: Option<String>,
    /// Recording now (false: unrecorded, see `reason`).
    pub recording: bool,
    /// Why the session is unrecorded.
    pub reason: Option<String>,
    /// Samples dropped so far in this file (the loop never waits on the recorder).
    pub dropped: u64,
    /// Files finished so far (one per world: a reset starts a new one).
    pub files_done: u32,
}

/// State shared by the threads and the handlers.
pub struct Hub {
    /// The server's configuration.
    pub cfg: ServeConfig,
    /// Set to stop the threads.
    pub stop: AtomicBool,
    clients: Mutex<Vec<ClientSlot>>,
    next_client: AtomicU64,
    /// Latest `Hello` frame.
    pub hello: watch::Sender<Option<Bytes>>,
    /// Latest `Scene` frame.
    pub scene: watch::Sender<Option<Bytes>>,
    /// Latest `Replay` frame (replay servers only).
    pub replay: watch::Sender<Option<Bytes>>,
    /// The session recording's state (`--record` only).
    pub recording: Mutex<Option<RecordingState>>,
    /// Where the scene thread records perception runs (`--record` only).
    pub perception_tap: Mutex<PerceptionTap>,
    commands_tx: SyncSender<PendingCommand>,
    commands_rx: Mutex<Option<Receiver<PendingCommand>>>,
    /// Latest `/api/state` (none before the first tick).
    pub api_state: Mutex<Option<ApiState>>,
    /// Recent trace samples.
    pub traces: Mutex<VecDeque<TraceSample>>,
    /// Control-loop counters.
    pub loop_stats: Mutex<LoopStats>,
    /// Latest base-pose goal (for the mission metrics).
    pub goal: Mutex<Option<BaseGoal>>,
    /// Clouds skipped because the labeller was busy.
    pub clouds_skipped: AtomicU64,
    /// The operator lease.
    lease: Mutex<LeaseTable>,
    /// Latest `Lease` frame (none until the lease first changes).
    pub lease_frame: watch::Sender<Option<Bytes>>,
    /// Heartbeats from the lease holder (and grants) so far: the deadman watches it move.
    pub heartbeats: AtomicU64,
    kill_flag: AtomicBool,
    kill_replies: Mutex<Vec<(u32, mpsc::Sender<Bytes>)>>,
    /// Why the server is unhealthy (a stalled or dead control loop); latched until a world reset.
    pub health_fault: Mutex<Option<String>>,
    /// Set by the control loop (or the replay thread) once it has ended after a stop.
    pub loop_finished: AtomicBool,
    /// Test hook: the control loop sleeps this long in its next tick, ms (a stall).
    pub inject_stall_ms: AtomicU64,
}

impl Hub {
    /// An empty hub.
    pub fn new(cfg: ServeConfig) -> Self {
        let (commands_tx, commands_rx) = std::sync::mpsc::sync_channel(COMMAND_QUEUE);
        Self {
            cfg,
            stop: AtomicBool::new(false),
            clients: Mutex::new(Vec::new()),
            next_client: AtomicU64::new(1),
            hello: watch::Sender::new(None),
            scene: watch::Sender::new(None),
            replay: watch::Sender::new(None),
            recording: Mutex::new(None),
            perception_tap: Mutex::new(Default::default()),
            commands_tx,
            commands_rx: Mutex::new(Some(commands_rx)),
            api_state: Mutex::new(None),
            traces: Mutex::new(VecDeque::with_capacity(TRACE_HISTORY)),
            loop_stats: Mutex::new(LoopStats::default()),
            goal: Mutex::new(None),
            clouds_skipped: AtomicU64::new(0),
            lease: Mutex::new(LeaseTable::default()),
            lease_frame: watch::Sender::new(None),
            heartbeats: AtomicU64::new(0),
            kill_flag: AtomicBool::new(false),
            kill_replies: Mutex::new(Vec::new()),
            health_fault: Mutex::new(None),
            inject_stall_ms: AtomicU64::new(0),
            loop_finished: AtomicBool::new(false),
        }
    }

    /// True once the server is stopping.
    pub fn stopping(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Registers an in-process client (tests drive connections over channels).
    pub fn register(&self) -> ClientHandle {
        self.register_from("in-process".into())
    }

    /// Registers a client from `peer` with a stream queue of `cfg.client_queue` frames.
    pub fn register_from(&self, peer: String) -> ClientHandle {
        let id = self.next_client.fetch_add(1, Ordering::Relaxed);
        let (stream_tx, stream) = mpsc::channel(self.cfg.client_queue.max(1));
        let (direct_tx, direct) = mpsc::channel(DIRECT_QUEUE);
        let counters = Arc::new(ClientCounters::default());
        lock(&self.clients).push(ClientSlot { id, stream: stream_tx, counters: counters.clone() });
        tracing::info!(client = id, peer = %peer, "console connected");
        ClientHandle { id, peer, stream, direct_tx, direct, counters }
    }

    /// Removes a client; its lease and takeover request end.
    pub fn unregister(&self, id: u64) {
        lock(&self.clients).retain(|c| c.id != id);
        tracing::info!(client = id, "console disconnected");
        let mut lease = lock(&self.lease);
        let (changed, granted) = lease.forget(id);
        if let Some(t) = granted {
            reply_takeover(&t, Ok(String::new()), self.mode());
        }
        if changed {
            self.publish_lease(&lease);
        }
    }

    /// The mode of the newest `/api/state` (Idle before the first tick).
    pub fn mode(&self) -> Mode {
        lock(&self.api_state).as_ref().map_or(Mode::Idle, |s| s.mode)
    }

    fn publish_lease(&self, lease: &LeaseTable) {
        self.lease_frame.send_replace(encode(&ServerMsg::Lease(lease.status())));
    }

    /// The lease as the consoles see it.
    pub fn lease_status(&self) -> LeaseStatus {
        lock(&self.lease).status()
    }

    /// Why `client` may not command the robot (`None`: it holds the lease).
    pub fn lease_refusal(&self, client: u64) -> Option<String> {
        lock(&self.lease).refusal(client)
    }

    /// A heartbeat from `client`: counted when it holds the lease.
    pub fn heartbeat(&self, client: u64) {
        if lock(&self.lease).holds(client) {
            self.heartbeats.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// `by` asks for control. A grant counts as a heartbeat (the new holder's deadman starts now).
    pub fn take_control(&self, by: Operator, id: u32, reply: mpsc::Sender<Bytes>) -> LeaseVerdict {
        let mut lease = lock(&self.lease);
        let v = lease.take(by, id, reply);
        if !matches!(v, LeaseVerdict::Refused(_)) {
            self.heartbeats.fetch_add(1, Ordering::Relaxed);
            self.publish_lease(&lease);
        }
        v
    }

    /// The holder `client` answers the pending takeover.
    pub fn answer_takeover(&self, client: u64, allow: bool) -> LeaseVerdict {
        let mut lease = lock(&self.lease);
        let (v, asker) = lease.answer(client, allow);
        if let Some((t, outcome)) = asker {
            reply_takeover(&t, outcome, self.mode());
            self.heartbeats.fetch_add(1, Ordering::Relaxed);
            self.publish_lease(&lease);
        }
        v
    }

    /// The takeover `seq` waited its time: granted unless answered meanwhile.
    pub fn expire_takeover(&self, seq: u64) {
        let mut lease = lock(&self.lease);
        if let Some(t) = lease.expire(seq) {
            reply_takeover(&t, Ok(String::new()), self.mode());
            self.heartbeats.fetch_add(1, Ordering::Relaxed);
            self.publish_lease(&lease);
        }
    }

    /// `client` gives control up.
    pub fn release_control(&self, client: u64) -> LeaseVerdict {
        let mut lease = lock(&self.lease);
        match lease.release(client) {
            None => LeaseVerdict::Refused("you do not hold control".into()),
            Some(granted) => {
                if let Some(t) = granted {
                    reply_takeover(&t, Ok(String::new()), self.mode());
                }
                self.publish_lease(&lease);
                LeaseVerdict::Done("control released".into())
            }
        }
    }

    /// The deadman tripped: every console is told (and a returning one sees it).
    pub fn note_link_lost(&self, mut lost: LinkLost) {
        let mut lease = lock(&self.lease);
        lost.count = lease.link_lost.as_ref().map_or(1, |l| l.count + 1);
        tracing::warn!(message = %lost.message, "deadman");
        lease.link_lost = Some(lost);
        self.publish_lease(&lease);
    }

    /// Kill on its own lane: a flag the control loop reads before anything else each tick, so no
    /// queue can hold it back. The reply comes from that tick's verdict.
    pub fn submit_kill(&self, id: u32, reply: mpsc::Sender<Bytes>) {
        {
            let mut replies = lock(&self.kill_replies);
            if replies.len() < KILL_REPLIES {
                replies.push((id, reply));
            }
        }
        self.kill_flag.store(true, Ordering::SeqCst);
    }

    /// The kills since the last call (`None`: none), with their replies.
    pub fn take_kills(&self) -> Option<Vec<(u32, mpsc::Sender<Bytes>)>> {
        if !self.kill_flag.swap(false, Ordering::SeqCst) {
            return None;
        }
        Some(std::mem::take(&mut *lock(&self.kill_replies)))
    }

    /// Marks the server unhealthy with `why` (the first reason is kept).
    pub fn fault(&self, why: String) {
        let mut f = lock(&self.health_fault);
        if f.is_none() {
            tracing::error!(reason = %why, "watchdog");
            *f = Some(why);
        }
    }

    /// Connected clients.
    pub fn client_count(&self) -> usize {
        lock(&self.clients).len()
    }

    /// Offers a stream frame to every client without waiting: full queues drop it (counted),
    /// closed ones are removed.
    pub fn publish(&self, frame: Bytes) {
        let mut clients = lock(&self.clients);
        clients.retain(|c| match c.stream.try_send(frame.clone()) {
            Ok(()) => {
                c.counters.sent.fetch_add(1, Ordering::Relaxed);
                true
            }
            Err(mpsc::error::TrySendError::Full(_)) => {
                c.counters.dropped.fetch_add(1, Ordering::Relaxed);
                true
            }
            Err(mpsc::error::TrySendError::Closed(_)) => false,
        });
    }

    /// Encodes and publishes a stream message; an encoding failure is logged and the frame skipped.
    pub fn publish_msg(&self, msg: &ServerMsg) {
        if let Some(frame) = encode(msg) {
            self.publish(frame);
        }
    }

    /// Queues a command for the control loop; `false` when the queue is full.
    pub fn submit(&self, cmd: PendingCommand) -> bool {
        match self.commands_tx.try_send(cmd) {
            Ok(()) => true,
            Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => false,
        }
    }

    /// The command queue's receiving end (the control loop takes it once).
    pub fn take_commands(&self) -> Option<Receiver<PendingCommand>> {
        lock(&self.commands_rx).take()
    }

    /// Appends a trace sample.
    pub fn push_trace(&self, s: TraceSample) {
        let mut t = lock(&self.traces);
        if t.len() >= TRACE_HISTORY {
            t.pop_front();
        }
        t.push_back(s);
    }

    /// Stats for one client.
    pub fn stats_for(&self, c: &ClientCounters) -> Stats {
        let l = *lock(&self.loop_stats);
        Stats {
            frames_sent: c.sent.load(Ordering::Relaxed),
            frames_dropped: c.dropped.load(Ordering::Relaxed),
            frames_rejected: c.rejected.load(Ordering::Relaxed),
            clients: self.client_count() as u32,
            ticks: l.ticks,
            overruns: l.overruns,
            lateness_p50_us: l.lateness_p50_us,
            lateness_p99_us: l.lateness_p99_us,
            clouds_skipped: self.clouds_skipped.load(Ordering::Relaxed),
        }
    }

    /// Frames dropped for each client (id, dropped), for tests and benchmarks.
    pub fn dropped_per_client(&self) -> Vec<(u64, u64)> {
        lock(&self.clients).iter().map(|c| (c.id, c.counters.dropped.load(Ordering::Relaxed))).collect()
    }
}

/// Encodes a server message, logging (not panicking) on failure.
pub fn encode(msg: &ServerMsg) -> Option<Bytes> {
    match protocol::encode_server(msg) {
        Ok(v) => Some(Bytes::from(v)),
        Err(e) => {
            tracing::error!(error = %e, "could not encode a frame; skipped");
            None
        }
    }
}

/// The perception hand-off between the scene thread and the session recorder.
#[derive(Default)]
pub struct PerceptionTap {
    /// The current file's handle and the world revision it records.
    pub handle: Option<(u32, RecordHandle)>,
    /// The latest snapshot of that world (for the index row).
    pub latest: Option<Box<PerceptionSnapshot>>,
}

impl PerceptionTap {
    /// Records a perception run of world `revision` at `t_s` (dropped when it belongs to another world).
    pub fn record(&mut self, revision: u32, t_s: f64, snap: PerceptionSnapshot) {
        let Some((rev, h)) = &self.handle else { return };
        if *rev != revision {
            return;
        }
        h.record(t_s, Sample::Perception(Box::new(snap.clone())));
        self.latest = Some(Box::new(snap));
    }
}

/// Answers a takeover's asker: accepted with `mode` (the lease changes no mode) or refused.
fn reply_takeover(t: &link::PendingTakeover, outcome: Result<String, String>, mode: felis_shared::modes::Mode) {
    use felis_shared::protocol::{Outcome, Reply, ServerMsg};
    let outcome = match outcome {
        Ok(_) => Outcome::Accepted(mode),
        Err(why) => Outcome::Refused(why),
    };
    if let Some(frame) = encode(&ServerMsg::Reply(Reply { id: t.id, outcome })) {
        t.reply.try_send(frame).ok();
    }
}

