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
