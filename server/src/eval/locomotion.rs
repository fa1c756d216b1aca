//! Locomotion evaluation (issue "Policies I"): episodes of 20 s with random commands from the paper's
//! ranges (v_x, v_y ∈ [−1, 1] m/s, ω_z ∈ [−1, 1] rad/s) resampled every 5 s, on flat ground and on an
//! 8° slope; tracking error = mean ‖v_xy − v*_xy‖ after 1 s of settling on each command.
//! A third set, `slope8_saturated`, runs the same 8° episodes with every command at the corners of
//! those ranges (each of v_x, v_y, ω_z at ±1), the first from a standstill: what the navigation
//! policy, clipped at go2_rl_ws' ±1, sends when a goal is far (issue 8).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::go2;
use crate::policy::driver::{LocomotionDriver, LocomotionLayout};
use crate::policy::onnx::OnnxPolicy;
use crate::sim::scenario::WorldSpec;
use crate::sim::{SimError, World};

/// Figures of one terrain.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TerrainEval {
    /// Mean ‖v_xy − v*_xy‖ over settled samples, m/s.
    pub tracking_error_mps: f64,
    /// Mean |ω_z − ω*_z| over settled samples, rad/s.
    pub yaw_rate_error_radps: f64,
    /// Fraction of episodes that fell.
    pub fall_rate: f64,
    /// Fraction of episodes in which a joint left the robot's monitor limits at some point (the
    /// deployed controller would have gone to EmergencySitting; the episode goes on here).
    pub joint_limit_rate: f64,
    /// Episodes run.
    pub episodes: usize,
    /// Mean commanded planar speed, m/s (context for the error).
    pub mean_command_speed_mps: f64,
    /// Every fall: when, and under which command (to tell command jumps from steady gaits).
    pub falls: Vec<Fall>,
}

/// One fall of an evaluation episode.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Fall {
    /// Episode index within its terrain.
    pub episode: usize,
    /// Time since the episode start, s.
    pub t_s: f64,
    /// Time since the command in force was drawn, s.
    pub since_command_s: f64,
    /// The command in force (v_x, v_y m/s, ω_z rad/s), and the one before it.
    pub command: [f64; 3],
    pub previous_command: [f64; 3],
}

/// The whole evaluation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct LocomotionEval {
    /// Flat ground.
    pub flat: TerrainEval,
    /// 8° slope, random direction per episode.
    pub slope8: TerrainEval,
    /// The 8° slope under saturated commands only (every component at ±1).
    pub slope8_saturated: TerrainEval,
}

/// How an episode draws its commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandDraw {
    /// Each component uniform in [−1, 1].
    Uniform,
    /// Each component at −1 or +1 (signs at random).
    Saturated,
}

/// Episode length, s.
pub const EPISODE_S: f64 = 20.0;
/// Command period, s.
pub const COMMAND_S: f64 = 5.0;
/// Settling time after each new command, s.
pub const SETTLE_S: f64 = 1.0;

struct EpisodeResult {
    lin_err_sum: f64,
    yaw_err_sum: f64,
    samples: usize,
    cmd_speed_sum: f64,
    fell: bool,
    limit: bool,
    fall: Option<Fall>,
}

/// A fall: a trunk/hip/thigh contact, the trunk below 12 cm or tilted past ~72°.
pub fn has_fallen(world: &World) -> bool {
    crate::sim::fall::fallen(world, &world.truth())
}

fn episode(policy: &OnnxPolicy, layout: LocomotionLayout, slope_deg: f64, draw: CommandDraw, seed: u64, index: usize) -> Result<EpisodeResult, SimError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut spec = WorldSpec::flat();
    spec.slope_rad = slope_deg.to_radians();
    spec.slope_dir_rad = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    spec.robot_yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let mut world = World::new(spec)?;
    let mut driver = LocomotionDriver::new(layout);
    let steps = (EPISODE_S / go2::POLICY_DT).round() as usize;
    let per_cmd = (COMMAND_S / go2::POLICY_DT).round() as usize;
    let settle = (SETTLE_S / go2::POLICY_DT).round() as usize;
    let (mut cmd, mut previous) = ([0.0; 3], [0.0; 3]);
    let mut r = EpisodeResult { lin_err_sum: 0.0, yaw_err_sum: 0.0, samples: 0, cmd_speed_sum: 0.0, fell: false, limit: false, fall: None };
    for k in 0..steps {
        if k % per_cmd == 0 {
            previous = cmd;
            cmd = match draw {
                CommandDraw::Uniform => [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)],
                CommandDraw::Saturated => crate::train::locomotion::saturated_command([[-1.0, 1.0]; 3], rng.random()),
            };
        }
        match driver.act(policy, &crate::sim::robot::base_state(&world, &world.truth()), &cmd) {
            Ok(low) => world.set_command(&low)?,
            Err(e) => {
                tracing::warn!("policy step failed: {e}");
                r.fell = true;
                break;
            }
        }
        for _ in 0..go2::POLICY_DECIMATION {
            world.step();
        }
        r.limit |= crate::train::legged::beyond_monitor_limits(&world.truth());
        if has_fallen(&world) {
            r.fell = true;
            let dt = go2::POLICY_DT;
            r.fall = Some(Fall { episode: index, t_s: (k + 1) as f64 * dt, since_command_s: (k % per_cmd + 1) as f64 * dt, command: cmd, previous_command: previous });
            break;
        }
        if k % per_cmd >= settle {
            let t = world.truth();
            r.lin_err_sum += ((t.v_base_b[0] - cmd[0]).powi(2) + (t.v_base_b[1] - cmd[1]).powi(2)).sqrt();
            r.yaw_err_sum += (t.w_base_b[2] - cmd[2]).abs();
            r.cmd_speed_sum += (cmd[0] * cmd[0] + cmd[1] * cmd[1]).sqrt();
            r.samples += 1;
        }
    }
    Ok(r)
}

fn terrain(policy: &OnnxPolicy, layout: LocomotionLayout, slope_deg: f64, draw: CommandDraw, episodes: usize, seed: u64) -> Result<TerrainEval, SimError> {
    let results: Vec<EpisodeResult> = (0..episodes)
        .into_par_iter()
        .map(|i| episode(policy, layout, slope_deg, draw, seed.wrapping_mul(1000).wrapping_add(i as u64), i))
        .collect::<Result<_, _>>()?;
    let samples: usize = results.iter().map(|r| r.samples).sum::<usize>().max(1);
    Ok(TerrainEval {
        tracking_error_mps: results.iter().map(|r| r.lin_err_sum).sum::<f64>() / samples as f64,
        yaw_rate_error_radps: results.iter().map(|r| r.yaw_err_sum).sum::<f64>() / samples as f64,
        fall_rate: results.iter().filter(|r| r.fell).count() as f64 / episodes.max(1) as f64,
        joint_limit_rate: results.iter().filter(|r| r.limit).count() as f64 / episodes.max(1) as f64,
        episodes,
        mean_command_speed_mps: results.iter().map(|r| r.cmd_speed_sum).sum::<f64>() / samples as f64,
        falls: results.iter().filter_map(|r| r.fall.clone()).collect(),
    })
}

/// Runs `episodes` episodes on each terrain.
pub fn evaluate(policy: &OnnxPolicy, layout: LocomotionLayout, episodes: usize, seed: u64) -> Result<LocomotionEval, SimError> {
    Ok(LocomotionEval {
        flat: terrain(policy, layout, 0.0, CommandDraw::Uniform, episodes, seed)?,
        slope8: terrain(policy, layout, 8.0, CommandDraw::Uniform, episodes, seed + 1)?,
        slope8_saturated: terrain(policy, layout, 8.0, CommandDraw::Saturated, episodes, seed + 1)?,
    })
}
