//! The recorder under `kill -9` (issue 33 "recorder under kill"): `felis mission --record DIR` is
//! killed at random moments of its trial, again and again into the same folder. After every kill
//! `trials.csv` holds only whole rows (the header and rows of exactly the index's columns, the text
//! ending in a newline); at the end every file opens in `felis replay FILE --summary`, and each
//! killed file holds exactly the first messages of an unkilled run of the same seed (same topics,
//! times and bytes: nothing before the cut is damaged). How much recorded time a kill may lose is
//! bounded by the recorder itself (`record::writer`: a blocking run waits while more than 1 s is
//! unflushed; tested there against a slow disk).
//!
//! `FELIS_RECORD_KILLS=N` sets the number of kills (default 10, for CI; docs/recording.md gives
//! the figure of a 100-kill run).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use felis_server::record::index::{COLUMNS, parse_csv};
use felis_server::record::reader::{RecordedMessage, Recording};
use rand::{Rng, SeedableRng};

const SEEDS: [u64; 3] = [1, 2, 3];

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("felis-record-kill-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn mission(dir: &Path, seed: u64) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_felis"));
    c.args(["mission", "--scenario", "flat", "--seed", &seed.to_string(), "--auto", "--record"])
        .arg(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

/// `trials.csv` holds the header and whole rows only.
fn assert_whole_rows(dir: &Path, after: &str) -> usize {
    let Ok(text) = std::fs::read_to_string(dir.join("trials.csv")) else { return 0 };
    assert!(text.ends_with('\n'), "{after}: trials.csv ends mid-row: {:?}", &text[text.len().saturating_sub(80)..]);
    let rows = parse_csv(&text);
    assert_eq!(rows[0], COLUMNS.map(String::from).to_vec(), "{after}: header");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), COLUMNS.len(), "{after}: row {i} has {} fields: {r:?}", r.len());
    }
    rows.len() - 1
}

fn messages(path: &Path) -> Vec<RecordedMessage> {
    Recording::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).scan(true).messages
}

#[test]
fn kill_9_during_recorded_missions_leaves_readable_files_and_whole_index_rows() {
    let kills: usize = std::env::var("FELIS_RECORD_KILLS").ok().and_then(|s| s.parse().ok()).unwrap_or(10);
    // One unkilled trial per seed: the reference each killed file must be a prefix of, and how
    // long a trial takes on this machine (kills fall anywhere in it, a few after its end).
    let reference_dir = temp_dir("reference");
    let mut longest = Duration::ZERO;
    for seed in SEEDS {
        let t0 = Instant::now();
        let status = mission(&reference_dir, seed).status().unwrap();
        assert!(status.success(), "reference trial of seed {seed}: {status}");
        longest = longest.max(t0.elapsed());
    }
    let reference: Vec<Vec<RecordedMessage>> =
        SEEDS.iter().map(|s| messages(&reference_dir.join(format!("flat_seed{s}_001.mcap")))).collect();

    let dir = temp_dir("killed");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(33);
    let (mut killed, mut finished) = (0, 0);
    let mut runs: Vec<(usize, u64)> = Vec::new();
    for k in 0..kills {
        let si = k % SEEDS.len();
        let mut child = mission(&dir, SEEDS[si]).spawn().unwrap();
        let delay = longest.mul_f64(rng.random_range(0.05..1.1));
        let deadline = Instant::now() + delay;
        let mut done = None;
        while Instant::now() < deadline {
            if let Some(s) = child.try_wait().unwrap() {
                done = Some(s);
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        match done {
            Some(s) => {
                assert!(s.success(), "run {k} ended by itself with {s}");
                finished += 1;
            }
            None => {
                child.kill().unwrap(); // SIGKILL
                child.wait().unwrap();
                killed += 1;
            }
        }
        runs.push((si, SEEDS[si]));
        assert_whole_rows(&dir, &format!("after run {k} ({delay:?})"));
    }
    assert!(killed >= kills / 2, "most runs were killed: {killed} of {kills}");
    let rows = assert_whole_rows(&dir, "at the end");
    assert!(rows >= finished, "every finished run has its row: {rows} rows, {finished} finished");

    // Every file opens in `felis replay --summary` and is a prefix of its seed's reference.
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "mcap")).collect();
    files.sort();
    assert!(!files.is_empty());
    let mut lost_messages = Vec::new();
    for f in &files {
        let out = Command::new(env!("CARGO_BIN_EXE_felis")).args(["replay"]).arg(f).arg("--summary").output().unwrap();
        assert!(out.status.success(), "{}: replay --summary failed: {}", f.display(), String::from_utf8_lossy(&out.stderr));
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let si = SEEDS.iter().position(|s| name.starts_with(&format!("flat_seed{s}_"))).expect("a seed's file");
        let got = messages(f);
        let want = &reference[si];
        assert!(got.len() <= want.len(), "{name}: more messages than an unkilled run");
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                g.topic_name == w.topic_name && g.log_time_ns == w.log_time_ns && g.data == w.data,
                "{name}: message {i} differs from the unkilled run ({} at {} ns vs {} at {} ns)",
                g.topic_name,
                g.log_time_ns,
                w.topic_name,
                w.log_time_ns
            );
        }
        lost_messages.push(want.len() - got.len());
    }
    assert!(files.len() <= runs.len(), "at most one file per run");
    // A kill before a file had its header leaves its hidden partial file (never a `.mcap`).
    let partial = std::fs::read_dir(&dir).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().ends_with(".mcap-partial")).count();
    eprintln!(
        "{kills} runs: {killed} killed, {finished} finished, {} files, {rows} index rows, {partial} hidden partial files; messages short of an unkilled run: {lost_messages:?}",
        files.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&reference_dir).unwrap();
}

/// GET /api/state with the token: the loop's tick then.
fn api_tick(port: u16, token: &str) -> Option<u64> {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).ok()?;
    s.set_read_timeout(Some(Duration::from_secs(5))).ok()?;
    write!(s, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nAuthorization: Bearer {token}\r\nConnection: close\r\n\r\n").ok()?;
    let mut text = String::new();
    s.read_to_string(&mut text).ok()?;
    let body = text.split_once("\r\n\r\n")?.1;
    serde_json::from_str::<serde_json::Value>(body).ok()?["tick"].as_u64()
}

/// `felis serve --record` runs in real time and never makes its loop wait on the recorder: a
/// `kill -9` may lose what is queued and not yet written. Measured here: the newest message of the
/// killed session's file against the tick `/api/state` reported just before the kill.
#[test]
fn kill_9_of_a_recording_server_loses_at_most_a_second() {
    use std::io::BufRead;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for round in 0..3 {
        let dir = temp_dir(&format!("serve-{round}"));
        let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
        let mut child = Command::new(env!("CARGO_BIN_EXE_felis"))
            .args(["serve", "--bind", &format!("127.0.0.1:{port}"), "--perception-hz", "0.5", "--stall-ms", "60000", "--record"])
            .arg(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stderr = std::io::BufReader::new(child.stderr.take().unwrap());
        let token = stderr
            .lines()
            .map_while(Result::ok)
            .find_map(|l| l.split("#token=").nth(1).map(|t| t.split_whitespace().next().unwrap_or_default().to_string()))
            .expect("felis serve printed its console URL");
        let up = Instant::now();
        while api_tick(port, &token).is_none() {
            assert!(up.elapsed() < Duration::from_secs(60), "felis serve did not answer /api/state");
            std::thread::sleep(Duration::from_millis(100));
        }
        std::thread::sleep(Duration::from_millis(rng.random_range(2000..5000)));
        let tick = api_tick(port, &token).expect("/api/state before the kill");
        child.kill().unwrap();
        child.wait().unwrap();
        let file = std::fs::read_dir(&dir).unwrap().filter_map(Result::ok).map(|e| e.path()).find(|p| p.extension().is_some_and(|e| e == "mcap")).expect("the session's file");
        let last_s = messages(&file).iter().map(|m| m.log_time_ns).max().unwrap_or(0) as f64 * 1e-9;
        let at_kill_s = tick as f64 * felis_server::go2::PHYSICS_DT;
        let lost_s = at_kill_s - last_s;
        eprintln!("round {round}: killed at {at_kill_s:.2} s of the session, file ends at {last_s:.2} s: {lost_s:.2} s lost");
        assert!(lost_s <= 1.0, "round {round}: {lost_s:.2} s lost (killed at {at_kill_s:.2} s, file ends at {last_s:.2} s)");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
