//! End-to-end tests of perception and the pose affordance (issue 3): `felis perceive` on cloud
//! files written here, as a user runs it (the JSON answer for a rock on a slope; clear errors or a
//! well-formed "no target" for bad input), and the pipeline on the simulator's LiDAR cloud of the
//! same kind of scene.

use std::path::PathBuf;
use std::process::{Command, Output};

use felis_server::affordance::RobotPose;
use felis_server::affordance::pipeline::{self, PipelineConfig};
use felis_server::perception::io::{pcd, ply};
use felis_server::perception::synthetic::{self, SceneSpec};
use nalgebra::Point3;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("felis-perceive-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn felis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_felis")).args(args).output().expect("run felis")
}

fn perceive_json(file: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let path = file.to_str().expect("utf-8 path");
    let out = felis(&[&["perceive", "--cloud", path, "--json"], extra].concat());
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8 output");
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    serde_json::from_str(&text).expect("one JSON object")
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, bytes).expect("write cloud");
    p
}

#[test]
fn rock_on_a_slope_from_a_binary_pcd() {
    let spec = SceneSpec::rock_on_slope(20_000, 7);
    let mut points = synthetic::generate(&spec).points;
    points.extend([Point3::new(f64::NAN, 0.0, 0.0), Point3::new(0.0, f64::INFINITY, 1.0)]);
    let file = write("rock.pcd", &pcd::write(&points, pcd::PcdData::Binary));
    let v = perceive_json(&file, &[]);
    assert_eq!(v["points"], 20_002);
    assert_eq!(v["dropped_points"], 2);
    assert_eq!(v["clusters"].as_array().unwrap().len(), 1);
    assert_eq!(v["target"], 0);
    let c = &v["clusters"][0]["centroid"];
    assert!((c[0].as_f64().unwrap() - 1.5).abs() < 0.1 && (c[1].as_f64().unwrap() - 0.2).abs() < 0.1, "{c}");
    assert!((v["slope_deg"].as_f64().unwrap() - 8.0).abs() < 0.5);
    let d = &v["slope_dir"];
    let dir = d[1].as_f64().unwrap().atan2(d[0].as_f64().unwrap()).to_degrees();
    assert!((dir + 135.0).abs() < 5.0, "ascent toward 225° = −135°, got {dir}");
    // Downhill push: heading 45°, robot yaw goal 45° (it starts facing +x).
    assert!((v["base_goal"]["yaw"].as_f64().unwrap().to_degrees() - 45.0).abs() < 3.0);
    for s in ["closest-to-base", "closest-to-foot", "centre"] {
        assert_eq!(v["contact_point"][s].as_array().unwrap().len(), 3, "{s}");
    }
    assert_eq!(v["strategy"], "closest-to-base");
    assert_eq!(v["spline"].as_array().unwrap().len(), 41);
    for k in ["normals", "segmentation", "clustering", "slope", "affordance"] {
        assert!(v["timings_ms"][k].as_f64().unwrap() >= 0.0, "{k}");
    }
    // The strategy flag selects the spline's point; a threshold flag is honoured.
    let foot = perceive_json(&file, &["--strategy", "closest-to-foot", "--ground-cosine", "0.9"]);
    assert_eq!(foot["strategy"], "closest-to-foot");
    // The human summary names the target.
    let out = felis(&["perceive", "--cloud", file.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("target #0"));
}

#[test]
fn ascii_pcd_and_ply_give_the_same_answer() {
    let points = synthetic::generate(&SceneSpec::rock_on_slope(6_000, 2)).points;
    let a = perceive_json(&write("rock-ascii.pcd", &pcd::write(&points, pcd::PcdData::Ascii)), &[]);
    let b = perceive_json(&write("rock.ply", &ply::write(&points, ply::PlyFormat::Binary(felis_server::perception::io::scalar::Endian::Little))), &[]);
    // ascii holds decimal text of the f32 values, binary the f32 bits: equal to ~1e-7.
    let near = |x: &serde_json::Value, y: &serde_json::Value| (x.as_f64().unwrap() - y.as_f64().unwrap()).abs() < 1e-5;
    assert_eq!(a["clusters"].as_array().unwrap().len(), 1);
    assert_eq!(a["clusters"][0]["points"], b["clusters"][0]["points"]);
    for k in 0..3 {
        assert!(near(&a["clusters"][0]["centroid"][k], &b["clusters"][0]["centroid"][k]));
    }
    for k in ["x", "y", "yaw"] {
        assert!(near(&a["base_goal"][k], &b["base_goal"][k]), "{k}");
    }
}

#[test]
fn empty_all_nan_and_object_free_clouds_have_no_target() {
    let flat = synthetic::generate(&SceneSpec { obstacles: vec![], ..SceneSpec::rock_on_slope(3_000, 4) }).points;
    for (name, pts) in [
        ("empty.pcd", vec![]),
        ("nan.pcd", vec![Point3::new(f64::NAN, f64::NAN, f64::NAN); 50]),
        ("flat.pcd", flat),
    ] {
        let v = perceive_json(&write(name, &pcd::write(&pts, pcd::PcdData::Binary)), &[]);
        assert!(v["target"].is_null(), "{name}");
        assert!(v["base_goal"].is_null() && v["contact_point"].is_null(), "{name}");
        assert_eq!(v["spline"].as_array().unwrap().len(), 0, "{name}");
    }
}

#[test]
fn bad_files_are_clear_errors() {
    let good = pcd::write(&[Point3::new(1.0, 2.0, 3.0); 10], pcd::PcdData::Binary);
    let cases = [
        ("text.pcd", b"this is not a point cloud\n".to_vec(), "not a PCD or PLY"),
        ("cut.pcd", good[..good.len() - 7].to_vec(), "truncated"),
        ("noz.pcd", b"FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n".to_vec(), "`z`"),
    ];
    for (name, bytes, expect) in cases {
        let path = write(name, &bytes);
        let out = felis(&["perceive", "--cloud", path.to_str().unwrap(), "--json"]);
        assert!(!out.status.success(), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expect), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    let out = felis(&["perceive", "--cloud", "/nonexistent/x.pcd"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.pcd"));
    let out = felis(&["perceive", "--cloud", "x.pcd", "--strategy", "sideways"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("closest-to-foot"));
}

/// The scene of the tests above as the simulated L1 LiDAR sees it (1 s of returns, 1 cm range
/// noise, dropouts, one side of the rock only, 50 to 270 returns on it): an 8° slope in a drawn
/// direction with a drawn rock, ten worlds, the default config.
#[test]
fn the_simulators_lidar_scene() {
    use felis_server::go2;
    use felis_server::robot::{LowCmd, Robot};
    use felis_server::sim::lidar::HitObject;
    use felis_server::sim::{Scenario, SimRobot};
    use nalgebra::{Quaternion, UnitQuaternion, Vector2};

    let scenario = Scenario::load("slope8").expect("slope8 scenario");
    // Horizontal distance to the rock's true centre: of the centroid of what was seen, and of the
    // centre Algorithm 1 takes (`ObjectCentre::ViewCompleted`).
    let (mut off_centroid, mut off_centre) = (Vec::new(), Vec::new());
    for seed in 1..=10 {
        let mut robot = SimRobot::from_scenario(&scenario, seed).expect("world");
        robot.send(&LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND)).expect("stand command");
        for _ in 0..(1.0 / go2::PHYSICS_DT) as usize {
            robot.advance().expect("step");
        }
        let scan = robot.lidar_scan();
        let truth = robot.truth();
        let spec = robot.world().spec.clone();
        let raw: Vec<Point3<f64>> = scan.points_w.iter().map(|p| Point3::new(p[0].into(), p[1].into(), p[2].into())).collect();
        let [w, x, y, z] = truth.q_base_w;
        let pose = RobotPose { p_w: Point3::from(truth.p_base_w), q_w: UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)) };
        let run = pipeline::run(&raw, &pose, &PipelineConfig::default()).expect("pipeline");
        let p = &run.perception;
        let target = p.target_cluster().unwrap_or_else(|| panic!("seed {seed}: no target among {} clusters", p.clusters.len()));
        let rock = truth.p_rock_w.expect("a rock");
        // The centroid is the mean of the points seen on the rock (one side of it).
        let seen: Vec<Point3<f64>> = raw.iter().zip(&scan.hits).filter(|(_, h)| **h == HitObject::Rock).map(|(p, _)| *p).collect();
        let c_true = seen.iter().map(|p| p.coords).sum::<nalgebra::Vector3<f64>>() / seen.len() as f64;
        let off = (target.features.centroid.coords - c_true).norm();
        assert!(off < 0.03, "seed {seed}: target centroid {off:.3} m from the seen rock's");
        let xy_off = |c: &Point3<f64>| (c.x - rock[0]).hypot(c.y - rock[1]);
        off_centroid.push(xy_off(&target.features.centroid));
        off_centre.push(xy_off(&target.centre));
        assert_eq!(p.clusters.len(), 1, "seed {seed}: one rock, one cluster");
        let g = target.ground.expect("ground around the rock");
        let slope_err = (g.slope_rad() - spec.slope_rad).abs().to_degrees();
        assert!(slope_err < 0.5, "seed {seed}: slope off by {slope_err:.2}°");
        let up = Vector2::new(spec.slope_dir_rad.cos(), spec.slope_dir_rad.sin());
        let dir_err = g.ascent_dir_xy().expect("a direction").dot(&up).clamp(-1.0, 1.0).acos().to_degrees();
        assert!(dir_err < 5.0, "seed {seed}: ascent direction off by {dir_err:.2}°");
        // Algorithm 1 sends the robot up-slope of the rock, facing down.
        let plan = run.plan.expect("a plan");
        assert!((plan.goal.p_goal_w.xy() - Vector2::new(rock[0], rock[1])).dot(&up) > 0.3, "seed {seed}: goal not up-slope");
        let facing = Vector2::new(plan.goal.yaw_goal_w.cos(), plan.goal.yaw_goal_w.sin());
        assert!(facing.dot(&-up) > 0.99, "seed {seed}: not facing down-slope");
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "rock centre, horizontal error over 10 seeds: centroid mean {:.3} m (worst {:.3}), view-completed centre mean {:.3} m (worst {:.3})",
        mean(&off_centroid),
        worst(&off_centroid),
        mean(&off_centre),
        worst(&off_centre)
    );
    // Measured: centroid 0.072 m mean (0.120 worst), completed centre 0.046 m (0.085): the seen
    // width is a little narrower than the rock, so some of the bias remains.
    assert!(mean(&off_centre) < 0.75 * mean(&off_centroid), "the completed centre is no better than the centroid");
    assert!(worst(&off_centre) < 0.10, "completed centre off by up to {:.3} m", worst(&off_centre));
}

#[test]
fn a_reader_that_goes_away_ends_the_command_quietly() {
    // `felis perceive --json | head -c 0`: the reader closes before the answer is written.
    let spec = SceneSpec::rock_on_slope(20_000, 7);
    let file = write("closed-stdout.pcd", &pcd::write(&synthetic::generate(&spec).points, pcd::PcdData::Binary));
    let mut child = Command::new(env!("CARGO_BIN_EXE_felis"))
        .args(["perceive", "--cloud", file.to_str().unwrap(), "--json"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run felis");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    use std::os::unix::process::ExitStatusExt;
    assert!(out.status.success() || out.status.signal() == Some(libc::SIGPIPE), "{:?}: {stderr}", out.status);
}
