//! The recorder: a bounded channel from the run loop to a background thread that encodes samples
//! and writes one MCAP file per trial (lz4 chunks, closed and flushed every half second of recorded
//! time). A kill loses what is not yet flushed: under [`Overflow::Block`] the run waits whenever it
//! is more than [`RecorderOptions::max_unflushed_s`] (1 s) of recorded time ahead of the flushed
//! part, so a `kill -9` loses at most that (issue 33 "recorder under kill"). Recording never takes the loop down: an unwritable
//! folder fails [`Recorder::start`] (the caller goes on unrecorded), a later write error stops the
//! writer and comes back as [`RecordingStatus::Unrecorded`].

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TryRecvError, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions};

use super::RecordError;
use super::encode::encode;
use super::samples::{Sample, TrialMeta, TrialMetrics};
use super::topics::Topic;

/// What a full channel does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Overflow {
    /// Drop the sample and count it: the loop never waits (real-time loops).
    Drop,
    /// Wait for room: nothing is lost (simulated-clock runs, which may outrun the disk).
    Block,
}

/// Recorder settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RecorderOptions {
    /// Samples the channel holds before [`Overflow`] applies.
    pub capacity: usize,
    /// What a full channel does.
    pub overflow: Overflow,
    /// Uncompressed chunk size at which a chunk is closed early, bytes.
    pub chunk_size: u64,
    /// A chunk is closed and flushed to the OS at least this often in recorded time, s.
    pub flush_every_s: f64,
    /// [`Overflow::Block`] only: a sample more than this far (recorded time, s) ahead of everything
    /// flushed to the OS waits until the writer has caught up, bounding what a kill loses.
    pub max_unflushed_s: f64,
    /// Compress chunks with lz4 (off: uncompressed chunks).
    pub compress: bool,
}

impl Default for RecorderOptions {
    fn default() -> Self {
        Self { capacity: 4096, overflow: Overflow::Drop, chunk_size: 4 << 20, flush_every_s: 0.5, max_unflushed_s: 1.0, compress: true }
    }
}

impl RecorderOptions {
    /// Defaults with [`Overflow::Block`] (simulated-clock runs).
    pub fn blocking() -> Self {
        Self { overflow: Overflow::Block, ..Self::default() }
    }
}

/// How a recording ended.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RecordingStatus {
    /// The file is complete.
    Recorded,
    /// The writer failed; the file (if any) holds what was written before.
    Unrecorded {
        /// Why.
        reason: String,
    },
}

/// The outcome of a recording.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RecordingReport {
    /// The file (or the sink's label).
    pub path: PathBuf,
    /// Complete or not.
    pub status: RecordingStatus,
    /// Messages written.
    pub messages: u64,
    /// Messages per topic.
    pub per_topic: BTreeMap<String, u64>,
    /// Samples dropped because the channel was full.
    pub dropped: u64,
    /// Samples discarded after the writer failed.
    pub discarded: u64,
    /// Message payload bytes before compression.
    pub payload_bytes: u64,
    /// File size, bytes (0 for a sink that is not a file).
    pub file_bytes: u64,
    /// First and last log time, ns.
    pub time_range_ns: Option<(u64, u64)>,
}

impl RecordingReport {
    /// True when the file is complete.
    pub fn is_recorded(&self) -> bool {
        self.status == RecordingStatus::Recorded
    }
}

/// Counters shared by the handles and the writer thread.
#[derive(Debug, Default)]
struct Shared {
    failed: AtomicBool,
    dropped: [AtomicU64; Topic::ALL.len()],
    discarded: AtomicU64,
    error: Mutex<Option<String>>,
    /// Samples queued by the handles.
    sent: AtomicU64,
    /// Samples the writer has flushed to the OS (or discarded after a failure).
    flushed: AtomicU64,
    /// Largest log time flushed to the OS, ns.
    durable_ns: AtomicU64,
    /// Log time a handle waits to queue (0: none), so an idle writer flushes for it.
    waiting_ns: AtomicU64,
    /// [`RecorderOptions::max_unflushed_s`], ns.
    max_unflushed_ns: AtomicU64,
    /// The writer thread has stopped.
    closed: AtomicBool,
}

impl Shared {
    fn dropped_total(&self) -> u64 {
        self.dropped.iter().map(|d| d.load(Ordering::Relaxed)).sum()
    }
}

/// How long the writer sleeps when its channel is empty.
const POLL: std::time::Duration = std::time::Duration::from_millis(2);

// Mostly `Sample`s (see `Sample`'s note): boxing them would allocate per tick.
#[allow(clippy::large_enum_variant)]
enum Envelope {
    Sample(u64, Sample),
    Finish(Option<Box<TrialMetrics>>),
}

/// Seconds → ns (negative and NaN → 0).
pub fn to_ns(t_s: f64) -> u64 {
    if t_s.is_finite() && t_s > 0.0 { (t_s * 1e9).round() as u64 } else { 0 }
}

/// A cheap, cloneable way to record from any thread.
#[derive(Clone)]
pub struct RecordHandle {
    tx: SyncSender<Envelope>,
    shared: Arc<Shared>,
    overflow: Overflow,
}

impl RecordHandle {
    /// Records `sample` at run time `t_s` (s). Returns false when it was not queued (channel full
    /// under [`Overflow::Drop`], counted; or the writer has stopped).
    pub fn record(&self, t_s: f64, sample: Sample) -> bool {
        if self.shared.failed.load(Ordering::Relaxed) {
            self.shared.discarded.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        let topics = sample.topics();
        let t_ns = to_ns(t_s);
        let env = Envelope::Sample(t_ns, sample);
        match self.overflow {
            Overflow::Block => {
                self.wait_for_flushed(t_ns);
                let ok = self.tx.send(env).is_ok();
                if ok {
                    self.shared.sent.fetch_add(1, Ordering::Release);
                }
                ok
            }
            Overflow::Drop => match self.tx.try_send(env) {
                Ok(()) => {
                    self.shared.sent.fetch_add(1, Ordering::Release);
                    true
                }
                Err(TrySendError::Full(_)) => {
                    for t in topics {
                        self.shared.dropped[t.index()].fetch_add(1, Ordering::Relaxed);
                    }
                    false
                }
                Err(TrySendError::Disconnected(_)) => false,
            },
        }
    }

    /// Waits while `t_ns` is more than `max_unflushed_ns` ahead of the flushed log time and the
    /// writer still holds unflushed samples (it flushes at the next chunk boundary, or at once when
    /// its queue runs dry with a handle waiting).
    fn wait_for_flushed(&self, t_ns: u64) {
        let sh = &self.shared;
        let behind = || {
            t_ns > sh.durable_ns.load(Ordering::Acquire).saturating_add(sh.max_unflushed_ns.load(Ordering::Relaxed))
                && sh.flushed.load(Ordering::Acquire) < sh.sent.load(Ordering::Acquire)
                && !sh.failed.load(Ordering::Relaxed)
                && !sh.closed.load(Ordering::Acquire)
        };
        if !behind() {
            return;
        }
        sh.waiting_ns.store(t_ns.max(1), Ordering::Release);
        while behind() {
            std::thread::sleep(std::time::Duration::from_micros(50));
        }
        sh.waiting_ns.store(0, Ordering::Release);
    }

    /// Samples dropped so far (channel full).
    pub fn dropped(&self) -> u64 {
        self.shared.dropped_total()
    }

    /// False once the writer has failed (the trial is then unrecorded).
    pub fn is_healthy(&self) -> bool {
        !self.shared.failed.load(Ordering::Relaxed)
    }
}

/// What the writer thread hands back.
struct WriterOutcome {
    error: Option<String>,
    messages: u64,
    per_topic: [u64; Topic::ALL.len()],
    payload_bytes: u64,
    time_range_ns: Option<(u64, u64)>,
}

/// One trial's recording.
pub struct Recorder {
    handle: RecordHandle,
    thread: Option<JoinHandle<WriterOutcome>>,
    path: PathBuf,
}

fn sanitize(s: &str) -> String {
    let t: String = s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
    if t.is_empty() { "trial".into() } else { t }
}

/// The default file stem of a trial: `<scenario>_seed<seed>`.
pub fn default_stem(meta: &TrialMeta) -> String {
    format!("{}_seed{}", sanitize(&meta.scenario), meta.seed)
}

/// Gives the file written under the hidden name `partial` the name `DIR/<stem>_<n>.mcap` with the
/// first free `n` (a hard link, which fails on a taken name, so two processes never share one),
/// then drops the hidden name.
fn claim_trial_name(dir: &Path, stem: &str, partial: &Path) -> Result<PathBuf, RecordError> {
    let stem = sanitize(stem);
    for n in 1..100_000u32 {
        let path = dir.join(format!("{stem}_{n:03}.mcap"));
        match std::fs::hard_link(partial, &path) {
            Ok(()) => {
                let _ = std::fs::remove_file(partial);
                return Ok(path);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(source) => return Err(RecordError::Io { path, source }),
        }
    }
    Err(RecordError::Io { path: dir.to_path_buf(), source: std::io::Error::other("no free trial file name") })
}

impl Recorder {
    /// Starts recording a trial into a new file in `dir` (created if missing), named
    /// `<scenario>_seed<seed>_<n>.mcap`.
    pub fn start(dir: &Path, meta: TrialMeta, opts: RecorderOptions) -> Result<Self, RecordError> {
        let stem = default_stem(&meta);
        Self::start_named(dir, &stem, meta, opts)
    }

    /// Starts recording a trial into a new file `DIR/<stem>_<n>.mcap` (first free `n`; `stem` made
    /// file-name safe: characters other than ASCII letters, digits, `-` and `_` become `_`).
    ///
    /// The file is started under a hidden name (`.<stem>.<pid>.<k>.mcap-partial`) and takes its
    /// name only once its header, schemas and channels are on the OS's side, so a kill at any
    /// moment never leaves an empty or headless `.mcap` (a kill before that leaves the hidden file).
    pub fn start_named(dir: &Path, stem: &str, meta: TrialMeta, opts: RecorderOptions) -> Result<Self, RecordError> {
        static PARTIAL: AtomicU64 = AtomicU64::new(0);
        std::fs::create_dir_all(dir).map_err(|source| RecordError::Io { path: dir.to_path_buf(), source })?;
        let k = PARTIAL.fetch_add(1, Ordering::Relaxed);
        let partial = dir.join(format!(".{}.{}.{k}.mcap-partial", sanitize(stem), std::process::id()));
        let file = OpenOptions::new().write(true).create(true).truncate(true).open(&partial).map_err(|source| RecordError::Io { path: partial.clone(), source })?;
        let mut rec = match Self::start_sink(BufWriter::with_capacity(1 << 20, file), partial.clone(), meta, opts) {
            Ok(rec) => rec,
            Err(e) => {
                let _ = std::fs::remove_file(&partial);
                return Err(e);
            }
        };
        match claim_trial_name(dir, stem, &partial) {
            Ok(path) => {
                rec.path = path;
                Ok(rec)
            }
            Err(e) => {
                let _ = std::fs::remove_file(&partial);
                Err(e)
            }
        }
    }

    /// Starts recording into the file `path` (created or truncated).
    pub fn start_file(path: &Path, meta: TrialMeta, opts: RecorderOptions) -> Result<Self, RecordError> {
        let file = File::create(path).map_err(|source| RecordError::Io { path: path.to_path_buf(), source })?;
        Self::start_sink(BufWriter::with_capacity(1 << 20, file), path.to_path_buf(), meta, opts)
    }

    /// Starts recording into any seekable sink (`label` names it in reports).
    pub fn start_sink<W: Write + Seek + Send + 'static>(sink: W, label: PathBuf, meta: TrialMeta, opts: RecorderOptions) -> Result<Self, RecordError> {
        let (tx, rx) = mpsc::sync_channel(opts.capacity.max(1));
        let shared = Arc::new(Shared::default());
        shared.max_unflushed_ns.store(to_ns(opts.max_unflushed_s).max(1), Ordering::Relaxed);
        let (init_tx, init_rx) = mpsc::channel();
        let thread_shared = shared.clone();
        let thread_opts = opts.clone();
        let thread = std::thread::Builder::new()
            .name("felis-recorder".into())
            .spawn(move || writer_thread(sink, meta, thread_opts, rx, thread_shared, init_tx))
            .map_err(RecordError::Thread)?;
        match init_rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                let _ = thread.join();
                return Err(e);
            }
            Err(_) => {
                let _ = thread.join();
                return Err(RecordError::Thread(std::io::Error::other("the recorder thread stopped while starting")));
            }
        }
        Ok(Self { handle: RecordHandle { tx, shared, overflow: opts.overflow }, thread: Some(thread), path: label })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A handle for other threads.
    pub fn handle(&self) -> RecordHandle {
        self.handle.clone()
    }

    /// Records `sample` at run time `t_s`; see [`RecordHandle::record`].
    pub fn record(&self, t_s: f64, sample: Sample) -> bool {
        self.handle.record(t_s, sample)
    }

    /// False once the writer has failed.
    pub fn is_healthy(&self) -> bool {
        self.handle.is_healthy()
    }

    /// Writes `/trial/metrics` (when given) and the recorder's counts, closes the file, and reports.
    pub fn finish(mut self, metrics: Option<TrialMetrics>) -> RecordingReport {
        self.close(metrics.map(Box::new))
    }

    fn close(&mut self, metrics: Option<Box<TrialMetrics>>) -> RecordingReport {
        let outcome = match self.thread.take() {
            Some(thread) => {
                // A blocking send: the writer drains everything queued before it.
                let _ = self.handle.tx.send(Envelope::Finish(metrics));
                thread.join().unwrap_or_else(|_| WriterOutcome {
                    error: Some("the recorder thread panicked".into()),
                    messages: 0,
                    per_topic: [0; Topic::ALL.len()],
                    payload_bytes: 0,
                    time_range_ns: None,
                })
            }
            None => WriterOutcome { error: Some("already finished".into()), messages: 0, per_topic: [0; Topic::ALL.len()], payload_bytes: 0, time_range_ns: None },
        };
        let status = match outcome.error {
            None => RecordingStatus::Recorded,
            Some(reason) => RecordingStatus::Unrecorded { reason },
        };
        RecordingReport {
            path: self.path.clone(),
            status,
            messages: outcome.messages,
            per_topic: Topic::ALL.iter().map(|t| (t.name().to_string(), outcome.per_topic[t.index()])).filter(|(_, n)| *n > 0).collect(),
            dropped: self.handle.shared.dropped_total(),
            discarded: self.handle.shared.discarded.load(Ordering::Relaxed),
            payload_bytes: outcome.payload_bytes,
            file_bytes: std::fs::metadata(&self.path).map(|m| m.len()).unwrap_or(0),
            time_range_ns: outcome.time_range_ns,
        }
    }
}

impl Drop for Recorder {
    /// A recorder dropped without `finish` (an early return, a panic unwinding) still closes its
    /// file properly.
    fn drop(&mut self) {
        if self.thread.is_some() {
            let r = self.close(None);
            tracing::debug!(path = %r.path.display(), messages = r.messages, "recorder dropped without finish; file closed");
        }
    }
}

/// Nice 10 for the writer thread (Linux; best effort): on a machine with few cores its encoding
/// bursts (a LiDAR cloud is 250 kB) then yield to the control loop's thread.
fn lower_thread_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: plain syscalls on the calling thread's own id; failure only leaves the priority as is.
    unsafe {
        let tid = libc::syscall(libc::SYS_gettid) as libc::id_t;
        if libc::setpriority(libc::PRIO_PROCESS, tid, 10) != 0 {
            tracing::debug!("could not lower the recorder thread's priority");
        }
    }
}

/// An error with its sources ("I/O error ...: No space left on device").
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(c) = src {
        s.push_str(": ");
        s.push_str(&c.to_string());
        src = c.source();
    }
    s
}

fn write_options(opts: &RecorderOptions) -> WriteOptions {
    WriteOptions::new()
        .compression(if opts.compress { Some(Compression::Lz4) } else { None })
        .chunk_size(Some(opts.chunk_size.max(1024)))
        .profile("")
        .library(format!("felis-{}", env!("CARGO_PKG_VERSION")))
}

type Channels = [u16; Topic::ALL.len()];

fn open_writer<W: Write + Seek>(sink: W, meta: &TrialMeta, opts: &RecorderOptions) -> Result<(mcap::Writer<W>, Channels), mcap::McapError> {
    let mut w = write_options(opts).create(sink)?;
    let mut ids = [0u16; Topic::ALL.len()];
    let mut schema_ids: BTreeMap<String, u16> = BTreeMap::new();
    for t in Topic::ALL {
        let s = t.schema();
        let sid = match schema_ids.get(&s.name) {
            Some(id) => *id,
            None => {
                let id = w.add_schema(&s.name, &s.encoding, &s.data)?;
                schema_ids.insert(s.name.clone(), id);
                id
            }
        };
        ids[t.index()] = w.add_channel(sid, t.name(), &s.message_encoding, &t.metadata())?;
    }
    w.write_metadata(&Metadata { name: "felis.trial".into(), metadata: meta.to_metadata() })?;
    // Close the first chunk now: the schemas and channels reach the disk before any message, so a
    // file cut anywhere after this point still lists every channel.
    w.flush()?;
    Ok((w, ids))
}

fn writer_thread<W: Write + Seek>(
    sink: W,
    meta: TrialMeta,
    opts: RecorderOptions,
    rx: Receiver<Envelope>,
    shared: Arc<Shared>,
    init_tx: mpsc::Sender<Result<(), RecordError>>,
) -> WriterOutcome {
    lower_thread_priority();
    let mut out = WriterOutcome { error: None, messages: 0, per_topic: [0; Topic::ALL.len()], payload_bytes: 0, time_range_ns: None };
    let (mut w, ids) = match open_writer(sink, &meta, &opts) {
        Ok(x) => {
            let _ = init_tx.send(Ok(()));
            x
        }
        Err(e) => {
            out.error = Some(e.to_string());
            let _ = init_tx.send(Err(RecordError::Mcap(e)));
            return out;
        }
    };
    let flush_ns = to_ns(opts.flush_every_s).max(1);
    let mut next_flush = flush_ns;
    // Samples taken off the channel; after a flush all of them are on the OS's side.
    let mut received: u64 = 0;
    let flushed = |w: &mut mcap::Writer<W>, out: &WriterOutcome, received: u64| -> Result<(), mcap::McapError> {
        w.flush()?;
        if let Some((_, last)) = out.time_range_ns {
            shared.durable_ns.fetch_max(last, Ordering::AcqRel);
        }
        shared.flushed.store(received, Ordering::Release);
        Ok(())
    };
    let mut seq = [0u32; Topic::ALL.len()];
    let mut encoded: Vec<(Topic, Vec<u8>)> = Vec::new();
    let fail = |out: &mut WriterOutcome, e: &dyn std::error::Error| {
        if out.error.is_none() {
            let reason = format!("write failed: {}", error_chain(e));
            tracing::error!(%reason, "recorder stopped; the trial goes on unrecorded");
            shared.failed.store(true, Ordering::Relaxed);
            if let Ok(mut g) = shared.error.lock() {
                *g = Some(reason.clone());
            }
            out.error = Some(reason);
        }
    };
    let mut write = |w: &mut mcap::Writer<W>, out: &mut WriterOutcome, t_ns: u64, encoded: &mut Vec<(Topic, Vec<u8>)>| -> Result<(), mcap::McapError> {
        for (topic, data) in encoded.drain(..) {
            let i = topic.index();
            let header = MessageHeader { channel_id: ids[i], sequence: seq[i], log_time: t_ns, publish_time: t_ns };
            seq[i] = seq[i].wrapping_add(1);
            w.write_to_known_channel(&header, &data)?;
            out.messages += 1;
            out.per_topic[i] += 1;
            out.payload_bytes += data.len() as u64;
            out.time_range_ns = Some(match out.time_range_ns {
                None => (t_ns, t_ns),
                Some((a, b)) => (a.min(t_ns), b.max(t_ns)),
            });
        }
        Ok(())
    };
    loop {
        // Poll instead of blocking in recv(): a blocked receiver makes every send a futex wake-up
        // (a syscall and often a context switch on the loop's thread); polling keeps a send to a
        // lock and a copy. All handles gone without a Finish: close the file anyway.
        let env = match rx.try_recv() {
            Ok(env) => env,
            Err(TryRecvError::Empty) => {
                // A handle waits on a flush that no chunk boundary in the queue will bring: flush now.
                let waiting = shared.waiting_ns.load(Ordering::Acquire);
                let max_unflushed = shared.max_unflushed_ns.load(Ordering::Relaxed);
                let durable = shared.durable_ns.load(Ordering::Acquire);
                if out.error.is_none() && waiting > durable.saturating_add(max_unflushed) && shared.flushed.load(Ordering::Acquire) < received {
                    if let Err(e) = flushed(&mut w, &out, received) {
                        fail(&mut out, &e);
                    }
                    continue;
                }
                std::thread::sleep(POLL);
                continue;
            }
            Err(TryRecvError::Disconnected) => Envelope::Finish(None),
        };
        match env {
            Envelope::Sample(t_ns, sample) => {
                received += 1;
                if out.error.is_some() {
                    shared.discarded.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
                encode(t_ns, &sample, &mut encoded);
                if let Err(e) = write(&mut w, &mut out, t_ns, &mut encoded) {
                    fail(&mut out, &e);
                    continue;
                }
                if t_ns >= next_flush {
                    if let Err(e) = flushed(&mut w, &out, received) {
                        fail(&mut out, &e);
                    }
                    next_flush = (t_ns / flush_ns + 1) * flush_ns;
                }
            }
            Envelope::Finish(metrics) => {
                if out.error.is_none() {
                    let t_end = out.time_range_ns.map_or(0, |r| r.1);
                    if let Some(m) = metrics {
                        encode(t_end, &Sample::Metrics(m), &mut encoded);
                        if let Err(e) = write(&mut w, &mut out, t_end, &mut encoded) {
                            fail(&mut out, &e);
                        }
                    }
                }
                if out.error.is_none() {
                    let mut counts = BTreeMap::new();
                    counts.insert("overflow".to_string(), format!("{:?}", opts.overflow));
                    counts.insert("capacity".to_string(), opts.capacity.to_string());
                    counts.insert("dropped".to_string(), shared.dropped_total().to_string());
                    for t in Topic::ALL {
                        let d = shared.dropped[t.index()].load(Ordering::Relaxed);
                        if d > 0 {
                            counts.insert(format!("dropped{}", t.name()), d.to_string());
                        }
                    }
                    let r = w.write_metadata(&Metadata { name: "felis.recorder".into(), metadata: counts }).and_then(|_| w.finish().map(|_| ()));
                    match r {
                        Ok(()) => {
                            if let Err(e) = w.into_inner().flush() {
                                fail(&mut out, &e);
                            }
                        }
                        Err(e) => fail(&mut out, &e),
                    }
                }
                break;
            }
        }
    }
    shared.closed.store(true, Ordering::Release);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::samples::{PhaseChange, PolicyVector};
    use std::io::Cursor;
    use std::time::{Duration, Instant};

    fn meta() -> TrialMeta {
        TrialMeta { scenario: "unit".into(), seed: 3, source: "test".into(), command: "test".into(), ..TrialMeta::default() }
    }

    fn phase(i: usize) -> Sample {
        Sample::Mission(PhaseChange { phase: felis_shared::mission::Phase::ALL[i % 9], detail: String::new() })
    }

    /// A sink that shares its bytes with the test.
    #[derive(Clone, Default)]
    struct SharedSink(Arc<Mutex<Cursor<Vec<u8>>>>);

    impl Write for SharedSink {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().write(b)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Seek for SharedSink {
        fn seek(&mut self, p: std::io::SeekFrom) -> std::io::Result<u64> {
            self.0.lock().unwrap().seek(p)
        }
    }

    /// Fails every write once `limit` bytes were taken: a full disk.
    struct FullDisk {
        inner: Cursor<Vec<u8>>,
        limit: usize,
    }

    impl Write for FullDisk {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            if self.inner.get_ref().len() + b.len() > self.limit {
                return Err(std::io::Error::new(std::io::ErrorKind::StorageFull, "No space left on device"));
            }
            self.inner.write(b)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Seek for FullDisk {
        fn seek(&mut self, p: std::io::SeekFrom) -> std::io::Result<u64> {
            self.inner.seek(p)
        }
    }

    /// Blocks every write while its gate is closed: a stalled disk.
    #[derive(Clone, Default)]
    struct GatedDisk {
        bytes: Arc<Mutex<Cursor<Vec<u8>>>>,
        closed: Arc<(Mutex<bool>, std::sync::Condvar)>,
    }

    impl GatedDisk {
        fn set_closed(&self, closed: bool) {
            *self.closed.0.lock().unwrap() = closed;
            self.closed.1.notify_all();
        }
    }

    impl Write for GatedDisk {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            let mut closed = self.closed.0.lock().unwrap();
            while *closed {
                closed = self.closed.1.wait(closed).unwrap();
            }
            self.bytes.lock().unwrap().write(b)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Seek for GatedDisk {
        fn seek(&mut self, p: std::io::SeekFrom) -> std::io::Result<u64> {
            self.bytes.lock().unwrap().seek(p)
        }
    }

    /// Takes 10 ms per write: a disk far slower than the run.
    struct SlowDisk(SharedSink);

    impl Write for SlowDisk {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            std::thread::sleep(Duration::from_millis(10));
            self.0.write(b)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Seek for SlowDisk {
        fn seek(&mut self, p: std::io::SeekFrom) -> std::io::Result<u64> {
            self.0.seek(p)
        }
    }

    #[test]
    fn a_blocking_run_never_gets_more_than_max_unflushed_ahead_of_a_slow_disk() {
        let sink = SharedSink::default();
        let opts = RecorderOptions::blocking();
        let rec = Recorder::start_sink(SlowDisk(sink.clone()), "slow".into(), meta(), opts.clone()).unwrap();
        let h = rec.handle();
        let mut worst_s: f64 = 0.0;
        for i in 0..2000 {
            let t_s = i as f64 * 0.005;
            assert!(h.record(t_s, Sample::Action(PolicyVector { policy: "loco".into(), values: vec![i as f32; 48] })));
            // What a kill now would lose: recorded time queued or in the open chunk.
            let durable_s = h.shared.durable_ns.load(Ordering::Acquire) as f64 * 1e-9;
            worst_s = worst_s.max(t_s - durable_s);
        }
        assert!(worst_s <= opts.max_unflushed_s + 0.005, "ran {worst_s:.3} s ahead of the disk");
        assert!(worst_s > opts.flush_every_s, "the disk was slow enough to hold the run back: {worst_s:.3} s");
        let r = rec.finish(None);
        assert!(r.is_recorded() && r.messages == 2000, "{r:?}");
    }

    #[test]
    fn records_and_reports_counts() {
        let sink = SharedSink::default();
        let rec = Recorder::start_sink(sink.clone(), "mem".into(), meta(), RecorderOptions::blocking()).unwrap();
        for i in 0..100 {
            assert!(rec.record(i as f64 * 0.01, phase(i)));
        }
        assert!(rec.record(1.0, Sample::Action(PolicyVector { policy: "loco".into(), values: vec![0.5; 12] })));
        let r = rec.finish(Some(TrialMetrics { scenario: "unit".into(), seed: 3, ..TrialMetrics::default() }));
        assert!(r.is_recorded(), "{r:?}");
        assert_eq!(r.messages, 102);
        assert_eq!(r.per_topic["/mission/phase"], 100);
        assert_eq!(r.per_topic["/trial/metrics"], 1);
        assert_eq!(r.time_range_ns, Some((0, 1_000_000_000)));
        let bytes = sink.0.lock().unwrap().get_ref().clone();
        let n = mcap::MessageStream::new(&bytes).unwrap().collect::<Result<Vec<_>, _>>().unwrap().len();
        assert_eq!(n, 102);
    }

    #[test]
    fn a_full_disk_is_reported_and_recording_stops() {
        let sink = FullDisk { inner: Cursor::new(Vec::new()), limit: 64 << 10 };
        let opts = RecorderOptions { flush_every_s: 0.01, ..RecorderOptions::blocking() };
        let rec = Recorder::start_sink(sink, "full".into(), meta(), opts).unwrap();
        let handle = rec.handle();
        let mut refused = 0;
        for i in 0..20_000 {
            if !handle.record(i as f64 * 0.005, Sample::Action(PolicyVector { policy: "loco".into(), values: vec![i as f32; 48] })) {
                refused += 1;
            }
        }
        let r = rec.finish(None);
        match &r.status {
            RecordingStatus::Unrecorded { reason } => assert!(reason.contains("No space left"), "{reason}"),
            s => panic!("expected unrecorded, got {s:?}"),
        }
        assert!(refused > 0 || r.discarded > 0);
        assert!(!handle.is_healthy());
    }

    #[test]
    fn an_unwritable_folder_fails_start_with_the_path() {
        let dir = std::env::temp_dir().join(format!("felis-rec-unwritable-{}", std::process::id()));
        std::fs::write(&dir, b"a file, not a folder").unwrap();
        let err = Recorder::start(&dir.join("sub"), meta(), RecorderOptions::default()).err().expect("cannot create a folder under a file");
        assert!(err.to_string().contains("felis-rec-unwritable"), "{err}");
        std::fs::remove_file(&dir).unwrap();
    }

    #[test]
    fn a_full_channel_drops_and_never_blocks() {
        let disk = GatedDisk::default();
        let opts = RecorderOptions { capacity: 4, overflow: Overflow::Drop, flush_every_s: 0.001, ..RecorderOptions::default() };
        let rec = Recorder::start_sink(disk.clone(), "stalled".into(), meta(), opts).unwrap();
        disk.set_closed(true);
        let mut worst = Duration::ZERO;
        let mut queued = 0u64;
        for i in 0..2000 {
            let t = Instant::now();
            queued += u64::from(rec.record(i as f64 * 0.005, phase(i)));
            worst = worst.max(t.elapsed());
        }
        // A blocking send would hang here for good; a dropping one returns at once.
        assert!(worst < Duration::from_secs(1), "a record() call waited {worst:?} on a stalled disk");
        let dropped = rec.handle().dropped();
        disk.set_closed(false);
        let r = rec.finish(None);
        assert!(r.is_recorded(), "{r:?}");
        assert!(queued <= 6 && dropped >= 1994, "queued {queued}, dropped {dropped}");
        assert_eq!(r.dropped, dropped);
        assert_eq!(r.messages, queued);
        assert_eq!(r.messages + dropped, 2000);
    }

    #[test]
    fn trial_files_get_fresh_names() {
        let dir = std::env::temp_dir().join(format!("felis-rec-names-{}", std::process::id()));
        let a = Recorder::start(&dir, meta(), RecorderOptions::default()).unwrap();
        let b = Recorder::start(&dir, meta(), RecorderOptions::default()).unwrap();
        assert_ne!(a.path(), b.path());
        assert!(a.path().file_name().unwrap().to_str().unwrap().starts_with("unit_seed3_"));
        let c = Recorder::start_named(&dir, "trials/all seed 3", meta(), RecorderOptions::default()).unwrap();
        assert_eq!(c.path().file_name().unwrap().to_str().unwrap(), "trials_all_seed_3_001.mcap");
        drop(a);
        drop(b);
        drop(c);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
