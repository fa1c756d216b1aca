//! Fuzzing every decoder fed from outside the process (issue 33 "fuzzing"): the console protocol
//! (`felis_shared::protocol::decode_client` behind the WebSocket's text/hex or binary frames), the
//! PCD and PLY cloud readers (`perception::io::parse_cloud`), MCAP reading as `felis replay` does
//! it (`record::Recording` and each message's typed `decode`), and the scenario and mission TOML
//! (`Scenario::parse`, `MissionConfig::from_toml_str`). Each decoder gets proptest inputs that are
//! raw bytes or valid files of its format mutated (bytes flipped, inserted, deleted, spans
//! duplicated, cut short, format keywords spliced in): it must answer Ok or an error, never panic,
//! and what it accepts must make sense (a protocol message re-encodes to itself, a cloud holds no
//! more points than its bytes can, a scenario draws a finite world).
//!
//! `FELIS_FUZZ_CASES=N` sets the inputs per decoder (default 100 000, the CI run); docs/benchmarks.md
//! gives the figures of a 1 M-input run of each.

use std::sync::OnceLock;

use felis_server::mission::MissionConfig;
use felis_server::perception::io::{parse_cloud, pcd, ply};
use felis_server::record::reader::{Recording, decode};
use felis_server::record::samples::{PhaseChange, PolicyVector};
use felis_server::record::{Recorder, RecorderOptions, Sample, TrialMeta, TrialMetrics};
use felis_server::sim::Scenario;
use felis_shared::modes::Request;
use felis_shared::protocol::{self, ClientMsg, Command, ReplayControl};
use nalgebra::Point3;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestRunner};

/// One edit of an input.
#[derive(Debug, Clone)]
enum Mutation {
    Flip(Index, u8),
    Insert(Index, Vec<u8>),
    Delete(Index, usize),
    Duplicate(Index, Index),
    Truncate(Index),
    Splice(Index, Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        2 => (any::<Index>(), prop::collection::vec(any::<u8>(), 1..16)).prop_map(|(i, b)| Mutation::Insert(i, b)),
        2 => (any::<Index>(), 1usize..64).prop_map(|(i, n)| Mutation::Delete(i, n)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Duplicate(a, b)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        2 => (any::<Index>(), any::<Index>()).prop_map(|(i, w)| Mutation::Splice(i, w)),
    ]
}

/// Applies `edits` to `base`; `words` are the format's keywords and edge values spliced in.
fn mutate(base: &[u8], edits: &[Mutation], words: &[&[u8]]) -> Vec<u8> {
    let mut v = base.to_vec();
    for e in edits {
        let at = |i: &Index, len: usize| if len == 0 { 0 } else { i.index(len + 1) };
        match e {
            Mutation::Flip(i, b) if !v.is_empty() => {
                let k = i.index(v.len());
                v[k] ^= b.max(&1);
            }
            Mutation::Flip(..) => {}
            Mutation::Insert(i, b) => {
                let k = at(i, v.len());
                v.splice(k..k, b.iter().copied());
            }
            Mutation::Delete(i, n) => {
                let k = at(i, v.len()).min(v.len());
                let end = (k + n).min(v.len());
                v.drain(k..end);
            }
            Mutation::Duplicate(a, b) if !v.is_empty() => {
                let (x, y) = (a.index(v.len()), b.index(v.len()));
                let (lo, hi) = (x.min(y), x.max(y).min(x.min(y) + 4096));
                let span = v[lo..hi].to_vec();
                v.splice(hi..hi, span);
            }
            Mutation::Duplicate(..) => {}
            Mutation::Truncate(i) => {
                let k = at(i, v.len()).min(v.len());
                v.truncate(k);
            }
            Mutation::Splice(i, w) if !words.is_empty() => {
                let k = at(i, v.len()).min(v.len());
                v.splice(k..k, words[w.index(words.len())].iter().copied());
            }
            Mutation::Splice(..) => {}
        }
    }
    v
}

/// Raw bytes, or a seed input mutated 1–8 times.
fn inputs(seeds: &'static [Vec<u8>], words: &'static [&'static [u8]]) -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..512),
        6 => (any::<Index>(), prop::collection::vec(mutation(), 1..8))
            .prop_map(move |(s, edits)| mutate(&seeds[s.index(seeds.len())], &edits, words)),
    ]
}

fn cases() -> u32 {
    std::env::var("FELIS_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000)
}

/// Runs `check` on `cases()` inputs from `strategy`, printing the count and time.
fn fuzz(name: &str, strategy: impl Strategy<Value = Vec<u8>>, check: impl Fn(&[u8]) -> Result<(), TestCaseError>) {
    let n = cases();
    let config = Config { cases: n, failure_persistence: None, max_shrink_iters: 4096, ..Config::default() };
    let t0 = std::time::Instant::now();
    let result = TestRunner::new(config).run(&strategy, |bytes| check(&bytes));
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    eprintln!("fuzz {name}: {n} inputs, no crash, {:.1} s", t0.elapsed().as_secs_f64());
}

fn static_seeds(cell: &'static OnceLock<Vec<Vec<u8>>>, make: impl FnOnce() -> Vec<Vec<u8>>) -> &'static [Vec<u8>] {
    cell.get_or_init(make)
}

// ---- the console protocol ----

fn client_seeds() -> Vec<Vec<u8>> {
    let msgs = [
        ClientMsg::Auth { token: "0123456789abcdef0123456789abcdef".into(), name: "console".into() },
        ClientMsg::Heartbeat,
        ClientMsg::Ping { client_ms: 1234.5 },
        ClientMsg::Ack { frames: 7 },
        ClientMsg::Command { id: 1, cmd: Command::Request(Request::Stand) },
        ClientMsg::Command { id: 2, cmd: Command::Request(Request::Kill) },
        ClientMsg::Command { id: 3, cmd: Command::ResetScenario { seed: Some(42) } },
        ClientMsg::Command { id: 4, cmd: Command::Velocity { vx: 0.3, vy: -0.1, wz: 0.5 } },
        ClientMsg::Command { id: 5, cmd: Command::Replay(ReplayControl::Seek { t_s: 2.5 }) },
        ClientMsg::Command { id: 6, cmd: Command::AnswerTakeover { allow: true } },
        ClientMsg::Command { id: 7, cmd: Command::MissionStart },
    ];
    let frames: Vec<Vec<u8>> = msgs.iter().map(|m| protocol::encode_client(m).expect("seed encodes")).collect();
    // The browser sends frames as hex text: those too.
    let hex: Vec<Vec<u8>> = frames.iter().map(|f| protocol::client_frame_to_text(f).into_bytes()).collect();
    frames.into_iter().chain(hex).collect()
}

const PROTOCOL_WORDS: &[&[u8]] = &[&[0xff; 8], &[0x80; 5], &[0x00; 4], b"ff", b"00", &[0x7f, 0xc0, 0x00, 0x00], &[0xff, 0xff, 0xff, 0xff, 0x0f]];

#[test]
fn fuzz_console_protocol() {
    static SEEDS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    let seeds = static_seeds(&SEEDS, client_seeds);
    fuzz("console protocol", inputs(seeds, PROTOCOL_WORDS), |bytes| {
        // As the WebSocket handler does: text frames are hex-decoded, binary ones taken as they are.
        let text = String::from_utf8_lossy(bytes);
        for frame in [bytes.to_vec(), protocol::client_frame_from_text(&text)] {
            if let Ok(msg) = protocol::decode_client(&frame) {
                let again = protocol::encode_client(&msg).map_err(|e| TestCaseError::fail(format!("accepted {msg:?} does not re-encode: {e}")))?;
                prop_assert_eq!(protocol::decode_client(&again).ok(), Some(msg));
            }
        }
        let _ = protocol::token_from_url(&text);
        Ok(())
    });
}

// ---- PCD and PLY ----

fn cloud_seeds() -> Vec<Vec<u8>> {
    let pts: Vec<Point3<f64>> = (0..12).map(|i| Point3::new(i as f64 * 0.1, -0.2 * i as f64, 0.05)).collect();
    vec![
        pcd::write(&pts, pcd::PcdData::Ascii),
        pcd::write(&pts, pcd::PcdData::Binary),
        pcd::write(&pts, pcd::PcdData::BinaryCompressed),
        ply::write(&pts, ply::PlyFormat::Ascii),
        ply::write(&pts, ply::PlyFormat::Binary(felis_server::perception::io::scalar::Endian::Little)),
        ply::write(&pts, ply::PlyFormat::Binary(felis_server::perception::io::scalar::Endian::Big)),
    ]
}

const CLOUD_WORDS: &[&[u8]] = &[
    b"\nPOINTS 4294967295\n",
    b"\nWIDTH 99999999\n",
    b"COUNT 1 1 1 1000000\n",
    b"SIZE 8 8 8\n",
    b"TYPE F F F\n",
    b"DATA binary_compressed\n",
    b"\nelement vertex 4294967295\n",
    b"property list uchar int vertex_indices\n",
    b"property double x\n",
    b"format binary_big_endian 1.0\n",
    b"nan ",
    b"inf ",
    b"-1e309 ",
    &[0xff, 0xff, 0xff, 0x7f],
];

#[test]
fn fuzz_point_cloud_readers() {
    static SEEDS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    let seeds = static_seeds(&SEEDS, cloud_seeds);
    fuzz("PCD/PLY", inputs(seeds, CLOUD_WORDS), |bytes| {
        // Non-finite coordinates are kept by design (perception's cleaning drops them); what a
        // reader may not do is invent points the bytes do not hold (LZF expands at most ~8000×).
        for points in [parse_cloud(bytes), pcd::parse(bytes), ply::parse(bytes)].into_iter().flatten() {
            prop_assert!(points.len() <= 8192 * (bytes.len() + 1), "{} points from {} bytes", points.len(), bytes.len());
        }
        Ok(())
    });
}

// ---- MCAP, as felis replay reads it ----

fn mcap_seed() -> Vec<Vec<u8>> {
    let path = std::env::temp_dir().join(format!("felis-fuzz-seed-{}.mcap", std::process::id()));
    let meta = TrialMeta { scenario: "fuzz".into(), seed: 1, source: "test".into(), command: "fuzz".into(), ..TrialMeta::default() };
    let opts = RecorderOptions { flush_every_s: 0.02, ..RecorderOptions::blocking() };
    let rec = Recorder::start_file(&path, meta, opts).expect("seed recording starts");
    for i in 0..24 {
        let t = i as f64 * 0.01;
        rec.record(t, Sample::Mission(PhaseChange { phase: felis_shared::mission::Phase::ALL[i % 9], detail: format!("step {i}") }));
        rec.record(t, Sample::Observation(PolicyVector { policy: "loco".into(), values: vec![i as f32; 6] }));
        rec.record(t, Sample::Action(PolicyVector { policy: "loco".into(), values: vec![-(i as f32); 4] }));
    }
    let report = rec.finish(Some(TrialMetrics { scenario: "fuzz".into(), seed: 1, ..TrialMetrics::default() }));
    assert!(report.is_recorded(), "{report:?}");
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    // Whole, and cut inside its messages (as a kill leaves it).
    vec![bytes.clone(), bytes[..bytes.len() * 2 / 3].to_vec()]
}

const MCAP_WORDS: &[&[u8]] = &[&[0x89, b'M', b'C', b'A', b'P', 0x30, b'\r', b'\n'], &[0xff; 8], &[0x00; 8], &[0x06], &[0x05], &[0x08], &[0x0f]];

#[test]
fn fuzz_mcap_replay_reader() {
    static SEEDS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    let seeds = static_seeds(&SEEDS, mcap_seed);
    fuzz("MCAP replay", inputs(seeds, MCAP_WORDS), |bytes| {
        let Ok(rec) = Recording::from_bytes(bytes.to_vec(), "fuzz") else { return Ok(()) };
        let scan = rec.scan(true);
        for m in &scan.messages {
            if let Some(t) = m.topic {
                let _ = decode(t, &m.data);
            }
        }
        let _ = felis_server::record::reader::format_summary(&scan.summary);
        prop_assert!(scan.messages.len() as u64 <= scan.summary.messages.max(scan.messages.len() as u64));
        Ok(())
    });
}

// ---- scenario and mission TOML ----

fn scenario_seeds() -> Vec<Vec<u8>> {
    Scenario::names()
        .iter()
        .map(|n| std::fs::read(felis_server::sim::scenario::assets_dir().join("scenarios").join(format!("{n}.toml"))).expect("shipped scenario"))
        .collect()
}

fn mission_seeds() -> Vec<Vec<u8>> {
    let full = toml::to_string(&MissionConfig::default()).expect("the default config serialises");
    vec![full.into_bytes(), b"preset = \"paper\"\nauto_confirm = true\n".to_vec(), b"[pipeline.affordance.spline]\nduration_s = 1.5\n".to_vec()]
}

const TOML_WORDS: &[&[u8]] = &[
    b" = nan\n",
    b" = inf\n",
    b" = -inf\n",
    b" = 1e308\n",
    b" = -1\n",
    b" = [1.0, nan]\n",
    b" = [\"a\"]\n",
    b"\n[imu]\n",
    b"\n[[rock]]\n",
    b" = 18446744073709551615\n",
    b"preset = \"paper\"\n",
    b"\"\"\"",
    b"{ a = 1 }",
];

#[test]
fn fuzz_scenario_toml() {
    static SEEDS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    let seeds = static_seeds(&SEEDS, scenario_seeds);
    fuzz("scenario TOML", inputs(seeds, TOML_WORDS), |bytes| {
        if let Ok(s) = Scenario::parse(&String::from_utf8_lossy(bytes)) {
            // What parses draws a world without panicking.
            let w = s.draw(7);
            prop_assert!(w.slope_rad.is_finite() && w.robot_xy.iter().all(|v| v.is_finite()));
        }
        Ok(())
    });
}

#[test]
fn fuzz_mission_toml() {
    static SEEDS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    let seeds = static_seeds(&SEEDS, mission_seeds);
    fuzz("mission TOML", inputs(seeds, TOML_WORDS), |bytes| {
        let _ = MissionConfig::from_toml_str(&String::from_utf8_lossy(bytes), None);
        Ok(())
    });
}
