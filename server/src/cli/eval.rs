//! `felis eval ...`: evaluates a shipped (or given) policy on the simulator and prints its figures.

use std::path::PathBuf;

use anyhow::{Context, Result};

use crate::eval::{locomotion, pedipulation};
use crate::policy::driver::LocomotionLayout;
use crate::policy::onnx::OnnxPolicy;
use crate::sim::scenario::assets_dir;

/// What to evaluate.
#[derive(clap::Subcommand)]
pub enum EvalTarget {
    /// Velocity tracking and falls on flat ground and an 8° slope.
    Locomotion(Args),
    /// Foot tracking along Algorithm-2 splines and static targets, waypoint errors, falls, pushes.
    Pedipulation(PedipulationArgs),
    /// Reaching goal poses with the navigation policy over the frozen locomotion policy.
    Navigation(NavigationArgs),
    /// The state estimator against the simulator's truth, standing and walking, flat and 8°.
    Estimator(EstimatorArgs),
}

/// Options of the estimator evaluation.
#[derive(clap::Args)]
pub struct EstimatorArgs {
    /// The locomotion policy that walks the robot (`--onnx`), episodes, seed, JSON.
    #[command(flatten)]
    pub common: Common,
    /// Estimator settings as TOML (`estimation::EstimatorConfig`; keys left out keep the defaults).
    #[arg(long, value_name = "FILE.toml")]
    pub estimator_config: Option<PathBuf>,
    /// Which state drives the policy: the estimate (default) or truth (the estimator then rides
    /// along open loop).
    #[arg(long, value_enum, default_value = "estimate")]
    pub drive: crate::estimation::StateSource,
}

/// What every evaluation takes.
#[derive(clap::Args)]
pub struct Common {
    /// Policy file (default: the shipped one).
    #[arg(long)]
    pub onnx: Option<PathBuf>,
    /// Episodes per terrain.
    #[arg(long, default_value_t = 50)]
    pub episodes: usize,
    /// Seed of the episodes' draws (commands, targets, goals, rocks, terrains).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of the navigation evaluation (flat and an 8° slope).
#[derive(clap::Args)]
pub struct NavigationArgs {
    #[command(flatten)]
    pub common: Common,
    /// Training config whose goal ranges, episode length and frozen locomotion policy the episodes use.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Bound on each velocity command instead of the config's `env.action_clip` (go2_rl_ws: 1.0);
    /// `felis mission` bounds them at `navigation_clip` (0.6).
    #[arg(long)]
    pub action_clip: Option<f64>,
}

/// Options of the pedipulation evaluation (every other episode with a rock).
#[derive(clap::Args)]
pub struct PedipulationArgs {
    #[command(flatten)]
    pub common: Common,
    /// Training config whose spline, rock and reward constants the episodes use.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Write every policy step of every episode (command, foot, rock in the command frame, force,
    /// base height) to this CSV file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
}

/// Options of the locomotion evaluation.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub common: Common,
    /// Observation layout of the file.
    #[arg(long, value_enum, default_value = "locomotion")]
    pub layout: LocomotionLayout,
}

/// Runs `felis eval ...`.
pub fn run(target: EvalTarget) -> Result<()> {
    match target {
        EvalTarget::Pedipulation(args) => pedipulation(args),
        EvalTarget::Navigation(args) => navigation(args),
        EvalTarget::Estimator(args) => estimator(args),
        EvalTarget::Locomotion(args) => {
            let path = args.common.onnx.unwrap_or_else(|| assets_dir().join("policies/locomotion.onnx"));
            let policy = OnnxPolicy::load(&path, args.layout.obs_dim(), 12)?;
            let report = locomotion::evaluate(&policy, args.layout, args.common.episodes, args.common.seed)?;
            if args.common.json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                for (name, t) in [("flat", &report.flat), ("slope 8°", &report.slope8), ("8°, ±1 commands", &report.slope8_saturated)] {
                    println!(
                        "{name:>15}: tracking error {:.3} m/s (mean command {:.2} m/s), yaw-rate error {:.3} rad/s, falls {:.1} %, beyond joint-monitor limits {:.1} % of {}",
                        t.tracking_error_mps,
                        t.mean_command_speed_mps,
                        t.yaw_rate_error_radps,
                        100.0 * t.fall_rate,
                        100.0 * t.joint_limit_rate,
                        t.episodes
                    );
                    for f in &t.falls {
                        println!(
                            "           fall: episode {} at {:.2} s, {:.2} s into command {} (before it {})",
                            f.episode,
                            f.t_s,
                            f.since_command_s,
                            command_text(f.command),
                            command_text(f.previous_command)
                        );
                    }
                }
            }
            Ok(())
        }
    }
}

fn pedipulation(args: PedipulationArgs) -> Result<()> {
    let path = args.common.onnx.unwrap_or_else(|| assets_dir().join("policies/pedipulation.onnx"));
    let policy = OnnxPolicy::load(&path, crate::policy::observation::PEDIPULATION_DIM, 12)?;
    let config_path = args.config.unwrap_or_else(|| assets_dir().join("train/pedipulation.toml"));
    let cfg: crate::train::pedipulation::PedipulationConfig = crate::train::config::load_toml(&config_path).map_err(anyhow::Error::msg)?;
    cfg.env.validate().map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    let (report, rows) = pedipulation::evaluate_traced(&policy, &std::sync::Arc::new(cfg), args.common.episodes, args.common.seed, args.trace.is_some())?;
    if let Some(file) = &args.trace {
        let mut w = csv::Writer::from_path(file).with_context(|| format!("writing {}", file.display()))?;
        for row in &rows {
            w.serialize(row)?;
        }
        w.flush()?;
        tracing::info!("{} steps traced into {}", rows.len(), file.display());
    }
    if args.common.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        for (name, t) in [("all", &report.all), ("flat", &report.flat), ("slope 10°", &report.slope10)] {
            let four = |w: [f64; 4], scale: f64, digits: usize| w.map(|v| format!("{:.digits$}", scale * v)).join("/");
            let (wp, wp_floor) = (four(t.waypoint_errors_m, 1.0, 3), four(t.waypoint_floors_m, 1.0, 3));
            let (wp_free, wp_rock, in_rock) = (four(t.waypoint_errors_free_m, 1.0, 3), four(t.waypoint_errors_rock_m, 1.0, 3), four(t.waypoints_in_rock_rate, 100.0, 0));
            let wp_rock_floor = four(t.waypoint_floors_rock_m, 1.0, 3);
            println!(
                "{name:>9}: foot error {:.3} m (reach floor {:.3} m), waypoints {wp} m (floors {wp_floor} m; free air {wp_free}, with the rock {wp_rock} (floors {wp_rock_floor}), the rock on the waypoint {in_rock} %), falls {:.1} %, joint-limit stops {:.1} % of {}, trunk or thigh on the rock {:.1} %, rock: peak force {:.1} N, displacement {:.3} m, touched {:.0} % of {}, base drift in the push {:.3} m and {:.1}°, foot up to {:.3} m (command {:.3} m)",
                t.foot_error_m,
                t.reach_floor_m,
                100.0 * t.fall_rate,
                100.0 * t.joint_limit_rate,
                t.episodes,
                100.0 * t.body_rock_rate,
                t.max_force_n,
                t.displacement_m,
                100.0 * t.touch_rate,
                t.rock_episodes,
                t.base_drift_m,
                t.base_yaw_change_deg,
                t.foot_height_m,
                t.command_height_m
            );
        }
    }
    Ok(())
}

fn navigation(args: NavigationArgs) -> Result<()> {
    anyhow::ensure!(args.common.episodes > 0, "--episodes must be at least 1");
    let path = args.common.onnx.unwrap_or_else(|| assets_dir().join("policies/navigation.onnx"));
    let policy = OnnxPolicy::load(&path, crate::policy::observation::NAVIGATION_DIM, crate::policy::navigation::ACT_DIM)?;
    let config_path = args.config.unwrap_or_else(|| assets_dir().join("train/navigation.toml"));
    let mut cfg: crate::train::navigation::NavigationConfig = crate::train::config::load_toml(&config_path).map_err(anyhow::Error::msg)?;
    if let Some(clip) = args.action_clip {
        cfg.env.action_clip = clip;
    }
    cfg.validate().map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    let report = crate::eval::navigation::evaluate(&policy, &std::sync::Arc::new(cfg), args.common.episodes, args.common.seed)?;
    if args.common.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        for (name, t) in [("all", &report.all), ("flat", &report.flat), ("slope 8°", &report.slope8)] {
            println!(
                "{name:>9}: success {:.1} % (0.10 m, 10°, stopped), position error {:.3} m, yaw error {:.2}°, time to goal {}, falls {:.1} % of {} (start distance {:.2} m)",
                100.0 * t.success_rate,
                t.position_error_m,
                t.yaw_error_deg,
                t.time_to_goal_s.map_or("-".to_string(), |s| format!("{s:.2} s")),
                100.0 * t.fall_rate,
                t.episodes,
                t.start_distance_m
            );
            for f in &t.falls {
                println!(
                    "           fall: episode {} at {:.2} s under command {} (a step before {}), fastest commanded {:.2} m/s{}",
                    f.episode,
                    f.t_s,
                    command_text(f.command),
                    command_text(f.previous_command),
                    f.max_command_speed_mps,
                    f.uphill_b_deg.map_or(String::new(), |a| format!(", uphill at {a:+.0}° from the heading"))
                );
            }
        }
    }
    Ok(())
}

fn estimator(args: EstimatorArgs) -> Result<()> {
    anyhow::ensure!(args.common.episodes > 0, "--episodes must be at least 1");
    let path = args.common.onnx.unwrap_or_else(|| assets_dir().join("policies/locomotion.onnx"));
    let policy = OnnxPolicy::load(&path, crate::policy::observation::LOCOMOTION_DIM, 12)?;
    let cfg = match &args.estimator_config {
        Some(p) => crate::estimation::EstimatorConfig::load(p)?,
        None => crate::estimation::EstimatorConfig::default(),
    };
    let report = crate::eval::estimator::evaluate(&policy, &cfg, args.common.episodes, args.common.seed, args.drive)?;
    if args.common.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    for (name, t) in [("flat", &report.flat), ("slope 8°", &report.slope8)] {
        for (mode, f) in [("standing", &t.standing), ("walking", &t.walking)] {
            println!(
                "{name:>9} {mode:>8}: velocity RMSE {:.3} m/s, height RMSE {:.4} m, yaw drift {:.2}°/min, vertical drift {:.3} m/min, position drift {} % of {:.1} m, contact F1 {:.3} (delay {} ms)",
                f.velocity_rmse_mps,
                f.height_rmse_m,
                f.yaw_drift_deg_per_min,
                f.vertical_drift_m_per_min,
                f.position_drift_pct_of_distance.map_or("-".into(), |v| format!("{v:.2}")),
                f.distance_m,
                f.contact_f1,
                f.contact_delay_ms.map_or("-".into(), |v| format!("{v:.1}")),
            );
        }
        println!("{name:>9}: update {:.2} µs (p99 {:.2} µs), falls {} and diverged {} of {}", t.update_us, t.update_us_p99, t.falls, t.diverged, t.episodes);
    }
    Ok(())
}

/// A velocity command (v_x, v_y m/s, ω_z rad/s) for the text reports.
fn command_text(v: [f64; 3]) -> String {
    format!("({:+.2}, {:+.2}, {:+.2})", v[0], v[1], v[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_navigation_command_bound_that_is_not_positive_is_refused_before_any_episode() {
        let args = |clip| NavigationArgs { common: Common { episodes: 1, seed: 0, onnx: None, json: true }, config: None, action_clip: Some(clip) };
        for clip in [0.0, -0.6, f64::NAN] {
            let e = navigation(args(clip)).unwrap_err().to_string();
            assert!(e.contains("action_clip"), "{clip}: {e}");
        }
    }
}
