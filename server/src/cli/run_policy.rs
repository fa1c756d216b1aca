//! `felis run-policy --onnx FILE`: sim-to-sim — drives the simulated Go2 with any Isaac Lab Go2
//! locomotion export at a fixed velocity command and reports how it behaves in our MuJoCo world.

use std::path::PathBuf;

use anyhow::Result;
use serde::Serialize;

use crate::eval::locomotion::has_fallen;
use crate::go2;
use crate::policy::driver::{LocomotionDriver, LocomotionLayout};
use crate::policy::onnx::OnnxPolicy;
use crate::sim::scenario::WorldSpec;
use crate::sim::World;

/// Options.
#[derive(clap::Args)]
pub struct Args {
    /// The ONNX export.
    #[arg(long)]
    pub onnx: PathBuf,
    /// Its observation layout (default: by input width, 45 → legacy45, 49 → locomotion).
    #[arg(long, value_enum)]
    pub layout: Option<LocomotionLayout>,
    /// Forward velocity command, m/s.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub vx: f64,
    /// Lateral velocity command, m/s.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub vy: f64,
    /// Yaw-rate command, rad/s.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub wz: f64,
    /// Terrain slope, degrees (uphill along +x).
    #[arg(long, default_value_t = 0.0)]
    pub slope_deg: f64,
    /// Seconds to run.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// What happened.
#[derive(Debug, Serialize)]
pub struct RunReport {
    /// Policy file.
    pub onnx: String,
    /// Layout used.
    pub layout: LocomotionLayout,
    /// Command.
    pub command: [f64; 3],
    /// Walks (no fall, moved), stumbles (no fall, tracking error > 0.3 m/s) or falls.
    pub verdict: &'static str,
    /// Time of the fall, s.
    pub fell_at_s: Option<f64>,
    /// Mean base velocity after 1 s, base frame.
    pub mean_velocity: [f64; 3],
    /// Mean ‖v_xy − v*_xy‖ after 1 s, m/s.
    pub tracking_error_mps: f64,
    /// Horizontal distance covered, m.
    pub distance_m: f64,
    /// Lowest base height over the terrain, m.
    pub min_base_height_m: f64,
}

/// Runs the policy.
pub fn run(args: Args) -> Result<()> {
    let layout = match args.layout {
        Some(l) => l,
        None => {
            let probe = OnnxPolicy::load(&args.onnx, 45, 12).map(|_| LocomotionLayout::Legacy45);
            probe.unwrap_or(LocomotionLayout::Locomotion)
        }
    };
    let policy = OnnxPolicy::load(&args.onnx, layout.obs_dim(), 12)?;
    let mut spec = WorldSpec::flat();
    spec.slope_rad = args.slope_deg.to_radians();
    let mut world = World::new(spec)?;
    let mut driver = LocomotionDriver::new(layout);
    let cmd = [args.vx, args.vy, args.wz];
    let steps = (args.seconds / go2::POLICY_DT).round() as usize;
    let settle = (1.0 / go2::POLICY_DT) as usize;
    let p0 = world.truth().p_base_w;
    let (mut v_sum, mut err_sum, mut n) = ([0.0; 3], 0.0, 0usize);
    let mut min_h = f64::INFINITY;
    let mut fell_at_s = None;
    for k in 0..steps {
        let low = driver.act(&policy, &crate::sim::robot::base_state(&world, &world.truth()), &cmd)?;
        world.set_command(&low)?;
        for _ in 0..go2::POLICY_DECIMATION {
            world.step();
        }
        let t = world.truth();
        min_h = min_h.min(t.p_base_w[2] - world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]));
        if has_fallen(&world) {
            fell_at_s = Some(world.time());
            break;
        }
        if k >= settle {
            for i in 0..3 {
                v_sum[i] += if i < 2 { t.v_base_b[i] } else { t.w_base_b[2] };
            }
            err_sum += ((t.v_base_b[0] - cmd[0]).powi(2) + (t.v_base_b[1] - cmd[1]).powi(2)).sqrt();
            n += 1;
        }
    }
    let p1 = world.truth().p_base_w;
    let nf = n.max(1) as f64;
    let tracking_error_mps = err_sum / nf;
    let verdict = if fell_at_s.is_some() { "falls" } else if tracking_error_mps > 0.3 { "stumbles" } else { "walks" };
    let report = RunReport {
        onnx: args.onnx.display().to_string(),
        layout,
        command: cmd,
        verdict,
        fell_at_s,
        mean_velocity: v_sum.map(|v| v / nf),
        tracking_error_mps,
        distance_m: ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2)).sqrt(),
        min_base_height_m: min_h,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "{} ({:?}) at command {:?}: {} — mean velocity ({:.2}, {:.2}, {:.2}), tracking error {:.2} m/s, {:.2} m covered, lowest base {:.3} m{}",
            report.onnx,
            layout,
            cmd,
            verdict,
            report.mean_velocity[0],
            report.mean_velocity[1],
            report.mean_velocity[2],
            tracking_error_mps,
            report.distance_m,
            min_h,
            fell_at_s.map(|t| format!(", fell at {t:.2} s")).unwrap_or_default()
        );
    }
    Ok(())
}
