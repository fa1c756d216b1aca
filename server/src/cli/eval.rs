//! `felis eval ...`: evaluates a shipped (or given) policy on the simulator and prints its figures.

use std::path::PathBuf;

use anyhow::Result;

use crate::eval::locomotion;
use crate::policy::driver::LocomotionLayout;
use crate::policy::onnx::OnnxPolicy;
use crate::sim::scenario::assets_dir;

/// What to evaluate.
#[derive(clap::Subcommand)]
pub enum EvalTarget {
    /// Velocity tracking and falls on flat ground and an 8° slope.
    Locomotion(Args),
}

/// Options of an evaluation.
#[derive(clap::Args)]
pub struct Args {
    /// Policy file (default: the shipped one).
    #[arg(long)]
    pub onnx: Option<PathBuf>,
    /// Observation layout of the file.
    #[arg(long, value_enum, default_value = "locomotion")]
    pub layout: LocomotionLayout,
    /// Episodes per terrain.
    #[arg(long, default_value_t = 50)]
    pub episodes: usize,
    /// Seed of the commands and terrains.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `felis eval ...`.
pub fn run(target: EvalTarget) -> Result<()> {
    match target {
        EvalTarget::Locomotion(args) => {
            let path = args.onnx.unwrap_or_else(|| assets_dir().join("policies/locomotion.onnx"));
            let policy = OnnxPolicy::load(&path, args.layout.obs_dim(), 12)?;
            let report = locomotion::evaluate(&policy, args.layout, args.episodes, args.seed)?;
            if args.json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                for (name, t) in [("flat", &report.flat), ("slope 8°", &report.slope8)] {
                    println!(
                        "{name:>9}: tracking error {:.3} m/s (mean command {:.2} m/s), yaw-rate error {:.3} rad/s, falls {:.1} % of {}",
                        t.tracking_error_mps,
                        t.mean_command_speed_mps,
                        t.yaw_rate_error_radps,
                        100.0 * t.fall_rate,
                        t.episodes
                    );
                }
            }
            Ok(())
        }
    }
}
