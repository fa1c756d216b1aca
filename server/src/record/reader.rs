//! Reading a recording back (`felis replay`): a linear scan with the `mcap` crate that survives bad
//! files — empty, not MCAP, cut short (read up to the last whole record), foreign (channels listed,
//! nothing decoded), a missing channel, an unknown schema version — with warnings, never a panic;
//! typed decoding of our topics; and a replay clock ([`Player`]: play, pause, seek, speed) for a
//! console to drive.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::Path;

use foxglove::messages as fg;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::records::Record;
use prost::Message as _;

use super::topics::{SCHEMA_VERSION, SCHEMA_VERSION_KEY, Topic};

/// Why a file cannot be read at all.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file cannot be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// Zero bytes.
    #[error("{0}: the file is empty (0 bytes): not a recording")]
    Empty(String),
    /// Does not start with the MCAP magic.
    #[error("{0}: not an MCAP file (no MCAP magic at the start)")]
    NotMcap(String),
    /// Shorter than the MCAP header.
    #[error("{0}: truncated inside the MCAP header ({1} bytes): nothing to read")]
    TooShort(String, usize),
}

const MAGIC: &[u8] = mcap::MAGIC;

/// Every record of a file in order, chunks unpacked, with record lengths bounded by the file size
/// (at least 64 MiB for records inside compressed chunks).
struct Records<'a> {
    buf: &'a [u8],
    reader: LinearReader,
}

impl<'a> Records<'a> {
    fn new(buf: &'a [u8]) -> Self {
        let options = LinearReaderOptions::default()
            .with_skip_end_magic(true)
            .with_emit_chunks(false)
            .with_record_length_limit(buf.len().max(64 << 20));
        Self { buf, reader: LinearReader::new_with_options(options) }
    }
}

impl Iterator for Records<'_> {
    type Item = Result<Record<'static>, mcap::McapError>;

    fn next(&mut self) -> Option<Self::Item> {
        while let Some(event) = self.reader.next_event() {
            match event {
                Ok(LinearReadEvent::ReadRequest(need)) => {
                    let len = need.min(self.buf.len());
                    self.reader.insert(len).copy_from_slice(&self.buf[..len]);
                    self.reader.notify_read(len);
                    self.buf = &self.buf[len..];
                }
                Ok(LinearReadEvent::Record { data, opcode }) => return Some(mcap::parse_record(opcode, data).map(|r| r.into_owned())),
                Err(e) => return Some(Err(e)),
            }
        }
        None
    }
}

/// One message as stored.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedMessage {
    /// Our topic, when the channel is one of ours with the expected schema and version.
    pub topic: Option<Topic>,
    /// Channel id.
    pub channel_id: u16,
    /// Channel topic name.
    pub topic_name: String,
    /// Sequence number.
    pub sequence: u32,
    /// Log time, ns.
    pub log_time_ns: u64,
    /// Payload.
    pub data: Vec<u8>,
}

/// A decoded message.
#[derive(Debug, Clone, PartialEq)]
pub enum Decoded {
    /// `foxglove.FrameTransforms`.
    Frames(fg::FrameTransforms),
    /// `foxglove.PoseInFrame`.
    Pose(fg::PoseInFrame),
    /// `foxglove.PointCloud`.
    Cloud(fg::PointCloud),
    /// `foxglove.SceneUpdate`.
    Scene(fg::SceneUpdate),
    /// One of our JSON messages (deserialise into the `samples` struct to type it).
    Json(serde_json::Value),
}

impl Decoded {
    /// A compact JSON view (clouds as point counts, scenes as entity ids).
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let v3 = |v: &Option<fg::Vector3>| v.map(|v| json!([v.x, v.y, v.z]));
        let q = |q: &Option<fg::Quaternion>| q.map(|q| json!([q.w, q.x, q.y, q.z]));
        match self {
            Decoded::Frames(f) => json!(f
                .transforms
                .iter()
                .map(|t| json!({"parent": t.parent_frame_id, "child": t.child_frame_id, "translation": v3(&t.translation), "rotation_wxyz": q(&t.rotation)}))
                .collect::<Vec<_>>()),
            Decoded::Pose(p) => json!({"frame": p.frame_id, "position": p.pose.as_ref().map(|x| v3(&x.position)), "orientation_wxyz": p.pose.as_ref().map(|x| q(&x.orientation))}),
            Decoded::Cloud(c) => json!({
                "frame": c.frame_id,
                "points": if c.point_stride > 0 { c.data.len() / c.point_stride as usize } else { 0 },
                "fields": c.fields.iter().map(|f| f.name.clone()).collect::<Vec<_>>(),
            }),
            Decoded::Scene(s) => json!({"deletions": s.deletions.len(), "entities": s.entities.iter().map(|e| e.id.clone()).collect::<Vec<_>>()}),
            Decoded::Json(v) => v.clone(),
        }
    }
}

/// Decodes a payload of `topic`.
pub fn decode(topic: Topic, data: &[u8]) -> Result<Decoded, DecodeError> {
    Ok(match topic.schema_name() {
        "foxglove.FrameTransforms" => Decoded::Frames(fg::FrameTransforms::decode(data)?),
        "foxglove.PoseInFrame" => Decoded::Pose(fg::PoseInFrame::decode(data)?),
        "foxglove.PointCloud" => {
            let c = fg::PointCloud::decode(data)?;
            if c.point_stride == 0 || c.data.len() % c.point_stride as usize != 0 {
                return Err(DecodeError::CloudStride { bytes: c.data.len(), stride: c.point_stride });
            }
            Decoded::Cloud(c)
        }
        "foxglove.SceneUpdate" => Decoded::Scene(fg::SceneUpdate::decode(data)?),
        _ => Decoded::Json(serde_json::from_slice(data)?),
    })
}

/// Why a message does not decode as its topic's schema.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    /// Not the Foxglove protobuf message of the topic.
    #[error("{0}")]
    Protobuf(#[from] prost::DecodeError),
    /// A point cloud whose data is not a whole number of points.
    #[error("point cloud of {bytes} bytes does not divide into points of stride {stride}")]
    CloudStride {
        /// Data bytes.
        bytes: usize,
        /// Bytes per point.
        stride: u32,
    },
    /// Not JSON (the topics of Felis' own JSON schemas).
    #[error("{0}")]
    Json(#[from] serde_json::Error),
}

/// What the summary says about one channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelInfo {
    /// Channel id.
    pub id: u16,
    /// Topic name.
    pub topic: String,
    /// Schema name ("" without a schema).
    pub schema: String,
    /// Schema encoding.
    pub schema_encoding: String,
    /// Message encoding.
    pub message_encoding: String,
    /// `felis.schema_version`, when present.
    pub schema_version: Option<String>,
    /// Decoded as one of our topics.
    pub decoded: bool,
    /// Messages read.
    pub messages: u64,
    /// Payload bytes.
    pub bytes: u64,
    /// First and last log time, ns.
    pub time_range_ns: Option<(u64, u64)>,
    /// Messages that failed to decode.
    pub decode_errors: u64,
    /// Messages whose log time went back.
    pub time_reversals: u64,
}

/// What a scan found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RecordingSummary {
    /// The file.
    pub file: String,
    /// Its size, bytes.
    pub file_bytes: usize,
    /// The file ended with a footer and the end magic (closed properly).
    pub complete: bool,
    /// Written by Felis (has our `felis.trial` metadata or our channels).
    pub felis: bool,
    /// Header library string.
    pub library: String,
    /// Channels, by id.
    pub channels: Vec<ChannelInfo>,
    /// Messages read.
    pub messages: u64,
    /// First and last log time over all messages, ns.
    pub time_range_ns: Option<(u64, u64)>,
    /// Metadata records (name → map).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Everything odd, in words.
    pub warnings: Vec<String>,
}

impl RecordingSummary {
    /// The channel of `topic`, if present.
    pub fn channel(&self, topic: &str) -> Option<&ChannelInfo> {
        self.channels.iter().find(|c| c.topic == topic)
    }

    /// Messages on `topic` (0 when absent).
    pub fn count(&self, topic: &str) -> u64 {
        self.channel(topic).map_or(0, |c| c.messages)
    }
}

/// A scan's summary and, when asked, its messages in file order.
#[derive(Debug, Clone)]
pub struct Scan {
    /// The summary.
    pub summary: RecordingSummary,
    /// The messages (empty unless kept).
    pub messages: Vec<RecordedMessage>,
}

/// A recording in memory.
#[derive(Debug, Clone)]
pub struct Recording {
    label: String,
    bytes: Vec<u8>,
}

struct ChannelState {
    info: ChannelInfo,
    topic: Option<Topic>,
}

impl Recording {
    /// Reads the file.
    pub fn open(path: &Path) -> Result<Self, ReadError> {
        let bytes = std::fs::read(path).map_err(|source| ReadError::Io { path: path.display().to_string(), source })?;
        Self::from_bytes(bytes, &path.display().to_string())
    }

    /// Takes the bytes of a file (`label` names it in messages).
    pub fn from_bytes(bytes: Vec<u8>, label: &str) -> Result<Self, ReadError> {
        if bytes.is_empty() {
            return Err(ReadError::Empty(label.into()));
        }
        let n = bytes.len().min(MAGIC.len());
        if bytes[..n] != MAGIC[..n] {
            return Err(ReadError::NotMcap(label.into()));
        }
        if bytes.len() <= MAGIC.len() {
            return Err(ReadError::TooShort(label.into(), bytes.len()));
        }
        Ok(Self { label: label.into(), bytes })
    }

    /// The raw bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// Scans the whole file, decoding every message of ours to check it; keeps the messages when
    /// `keep_messages`.
    pub fn scan(&self, keep_messages: bool) -> Scan {
        let mut summary = RecordingSummary {
            file: self.label.clone(),
            file_bytes: self.bytes.len(),
            complete: false,
            felis: false,
            library: String::new(),
            channels: Vec::new(),
            messages: 0,
            time_range_ns: None,
            metadata: BTreeMap::new(),
            warnings: Vec::new(),
        };
        let mut schemas: BTreeMap<u16, (String, String)> = BTreeMap::new();
        let mut channels: BTreeMap<u16, ChannelState> = BTreeMap::new();
        let mut messages = Vec::new();
        let mut unknown_channel_msgs = 0u64;
        let mut saw_footer = false;

        let mut handle = |rec: Record<'_>, summary: &mut RecordingSummary, schemas: &mut BTreeMap<u16, (String, String)>, channels: &mut BTreeMap<u16, ChannelState>| {
            match rec {
                Record::Header(h) => summary.library = h.library,
                Record::Footer(_) => saw_footer = true,
                Record::Schema { header, .. } => {
                    schemas.insert(header.id, (header.name, header.encoding));
                }
                Record::Channel(c) => {
                    let (schema, schema_encoding) = schemas.get(&c.schema_id).cloned().unwrap_or_default();
                    let version = c.metadata.get(SCHEMA_VERSION_KEY).cloned();
                    let topic = Topic::from_name(&c.topic).filter(|t| {
                        t.schema_name() == schema && (t.is_foxglove() || version.as_deref() == Some(SCHEMA_VERSION.to_string().as_str()))
                    });
                    channels.entry(c.id).or_insert(ChannelState {
                        info: ChannelInfo {
                            id: c.id,
                            topic: c.topic,
                            schema,
                            schema_encoding,
                            message_encoding: c.message_encoding,
                            schema_version: version,
                            decoded: topic.is_some(),
                            messages: 0,
                            bytes: 0,
                            time_range_ns: None,
                            decode_errors: 0,
                            time_reversals: 0,
                        },
                        topic,
                    });
                }
                Record::Message { header, data } => {
                    let Some(ch) = channels.get_mut(&header.channel_id) else {
                        unknown_channel_msgs += 1;
                        return;
                    };
                    let info = &mut ch.info;
                    let t = header.log_time;
                    info.messages += 1;
                    info.bytes += data.len() as u64;
                    info.time_range_ns = Some(match info.time_range_ns {
                        None => (t, t),
                        Some((a, b)) => {
                            if t < b {
                                info.time_reversals += 1;
                            }
                            (a.min(t), b.max(t))
                        }
                    });
                    if let Some(topic) = ch.topic
                        && decode(topic, &data).is_err()
                    {
                        info.decode_errors += 1;
                    }
                    summary.messages += 1;
                    summary.time_range_ns = Some(match summary.time_range_ns {
                        None => (t, t),
                        Some((a, b)) => (a.min(t), b.max(t)),
                    });
                    if keep_messages {
                        messages.push(RecordedMessage {
                            topic: ch.topic,
                            channel_id: header.channel_id,
                            topic_name: info.topic.clone(),
                            sequence: header.sequence,
                            log_time_ns: t,
                            data: data.into_owned(),
                        });
                    }
                }
                Record::Metadata(m) => {
                    summary.metadata.insert(m.name, m.metadata);
                }
                _ => {}
            }
        };

        // Chunks are unpacked as they stream, so a file cut inside a chunk still gives every
        // message before the cut (as the mcap crate's own MessageStream does). Record lengths are
        // bounded, so garbage lengths are errors, not overflows; a panic inside the mcap crate on
        // some other corruption is caught and becomes a warning.
        let read = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            for rec in Records::new(&self.bytes) {
                match rec {
                    Err(e) => return Some(e.to_string()),
                    Ok(r) => handle(r, &mut summary, &mut schemas, &mut channels),
                }
            }
            None
        }));
        let error = match read {
            Ok(e) => e,
            Err(_) => Some("the MCAP reader failed on corrupt data".into()),
        };
        summary.complete = saw_footer && error.is_none() && self.bytes.ends_with(MAGIC);
        summary.channels = channels.into_values().map(|c| c.info).collect();
        summary.felis = summary.metadata.contains_key("felis.trial") || summary.channels.iter().any(|c| c.decoded);

        let w = &mut summary.warnings;
        if !summary.complete {
            let why = error.as_deref().unwrap_or("no footer");
            w.push(format!(
                "the file was not closed properly ({why}): read {} messages up to the last whole record (crash, kill, or a cut copy)",
                summary.messages
            ));
        }
        if unknown_channel_msgs > 0 {
            w.push(format!("{unknown_channel_msgs} messages on undeclared channels were skipped"));
        }
        if !summary.felis {
            w.push("not a Felis recording (no felis.trial metadata, no channel of ours): channels are listed, nothing is decoded".into());
        } else {
            for t in Topic::ALL {
                if !summary.channels.iter().any(|c| c.topic == t.name()) {
                    w.push(format!("missing channel {} ({}): nothing of it can be shown", t.name(), t.schema_name()));
                }
            }
        }
        for c in &summary.channels {
            match Topic::from_name(&c.topic) {
                None if summary.felis => w.push(format!("unknown channel {} (schema `{}`): kept, not decoded", c.topic, c.schema)),
                None => {}
                Some(t) if t.schema_name() != c.schema => {
                    w.push(format!("channel {} has schema `{}`, expected `{}`: not decoded", c.topic, c.schema, t.schema_name()))
                }
                Some(t) if !t.is_foxglove() && c.schema_version.as_deref() != Some(SCHEMA_VERSION.to_string().as_str()) => w.push(format!(
                    "channel {} has schema version {}, this build reads version {SCHEMA_VERSION}: not decoded",
                    c.topic,
                    c.schema_version.as_deref().unwrap_or("(none)")
                )),
                Some(_) => {}
            }
            if c.decode_errors > 0 {
                w.push(format!("channel {}: {} of {} messages do not decode", c.topic, c.decode_errors, c.messages));
            }
            if c.time_reversals > 0 {
                w.push(format!("channel {}: log time goes back {} times", c.topic, c.time_reversals));
            }
        }
        Scan { summary, messages }
    }

    /// The summary alone.
    pub fn summary(&self) -> RecordingSummary {
        self.scan(false).summary
    }

    /// Every message, in file order.
    pub fn messages(&self) -> Vec<RecordedMessage> {
        self.scan(true).messages
    }
}

/// Formats a ns time as seconds.
pub fn secs(t_ns: u64) -> f64 {
    t_ns as f64 * 1e-9
}

/// The summary as text (what `felis replay --summary` prints).
pub fn format_summary(s: &RecordingSummary) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: {} bytes, {} ({}), {} messages",
        s.file,
        s.file_bytes,
        if s.complete { "complete" } else { "INCOMPLETE" },
        if s.felis { "Felis recording" } else { "foreign MCAP" },
        s.messages
    );
    if let Some((a, b)) = s.time_range_ns {
        let _ = writeln!(o, "time {:.3} s → {:.3} s ({:.3} s)", secs(a), secs(b), secs(b - a));
    }
    if let Some(t) = s.metadata.get("felis.trial") {
        let kv: Vec<String> = t.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let _ = writeln!(o, "trial: {}", kv.join(" "));
    }
    let _ = writeln!(o, "{:<32} {:<26} {:>8} {:>10} {:>9}", "topic", "schema", "messages", "bytes", "rate Hz");
    for c in &s.channels {
        let rate = match c.time_range_ns {
            Some((a, b)) if b > a && c.messages > 1 => format!("{:.1}", (c.messages - 1) as f64 / secs(b - a)),
            _ => "—".into(),
        };
        let _ = writeln!(o, "{:<32} {:<26} {:>8} {:>10} {:>9}", c.topic, c.schema, c.messages, c.bytes, rate);
    }
    for w in &s.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}

/// A replay clock over a recording's messages: the playhead moves with wall time × speed while
/// playing; [`Player::advance`] hands back the messages it passed, in time order.
#[derive(Debug, Clone)]
pub struct Player {
    order: Vec<usize>,
    times: Vec<u64>,
    cursor: usize,
    position_ns: u64,
    start_ns: u64,
    end_ns: u64,
    speed: f64,
    playing: bool,
}

impl Player {
    /// A paused player at the first message.
    pub fn new(messages: &[RecordedMessage]) -> Self {
        let mut order: Vec<usize> = (0..messages.len()).collect();
        order.sort_by_key(|&i| messages[i].log_time_ns);
        let times: Vec<u64> = order.iter().map(|&i| messages[i].log_time_ns).collect();
        let start_ns = times.first().copied().unwrap_or(0);
        let end_ns = times.last().copied().unwrap_or(0);
        Self { order, times, cursor: 0, position_ns: start_ns, start_ns, end_ns, speed: 1.0, playing: false }
    }

    /// Starts or resumes.
    pub fn play(&mut self) {
        self.playing = true;
    }

    /// Pauses.
    pub fn pause(&mut self) {
        self.playing = false;
    }

    /// Playing?
    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// Sets the speed (× real time; non-finite or ≤ 0 is refused and keeps the old one).
    pub fn set_speed(&mut self, speed: f64) -> bool {
        if speed.is_finite() && speed > 0.0 {
            self.speed = speed;
            true
        } else {
            false
        }
    }

    /// Moves the playhead to `t_ns` (clamped to the recording); the next `advance` starts there.
    pub fn seek(&mut self, t_ns: u64) {
        self.position_ns = t_ns.clamp(self.start_ns, self.end_ns);
        self.cursor = self.times.partition_point(|&t| t < self.position_ns);
    }

    /// Playhead, ns.
    pub fn position_ns(&self) -> u64 {
        self.position_ns
    }

    /// First and last message time, ns.
    pub fn range_ns(&self) -> (u64, u64) {
        (self.start_ns, self.end_ns)
    }

    /// True once every message was handed out.
    pub fn at_end(&self) -> bool {
        self.cursor >= self.order.len()
    }

    /// Moves the playhead by `wall_dt_s` × speed (when playing) and returns the indices (into the
    /// message slice given to `new`) of the messages up to it, in time order.
    pub fn advance(&mut self, wall_dt_s: f64) -> Cow<'_, [usize]> {
        if self.playing && wall_dt_s.is_finite() && wall_dt_s > 0.0 {
            let step = (wall_dt_s * self.speed * 1e9).round() as u64;
            self.position_ns = self.position_ns.saturating_add(step).min(self.end_ns);
        }
        let from = self.cursor;
        let to = self.times.partition_point(|&t| t <= self.position_ns).max(from);
        self.cursor = to;
        if self.at_end() {
            self.playing = false;
        }
        Cow::Borrowed(&self.order[from..to])
    }
}

/// The packed fields of a recorded Foxglove point cloud, per point: position, cluster (−1 without
/// that field) and hit/label byte (255 without). A stride or offset that does not fit gives no points.
pub fn cloud_points(c: &fg::PointCloud) -> Vec<([f32; 3], i32, u8)> {
    use fg::packed_element_field::NumericType;
    let stride = c.point_stride as usize;
    let field = |name: &str, ty: NumericType| c.fields.iter().find(|f| f.name == name && f.r#type == ty as i32).map(|f| f.offset as usize);
    let (Some(x), Some(y), Some(z)) = (field("x", NumericType::Float32), field("y", NumericType::Float32), field("z", NumericType::Float32)) else {
        return Vec::new();
    };
    let hit = field("hit", NumericType::Uint8).or(field("label", NumericType::Uint8));
    let cluster = field("cluster", NumericType::Int32);
    if stride == 0 || [x, y, z].iter().any(|&o| o + 4 > stride) || hit.is_some_and(|o| o >= stride) || cluster.is_some_and(|o| o + 4 > stride) {
        return Vec::new();
    }
    let f32_at = |b: &[u8], o: usize| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
    c.data
        .chunks_exact(stride)
        .map(|b| {
            let c = cluster.map_or(-1, |o| i32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]));
            ([f32_at(b, x), f32_at(b, y), f32_at(b, z)], c, hit.map_or(255, |o| b[o]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(t: u64) -> RecordedMessage {
        RecordedMessage { topic: None, channel_id: 1, topic_name: "/x".into(), sequence: 0, log_time_ns: t, data: vec![] }
    }

    #[test]
    fn bad_bytes_are_clear_errors() {
        assert!(matches!(Recording::from_bytes(vec![], "e"), Err(ReadError::Empty(_))));
        assert!(matches!(Recording::from_bytes(b"PCD v0.7".to_vec(), "p"), Err(ReadError::NotMcap(_))));
        assert!(matches!(Recording::from_bytes(MAGIC[..5].to_vec(), "t"), Err(ReadError::TooShort(_, 5))));
        // Just the magic and garbage: opens, scans to a warning.
        let mut b = MAGIC.to_vec();
        b.extend_from_slice(&[0xff; 40]);
        let s = Recording::from_bytes(b, "g").unwrap().summary();
        assert!(!s.complete && s.messages == 0 && !s.warnings.is_empty());
    }

    #[test]
    fn player_plays_pauses_seeks_and_speeds_up() {
        let msgs: Vec<RecordedMessage> = [0u64, 500_000_000, 1_000_000_000, 1_500_000_000, 2_000_000_000].into_iter().map(msg).collect();
        let mut p = Player::new(&msgs);
        assert_eq!(p.advance(0.0).len(), 1, "the first message is due at once");
        assert_eq!(p.advance(1.0).len(), 0, "paused: nothing moves");
        p.play();
        assert_eq!(p.advance(0.6).to_vec(), vec![1]);
        assert!(p.set_speed(2.0) && !p.set_speed(0.0) && !p.set_speed(f64::NAN));
        assert_eq!(p.advance(0.5).to_vec(), vec![2, 3]);
        p.seek(400_000_000);
        assert_eq!(p.advance(0.0).to_vec(), Vec::<usize>::new());
        assert_eq!(p.advance(0.1).to_vec(), vec![1]);
        p.seek(u64::MAX);
        assert_eq!(p.advance(0.0).to_vec(), vec![4]);
        assert!(p.at_end() && !p.is_playing());
    }
}
