//! Recorder end to end (issue 9): a short `felis sim --record` stand run read back with the `mcap`
//! crate — every channel present, counts matching the documented rates, schemas named as Foxglove
//! expects, timestamps monotonic; a file cut at random bytes still opens up to the cut; the same
//! seed recorded twice gives the same messages (determinism, as copper-rs tests it: record A
//! equals record B); bad files (empty, foreign, missing channel, unknown schema version) give a
//! clear error or a warning, never a panic.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use felis_server::cli::record::{RecordSummary, SimRecording};
use felis_server::cli::sim::stand_observed;
use felis_server::record::reader::{ReadError, RecordedMessage, Recording};
use felis_server::record::{RecorderOptions, Topic};
use rand::{Rng, SeedableRng};

const SECONDS: f64 = 2.0;
const SEED: u64 = 5;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("felis-record-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn record(dir: &Path) -> RecordSummary {
    let mut rec = SimRecording::start(dir, "default", SEED, RecorderOptions::blocking());
    let report = stand_observed("default", SEED, SECONDS, Some(&mut rec)).expect("stand run");
    assert!(report.finite);
    rec.finish()
}

/// The run recorded twice (same seed), shared by the tests.
fn recordings() -> &'static (RecordSummary, RecordSummary, PathBuf) {
    static R: OnceLock<(RecordSummary, RecordSummary, PathBuf)> = OnceLock::new();
    R.get_or_init(|| {
        let dir = temp_dir("runs");
        let a = record(&dir);
        let b = record(&dir);
        (a, b, dir)
    })
}

fn bytes_of(s: &RecordSummary) -> Vec<u8> {
    std::fs::read(s.file.as_ref().expect("recorded")).unwrap()
}

#[test]
fn a_short_run_reads_back_with_every_channel_at_its_rate() {
    let (a, _, dir) = recordings();
    assert!(a.recorded, "{:?}", a.unrecorded_reason);
    let bytes = bytes_of(a);

    // The mcap crate's own summary: channels and schemas as Foxglove expects them.
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a closed file has a summary");
    let by_topic: BTreeMap<String, _> = summary.channels.values().map(|c| (c.topic.clone(), c.clone())).collect();
    for t in Topic::ALL {
        let c = by_topic.get(t.name()).unwrap_or_else(|| panic!("channel {} missing", t.name()));
        let schema = c.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.name, t.schema_name(), "{}", t.name());
    }
    for (topic, name) in [
        ("/lidar/points", "foxglove.PointCloud"),
        ("/perception/points", "foxglove.PointCloud"),
        ("/perception/scene", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/odom/truth", "foxglove.PoseInFrame"),
    ] {
        let s = by_topic[topic].schema.as_ref().unwrap();
        assert_eq!((s.name.as_str(), s.encoding.as_str(), by_topic[topic].message_encoding.as_str()), (name, "protobuf", "protobuf"));
    }

    // Every message, in file order, with the mcap crate's stream: counts and monotonic times.
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut last: BTreeMap<String, u64> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.expect("a closed file reads without error");
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        let prev = last.insert(m.channel.topic.clone(), m.log_time).unwrap_or(0);
        assert!(m.log_time >= prev, "{}: time went back {} → {}", m.channel.topic, prev, m.log_time);
    }
    let ticks = (SECONDS / 0.005).round() as u64;
    let n = |t: &str| counts.get(t).copied().unwrap_or(0);
    for t in ["/joint_states", "/foot_forces", "/odom/truth", "/odom/truth/twist"] {
        assert_eq!(n(t), ticks, "{t} at 200 Hz");
    }
    assert_eq!(n("/tf"), ticks / 4, "/tf at 50 Hz");
    assert_eq!(n("/lidar/points"), (SECONDS * 10.0).round() as u64, "LiDAR at 10 Hz");
    assert_eq!(n("/control/state"), 2, "the fixed mode once, then a 1 Hz heartbeat");
    for t in ["/perception/points", "/perception/scene", "/affordance/object", "/affordance/target_base_pose", "/affordance/target_foot_poses", "/trial/metrics"] {
        assert_eq!(n(t), 1, "{t} once");
    }
    for t in ["/odom/estimate", "/mission/phase", "/policy/observation", "/policy/action"] {
        assert_eq!(n(t), 0, "{t} is not produced by a stand run");
    }

    // Our reader agrees, decodes everything and warns about nothing.
    let s = Recording::from_bytes(bytes.clone(), "a").unwrap().summary();
    assert!(s.complete && s.felis, "{:?}", s.warnings);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.messages, counts.values().sum::<u64>());
    assert!(s.channels.iter().all(|c| c.decoded && c.decode_errors == 0));

    // The scene has the target box, the goal, the contacts and the spline.
    let scene = Recording::from_bytes(bytes, "a").unwrap().messages().into_iter().find(|m| m.topic_name == "/perception/scene").unwrap();
    let felis_server::record::reader::Decoded::Scene(scene) = felis_server::record::reader::decode(Topic::PerceptionScene, &scene.data).unwrap() else {
        panic!("not a scene")
    };
    let ids: Vec<&str> = scene.entities.iter().map(|e| e.id.as_str()).collect();
    for id in ["goal", "push_heading", "contacts", "spline"] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }
    assert!(ids.iter().any(|i| i.starts_with("cluster/")));

    // The index row: the file, the seed, measured figures, and empty fields the run does not make.
    let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(col("file"), a.file.as_ref().unwrap().file_name().unwrap().to_str().unwrap());
    assert_eq!((col("recorded"), col("seed"), col("scenario")), ("true", "5", "default"));
    assert!(!col("object_points").is_empty() && !col("target_base_x_m").is_empty() && !col("max_force_n").is_empty());
    assert_eq!((col("achieved_base_x_m"), col("waypoint_errors_m"), col("efficiency")), ("", "", ""));
}

#[test]
fn the_same_seed_records_the_same_messages() {
    let (a, b, _) = recordings();
    let key = |m: &RecordedMessage| (m.topic_name.clone(), m.sequence, m.log_time_ns, m.data.clone());
    let ma: Vec<_> = Recording::from_bytes(bytes_of(a), "a").unwrap().messages().iter().map(key).collect();
    let mb: Vec<_> = Recording::from_bytes(bytes_of(b), "b").unwrap().messages().iter().map(key).collect();
    assert_eq!(ma.len(), mb.len());
    for (x, y) in ma.iter().zip(&mb) {
        assert!(x == y, "first difference on {} seq {} at {} ns", x.0, x.1, x.2);
    }
    assert_ne!(a.file, b.file, "each trial gets its own file");
    assert!(bytes_of(a) == bytes_of(b), "and the files are byte for byte the same");
}

#[test]
fn a_file_cut_at_random_bytes_opens_up_to_the_cut() {
    let (a, _, _) = recordings();
    let bytes = bytes_of(a);
    let full = Recording::from_bytes(bytes.clone(), "full").unwrap().messages();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut cuts: Vec<usize> = (0..12).map(|_| rng.random_range(0..bytes.len())).collect();
    cuts.extend([0, 3, 8, 9, 100, bytes.len() - 1]);
    let mut opened_some = false;
    for cut in cuts {
        let part = bytes[..cut].to_vec();
        match Recording::from_bytes(part.clone(), "cut") {
            Err(e) => assert!(cut <= 8 && matches!(e, ReadError::Empty(_) | ReadError::TooShort(..)), "cut {cut}: {e}"),
            Ok(r) => {
                let scan = r.scan(true);
                assert!(!scan.summary.complete, "cut {cut} reads as complete");
                assert!(scan.summary.warnings.iter().any(|w| w.contains("not closed properly")), "cut {cut}: {:?}", scan.summary.warnings);
                assert!(scan.messages.len() <= full.len());
                assert_eq!(&full[..scan.messages.len()], &scan.messages[..], "cut {cut}: not a prefix");
                // The mcap crate itself reads the same prefix before it reports the cut.
                let n = mcap::MessageStream::new_with_options(&part, mcap::read::Options::IgnoreEndMagic.into())
                    .map(|s| s.take_while(|m| m.is_ok()).count())
                    .unwrap_or(0);
                assert_eq!(n, scan.messages.len(), "cut {cut}");
                opened_some |= !scan.messages.is_empty();
            }
        }
    }
    assert!(opened_some, "some cut kept messages");
}

#[test]
fn corrupt_bytes_never_panic() {
    let (a, _, _) = recordings();
    let bytes = bytes_of(a);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    for _ in 0..16 {
        let mut b = bytes.clone();
        for _ in 0..32 {
            let i = rng.random_range(0..b.len());
            b[i] = rng.random();
        }
        let s = Recording::from_bytes(b, "corrupt").unwrap().summary();
        assert!(s.complete || !s.warnings.is_empty(), "a damaged file reads as complete without a warning");
    }
}

/// Writes a small MCAP file with the mcap crate.
fn write_mcap(path: &Path, channels: &[(&str, &str, &str, BTreeMap<String, String>)], felis_meta: bool) {
    let mut w = mcap::Writer::new(std::io::BufWriter::new(std::fs::File::create(path).unwrap())).unwrap();
    if felis_meta {
        w.write_metadata(&mcap::records::Metadata { name: "felis.trial".into(), metadata: BTreeMap::from([("scenario".to_string(), "x".to_string())]) })
            .unwrap();
    }
    for (i, (topic, schema, payload, meta)) in channels.iter().enumerate() {
        let sid = w.add_schema(schema, "jsonschema", b"{}").unwrap();
        let cid = w.add_channel(sid, topic, "json", meta).unwrap();
        for k in 0..3u32 {
            let h = mcap::records::MessageHeader { channel_id: cid, sequence: k, log_time: (i as u64 + 1) * 1000 + k as u64, publish_time: 0 };
            w.write_to_known_channel(&h, payload.as_bytes()).unwrap();
        }
    }
    w.finish().unwrap();
}

#[test]
fn bad_files_give_clear_errors_or_warnings() {
    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let replay = |p: &Path, summary: bool| {
        felis_server::cli::replay::run(felis_server::cli::replay::Args {
            file: p.to_path_buf(),
            summary,
            topic: None,
            limit: 5,
            json: false,
            bind: None,
            paused: false,
            speed: 1.0,
            repeat: false,
            web_dir: None,
        })
    };

    let empty = dir.join("empty.mcap");
    std::fs::write(&empty, b"").unwrap();
    assert!(matches!(Recording::open(&empty), Err(ReadError::Empty(_))));
    assert!(replay(&empty, true).unwrap_err().to_string().contains("empty"));

    let text = dir.join("cloud.mcap");
    std::fs::write(&text, b"# .PCD v0.7\nFIELDS x y z\n").unwrap();
    assert!(replay(&text, true).unwrap_err().to_string().contains("not an MCAP file"));
    assert!(replay(&dir.join("absent.mcap"), true).unwrap_err().to_string().contains("cannot read"));

    let foreign = dir.join("foreign.mcap");
    write_mcap(&foreign, &[("/camera/image", "sensor_msgs/Image", "{}", BTreeMap::new())], false);
    let s = Recording::open(&foreign).unwrap().summary();
    assert!(s.complete && !s.felis && s.messages == 3);
    assert!(s.warnings.iter().any(|w| w.contains("not a Felis recording")), "{:?}", s.warnings);
    replay(&foreign, true).unwrap();

    let v1 = BTreeMap::from([("felis.schema_version".to_string(), "1".to_string())]);
    let v99 = BTreeMap::from([("felis.schema_version".to_string(), "99".to_string())]);
    let partial = dir.join("partial.mcap");
    write_mcap(
        &partial,
        &[
            ("/joint_states", "felis.JointStates", r#"{"q":[0]}"#, v1.clone()),
            ("/foot_forces", "felis.FootForces", "{}", v99),
            ("/mission/phase", "felis.MissionPhase", "not json", v1),
        ],
        true,
    );
    let s = Recording::open(&partial).unwrap().summary();
    assert!(s.felis && s.complete);
    let has = |needle: &str| s.warnings.iter().any(|w| w.contains(needle));
    assert!(has("missing channel /lidar/points"), "{:?}", s.warnings);
    assert!(has("channel /foot_forces has schema version 99"), "{:?}", s.warnings);
    assert!(has("/mission/phase: 3 of 3 messages do not decode"), "{:?}", s.warnings);
    assert!(s.channel("/joint_states").unwrap().decoded && !s.channel("/foot_forces").unwrap().decoded);
    replay(&partial, true).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}
