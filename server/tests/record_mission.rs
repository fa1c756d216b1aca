//! The recorder on whole missions (issue 9 "`felis mission ... --record DIR` records the whole
//! trial"): a short push trial and a trial that walks and fails, read back with the `mcap` crate —
//! every channel present, schemas named as Foxglove expects, counts matching the rates (200 Hz
//! state, 50 Hz `/tf` and policy vectors, 12.5 Hz navigation, 10 Hz LiDAR while scanning, one
//! phase message per phase, one perception message per perception run), timestamps monotonic; a
//! file cut at random bytes opens up to the cut; the same seed recorded twice gives the same
//! bytes; the trial index row holds the mission's columns and outcome; and `felis mission
//! --record` without a navigation policy leaves a valid file holding what happened.
//!
//! As in `tests/mission.rs`, the trials run without trained navigation or pedipulation policies:
//! the push trial teleports to the goal with a pedipulation actor that holds the default pose, the
//! walking trial has scripted locomotion and navigation actors and times out.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use felis_server::cli::record::{MissionRecordTo, RecordSummary, record_mission};
use felis_server::mission::{Actor, Mission, MissionConfig, MissionReport, NavigationMode, Phase, Policies};
use felis_server::record::reader::{Decoded, RecordedMessage, Recording, decode};
use felis_server::record::{Topic, TrialIndex};
use felis_server::sim::Scenario;
use rand::{Rng, SeedableRng};

/// Always the same raw action.
struct Constant(Vec<f32>);

impl Actor for Constant {
    fn act(&self, _obs: &[f32]) -> Result<Vec<f32>, felis_server::policy::onnx::PolicyError> {
        Ok(self.0.clone())
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("felis-record-mission-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn quick() -> MissionConfig {
    let mut cfg = MissionConfig { auto_confirm: true, pedipulate_hold_s: 0.3, home_ramp_s: 0.2, return_hold_s: 0.3, ..MissionConfig::default() };
    cfg.pipeline.affordance.spline.duration_s = 1.0;
    cfg
}

struct Trial {
    report: MissionReport,
    summary: RecordSummary,
    messages: Vec<RecordedMessage>,
    bytes: Vec<u8>,
    /// The trial's `trials.csv` row.
    row: BTreeMap<String, String>,
}

fn run(dir: &Path, seed: u64, cfg: MissionConfig, policies: Policies, nav: NavigationMode) -> Trial {
    let scenario = Scenario::load("flat").unwrap();
    let mut m = Mission::new(&scenario, "flat", seed, cfg, policies, nav).unwrap();
    let to = MissionRecordTo { dir: dir.to_path_buf(), stem: None, command: "test".into(), extra: Default::default() };
    let (report, summary) = record_mission(&mut m, "flat", seed, &to);
    assert!(summary.recorded && summary.indexed, "{:?}", summary.unrecorded_reason);
    let bytes = std::fs::read(summary.file.as_ref().unwrap()).unwrap();
    let messages = Recording::from_bytes(bytes.clone(), "trial").unwrap().messages();
    let file = summary.file.as_ref().unwrap().file_name().unwrap().to_str().unwrap().to_string();
    let row = index_rows(dir).into_iter().find(|r| r["file"] == file).expect("a row for the file");
    Trial { report, summary, messages, bytes, row }
}

fn push_trial(dir: &Path) -> Trial {
    let policies = Policies { locomotion: Err(Arc::new(felis_server::policy::onnx::PolicyError::Inference("not used".into()))), navigation: Err(Arc::new(felis_server::policy::onnx::PolicyError::Inference("not used".into()))), pedipulation: Ok(Arc::new(Constant(vec![0.0; 12]))) };
    run(dir, 3, quick(), policies, NavigationMode::Teleport)
}

fn walk_trial(dir: &Path) -> Trial {
    let policies = Policies {
        locomotion: Ok(Arc::new(Constant(vec![0.0; 12]))),
        navigation: Ok(Arc::new(Constant(vec![4.0, 0.0, 0.0]))),
        pedipulation: Err(Arc::new(felis_server::policy::onnx::PolicyError::Inference("not used".into()))),
    };
    run(dir, 7, MissionConfig { navigate_timeout_s: 1.0, ..quick() }, policies, NavigationMode::Policy)
}

/// The push trial twice (same seed) and the walking trial, recorded into one folder (read into
/// memory, the folder removed).
fn trials() -> &'static (Trial, Trial, Trial) {
    static T: OnceLock<(Trial, Trial, Trial)> = OnceLock::new();
    T.get_or_init(|| {
        let dir = temp_dir("trials");
        let a = push_trial(&dir);
        let b = push_trial(&dir);
        let w = walk_trial(&dir);
        assert_eq!(index_rows(&dir).len(), 3, "one row per trial");
        std::fs::remove_dir_all(&dir).unwrap();
        (a, b, w)
    })
}

fn counts(messages: &[RecordedMessage]) -> BTreeMap<String, u64> {
    let mut c = BTreeMap::new();
    for m in messages {
        *c.entry(m.topic_name.clone()).or_default() += 1;
    }
    c
}

/// Per policy: (observations, actions).
fn policy_counts(messages: &[RecordedMessage]) -> BTreeMap<String, (u64, u64)> {
    let mut c: BTreeMap<String, (u64, u64)> = BTreeMap::new();
    for m in messages.iter().filter(|m| m.topic_name.starts_with("/policy/")) {
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        let e = c.entry(v["policy"].as_str().unwrap().to_string()).or_default();
        if m.topic_name == "/policy/observation" { e.0 += 1 } else { e.1 += 1 }
    }
    c
}

fn phases(messages: &[RecordedMessage]) -> Vec<(String, String)> {
    messages
        .iter()
        .filter(|m| m.topic_name == "/mission/phase")
        .map(|m| {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            (v["phase"].as_str().unwrap().to_string(), v["detail"].as_str().unwrap().to_string())
        })
        .collect()
}

fn tick_of(report: &MissionReport, p: Phase) -> u64 {
    (report.phases.iter().find(|r| r.phase == p).unwrap_or_else(|| panic!("no {p:?}")).start_s / 0.005).round() as u64
}

/// Ticks k in [from, to) with k % every == 0.
fn multiples(from: u64, to: u64, every: u64) -> u64 {
    (from..to).filter(|k| k % every == 0).count() as u64
}

fn near(n: u64, expected: u64, what: &str) {
    assert!(n.abs_diff(expected) <= 1, "{what}: {n} messages, {expected} expected from the rate");
}

fn index_rows(dir: &Path) -> Vec<BTreeMap<String, String>> {
    TrialIndex::in_dir(dir).read().unwrap()
}

#[test]
fn a_recorded_push_trial_has_every_channel_at_its_rate() {
    let (a, _, _) = trials();
    let r = &a.report;
    assert_eq!(r.failure, None, "{:?}", r.failure);

    // Channels and schemas as Foxglove expects them (the mcap crate's own summary).
    let summary = mcap::Summary::read(&a.bytes).unwrap().expect("a closed file has a summary");
    let by_topic: BTreeMap<String, _> = summary.channels.values().map(|c| (c.topic.clone(), c.clone())).collect();
    for t in Topic::ALL {
        let c = by_topic.get(t.name()).unwrap_or_else(|| panic!("channel {} missing", t.name()));
        let s = c.schema.as_ref().unwrap();
        assert_eq!(s.name, t.schema_name());
        let enc = if t.is_foxglove() { ("protobuf", "protobuf") } else { ("jsonschema", "json") };
        assert_eq!((s.encoding.as_str(), c.message_encoding.as_str()), enc, "{}", t.name());
    }

    // Every message with the mcap crate: times never go back on a channel.
    let mut last: BTreeMap<String, u64> = BTreeMap::new();
    let mut n_mcap = 0;
    for m in mcap::MessageStream::new(&a.bytes).unwrap() {
        let m = m.unwrap();
        n_mcap += 1;
        let prev = last.insert(m.channel.topic.clone(), m.log_time).unwrap_or(0);
        assert!(m.log_time >= prev, "{}: time went back {prev} → {}", m.channel.topic, m.log_time);
    }
    assert_eq!(n_mcap, a.messages.len());

    // Counts from the rates and the phase timeline.
    let n = counts(&a.messages);
    let c = |t: &str| n.get(t).copied().unwrap_or(0);
    let ticks = (r.sim_s / 0.005).round() as u64;
    for t in ["/joint_states", "/foot_forces", "/odom/truth", "/odom/truth/twist"] {
        assert_eq!(c(t), ticks, "{t} at 200 Hz over {ticks} ticks");
    }
    assert_eq!(c("/tf"), ticks.div_ceil(4), "/tf at 50 Hz");
    assert!(c("/control/state") > r.sim_s.floor() as u64, "/control/state: changes and a 1 Hz heartbeat");
    // The LiDAR while scanning (until Pedipulation), 10 Hz.
    near(c("/lidar/points"), tick_of(r, Phase::Pedipulate) / 20, "/lidar/points");
    // The pedipulation policy at 50 Hz from Settle to the end; no locomotion or navigation (teleport).
    let pc = policy_counts(&a.messages);
    let expected = multiples(tick_of(r, Phase::Settle), tick_of(r, Phase::Done), 4);
    let (obs, act) = pc["pedipulation"];
    near(obs, expected, "pedipulation observations");
    assert_eq!(obs, act, "one action per observation");
    assert!(!pc.contains_key("locomotion") && !pc.contains_key("navigation"), "{pc:?}");
    let first = a.messages.iter().find(|m| m.topic_name == "/policy/observation").unwrap();
    let v: serde_json::Value = serde_json::from_slice(&first.data).unwrap();
    assert_eq!(v["values"].as_array().unwrap().len(), 53, "the 53-D pedipulation observation");
    // One phase message per phase, in the report's order; one perception message per run.
    let names: Vec<String> = phases(&a.messages).into_iter().map(|(p, _)| p).collect();
    let expected: Vec<String> = r.phases.iter().map(|p| p.phase.name().to_string()).collect();
    assert_eq!(names, expected);
    assert!(phases(&a.messages)[1].1.contains("goal x"), "PlanBase says where the goal is");
    for t in ["/perception/points", "/perception/scene", "/affordance/object", "/affordance/target_base_pose", "/affordance/target_foot_poses"] {
        assert_eq!(c(t), r.perceptions as u64, "{t}: one per perception run");
    }
    assert_eq!((c("/trial/metrics"), c("/odom/estimate")), (1, 0));

    // The scene of the last perception run: slope, goal, contacts, spline.
    let scene = a.messages.iter().rev().find(|m| m.topic_name == "/perception/scene").unwrap();
    let Decoded::Scene(scene) = decode(Topic::PerceptionScene, &scene.data).unwrap() else { panic!("not a scene") };
    let ids: Vec<&str> = scene.entities.iter().map(|e| e.id.as_str()).collect();
    for id in ["slope", "goal", "contacts", "spline"] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }

    // Our reader agrees and warns about nothing.
    let s = Recording::from_bytes(a.bytes.clone(), "a").unwrap().summary();
    assert!(s.complete && s.warnings.is_empty(), "{:?}", s.warnings);

    // The index row: the mission's columns.
    let row = &a.row;
    assert_eq!((row["recorded"].as_str(), row["scenario"].as_str(), row["seed"].as_str(), row["outcome"].as_str()), ("true", "flat", "3", "done"));
    assert_eq!((row["strategy"].as_str(), row["failure"].as_str()), (r.strategy.name(), ""));
    for col in ["slope_deg", "object_points", "object_extent_x_m", "target_base_x_m", "achieved_base_yaw_rad", "contact_z_m", "max_force_n", "displacement_m"] {
        assert!(!row[col].is_empty(), "{col} empty in {row:?}");
    }
    assert_eq!(row["waypoint_errors_m"].split(';').count(), 4);
    let goal = r.goal.unwrap();
    assert!((row["target_base_x_m"].parse::<f64>().unwrap() - goal.x_m).abs() < 1e-9);
    let err = r.table.position_error_m.unwrap();
    let (ax, ay) = (row["achieved_base_x_m"].parse::<f64>().unwrap(), row["achieved_base_y_m"].parse::<f64>().unwrap());
    assert!(((ax - goal.x_m).hypot(ay - goal.y_m) - err).abs() < 1e-9, "the achieved pose is the one Table III's error is measured at");
}

#[test]
fn a_recorded_walking_trial_has_the_locomotion_and_navigation_vectors_and_its_failure() {
    let (_, _, w) = trials();
    let r = &w.report;
    let f = r.failure.as_ref().expect("the scripted navigation never arrives");
    assert_eq!(f.phase, Phase::Navigate);
    let pc = policy_counts(&w.messages);
    // Locomotion at 50 Hz from the start until the failure (Standing and Walking); navigation at
    // 12.5 Hz (every 4th policy step) while walking in Navigate.
    let end = tick_of(r, Phase::Failed);
    let (loco, loco_act) = pc["locomotion"];
    assert!(loco == loco_act && loco.abs_diff(multiples(0, end, 4)) <= 2, "locomotion {loco}/{loco_act}, {} policy steps", multiples(0, end, 4));
    let (nav, _) = pc["navigation"];
    let walk_steps = multiples(tick_of(r, Phase::Navigate), end, 4);
    assert!(nav > 0 && nav.abs_diff(walk_steps / 4) <= 2, "navigation {nav} for {walk_steps} policy steps");
    let v: serde_json::Value = serde_json::from_slice(&w.messages.iter().find(|m| m.topic_name == "/policy/action" && m.data.windows(10).any(|x| x == b"navigation")).unwrap().data).unwrap();
    assert_eq!(v["values"], serde_json::json!([4.0, 0.0, 0.0]), "the raw action as the policy gave it");
    let ph = phases(&w.messages);
    let (last, detail) = ph.last().unwrap();
    assert_eq!(last, "failed");
    assert_eq!(detail, &f.reason);
    let row = &w.row;
    assert_eq!(row["outcome"], "failed");
    assert!(row["failure"].starts_with("navigate: "), "{}", row["failure"]);
    assert!(!row["achieved_base_x_m"].is_empty() && row["max_force_n"].is_empty(), "no push: no force column");
}

#[test]
fn the_same_seed_records_the_same_bytes() {
    let (a, b, _) = trials();
    assert_ne!(a.summary.file, b.summary.file, "each trial gets its own file");
    assert_eq!(a.messages.len(), b.messages.len());
    for (x, y) in a.messages.iter().zip(&b.messages) {
        assert!(x == y, "first difference on {} seq {} at {} ns", x.topic_name, x.sequence, x.log_time_ns);
    }
    assert!(a.bytes == b.bytes, "the files are byte for byte the same");
}

#[test]
fn a_mission_file_cut_at_random_bytes_opens_up_to_the_cut() {
    let (a, _, _) = trials();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let mut opened_some = false;
    for _ in 0..8 {
        let cut = rng.random_range(16..a.bytes.len());
        let part = a.bytes[..cut].to_vec();
        let scan = Recording::from_bytes(part.clone(), "cut").unwrap().scan(true);
        assert!(!scan.summary.complete && scan.summary.warnings.iter().any(|w| w.contains("not closed properly")), "cut {cut}");
        assert_eq!(&a.messages[..scan.messages.len()], &scan.messages[..], "cut {cut}: not a prefix");
        let n = mcap::MessageStream::new_with_options(&part, mcap::read::Options::IgnoreEndMagic.into()).map(|s| s.take_while(|m| m.is_ok()).count()).unwrap_or(0);
        assert_eq!(n, scan.messages.len(), "cut {cut}: the mcap crate reads the same prefix");
        opened_some |= !scan.messages.is_empty();
    }
    assert!(opened_some);
}

#[test]
fn felis_mission_record_without_a_navigation_policy_records_what_happened() {
    let dir = temp_dir("cli");
    let args = felis_server::cli::mission::Args {
        world: felis_server::cli::WorldArgs { scenario: "flat".into(), seed: 2 },
        strategy: None,
        auto: true,
        settings: felis_server::cli::mission::Settings {
            navigation: NavigationMode::Policy,
            navigation_onnx: Some("/no/such/navigation.onnx".into()),
            ..Default::default()
        },
        json: false,
        timing: false,
        record: Some(dir.clone()),
        trace: None,
        p_ee_d: None,
    };
    let err = felis_server::cli::mission::run(args).unwrap_err().to_string();
    assert!(err.contains("navigation"), "{err}");
    let files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "mcap")).collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let rec = Recording::open(&files[0]).unwrap();
    let s = rec.summary();
    assert!(s.complete && s.warnings.is_empty(), "{:?}", s.warnings);
    let messages = rec.messages();
    let ph = phases(&messages);
    assert_eq!(ph.iter().map(|(p, _)| p.as_str()).collect::<Vec<_>>(), ["perceive", "plan_base", "failed"]);
    assert!(ph[2].1.contains("/no/such/navigation.onnx"), "{:?}", ph[2]);
    let n = counts(&messages);
    assert!(n["/joint_states"] > 200 && n["/lidar/points"] > 10 && n["/policy/observation"] > 50 && n["/perception/scene"] >= 1, "{n:?}");
    let trial = &s.metadata["felis.trial"];
    assert_eq!((trial["command"].as_str(), trial["scenario"].as_str(), trial["seed"].as_str()), ("felis mission", "flat", "2"));
    assert!(trial["policy.navigation"].contains("/no/such/navigation.onnx"), "{trial:?}");
    let rows = index_rows(&dir);
    assert_eq!(rows.len(), 1);
    assert_eq!((rows[0]["outcome"].as_str(), rows[0]["recorded"].as_str()), ("failed", "true"));
    assert!(rows[0]["failure"].starts_with("plan_base: ") && rows[0]["failure"].contains("navigation"), "{}", rows[0]["failure"]);
    assert!(!rows[0]["target_base_x_m"].is_empty() && rows[0]["achieved_base_x_m"].is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}
