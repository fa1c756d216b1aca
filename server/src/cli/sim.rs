//! `felis sim`: stands the simulated Go2 (Standing gains, hold StandPos) in a scenario's world, steps
//! it, scans with the LiDAR at its rate, and reports what happened (issue "Foundation").

use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::go2;
use crate::robot::{LowCmd, Robot};
use crate::sim::{Scenario, SimRobot};

/// Arguments of `felis sim`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario and its seed.
    #[command(flatten)]
    pub world: super::WorldArgs,
    /// Simulated seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Record the run into this folder: one MCAP file (Foxglove opens it) and a row of DIR/trials.csv
    /// (docs/recording.md).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
}

/// The report of a run.
#[derive(Debug, Serialize)]
pub struct SimReport {
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// All states stayed finite.
    pub finite: bool,
    /// Lowest base height over the terrain below it, m (after the first 0.5 s of settling).
    pub base_height_min: f64,
    /// Mean over the last 5 s of the magnitude of the vector sum of the four foot contact forces, N
    /// (it equals the weight when the robot stands still, on any slope).
    pub foot_force_sum_mean: f64,
    /// Robot mass × g, N.
    pub weight: f64,
    /// Points in the last LiDAR cloud.
    pub lidar_points: usize,
    /// Of them, points on the rock.
    pub lidar_rock_points: usize,
    /// Terrain slope, degrees.
    pub slope_deg: f64,
    /// Horizontal drift of the base over the run after 1 s of settling, m (creep).
    pub base_drift_m: f64,
    /// Simulated seconds.
    pub sim_seconds: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// What `--record` did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<super::record::RecordSummary>,
}

/// Stands the robot for `seconds` and measures.
pub fn stand(scenario_name: &str, seed: u64, seconds: f64) -> Result<SimReport> {
    stand_observed(scenario_name, seed, seconds, None)
}

/// [`stand`], showing every tick and cloud to `observer`.
pub fn stand_observed(scenario_name: &str, seed: u64, seconds: f64, mut observer: Option<&mut dyn super::record::StandObserver>) -> Result<SimReport> {
    anyhow::ensure!(seconds.is_finite() && seconds > 0.0, "--seconds must be a positive number, got {seconds}");
    let scenario = Scenario::load(scenario_name)?;
    let mut robot = SimRobot::from_scenario(&scenario, seed).with_context(|| format!("building the world of scenario {scenario_name}"))?;
    let started = std::time::Instant::now();
    let hold = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);
    robot.send(&hold)?;
    let ticks = (seconds / go2::PHYSICS_DT).round() as usize;
    let lidar_every = (robot.lidar_period_s() / go2::PHYSICS_DT).round().max(1.0) as usize;
    let settle_ticks = (0.5 / go2::PHYSICS_DT) as usize;
    let window_start = ticks.saturating_sub((5.0 / go2::PHYSICS_DT) as usize).max(settle_ticks.min(ticks.saturating_sub(1)));
    let spec = robot.world().spec.clone();
    let mut p0 = robot.truth().p_base_w;
    let creep_from = ((1.0 / go2::PHYSICS_DT) as usize).min(ticks / 2);
    let mut finite = true;
    let mut base_height_min = f64::INFINITY;
    let (mut force_sum, mut force_n) = (0.0, 0usize);
    let mut last_scan = None;
    for tick in 0..ticks {
        if let Err(e) = robot.advance() {
            tracing::warn!("simulation stopped: {e}");
            finite = false;
            break;
        }
        let truth = robot.truth();
        if let Some(o) = observer.as_deref_mut() {
            o.tick(&truth, &hold);
        }
        if tick + 1 == creep_from {
            p0 = truth.p_base_w;
        }
        if tick >= settle_ticks {
            let ground = spec.ground_height(truth.p_base_w[0], truth.p_base_w[1]);
            base_height_min = base_height_min.min(truth.p_base_w[2] - ground);
        }
        if tick >= window_start {
            let total: [f64; 3] = std::array::from_fn(|k| truth.foot_force_w.iter().map(|f| f[k]).sum());
            force_sum += (total[0] * total[0] + total[1] * total[1] + total[2] * total[2]).sqrt();
            force_n += 1;
        }
        if (tick + 1) % lidar_every == 0 {
            let scan = robot.lidar_scan();
            if let Some(o) = observer.as_deref_mut() {
                o.scan(&scan);
            }
            last_scan = Some(scan);
        }
    }
    let p1 = robot.truth().p_base_w;
    let scan = last_scan.unwrap_or_else(|| {
        let scan = robot.lidar_scan();
        if let Some(o) = observer {
            o.scan(&scan);
        }
        scan
    });
    Ok(SimReport {
        scenario: scenario_name.to_string(),
        seed,
        finite: finite && robot.world().is_finite(),
        base_height_min: if base_height_min.is_finite() { base_height_min } else { 0.0 },
        foot_force_sum_mean: if force_n > 0 { force_sum / force_n as f64 } else { 0.0 },
        weight: robot.world().robot_mass() * 9.81,
        lidar_points: scan.points_b.len(),
        lidar_rock_points: scan.rock_points(),
        slope_deg: spec.slope_rad.to_degrees(),
        base_drift_m: ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2)).sqrt(),
        sim_seconds: robot.world().time(),
        wall_seconds: started.elapsed().as_secs_f64(),
        recording: None,
    })
}

/// Runs `felis sim`.
pub fn run(args: Args) -> Result<()> {
    let report = match &args.record {
        None => stand(&args.world.scenario, args.world.seed, args.seconds)?,
        Some(dir) => {
            // A simulated clock outruns the disk: wait for room rather than drop (deterministic files).
            let opts = crate::record::RecorderOptions::blocking();
            let mut rec = super::record::SimRecording::start(dir, &args.world.scenario, args.world.seed, opts);
            let mut report = stand_observed(&args.world.scenario, args.world.seed, args.seconds, Some(&mut rec))?;
            report.recording = Some(rec.finish());
            report
        }
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "scenario {} seed {}: slope {:.1}°, stood {:.1} s ({:.2} s wall, {:.0}× real time)\n  \
             finite: {}, lowest base height {:.3} m, foot forces {:.1} N for a weight of {:.1} N, drift {:.3} m\n  \
             LiDAR: {} points in the last cloud, {} on the rock",
            report.scenario,
            report.seed,
            report.slope_deg,
            report.sim_seconds,
            report.wall_seconds,
            report.sim_seconds / report.wall_seconds.max(1e-9),
            report.finite,
            report.base_height_min,
            report.foot_force_sum_mean,
            report.weight,
            report.base_drift_m,
            report.lidar_points,
            report.lidar_rock_points
        );
        if let Some(r) = &report.recording {
            println!("  {}", super::record::describe(r));
        }
    }
    Ok(())
}
