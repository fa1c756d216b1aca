//! Navigation evaluation (issue 8, paper V "Testing": the real robot reached its goal poses with a
//! mean 0.12 m / 16.37° error): episodes of the navigation task's length with goals drawn from the
//! training ranges (x, y ∈ [−3, 3] m around the start, heading ∈ [−π, π)), the navigation policy
//! driving the frozen locomotion policy, noise-free and without randomisation, on flat ground and on
//! an 8° slope.
//!
//! Figures (means over episodes unless said): `position_error_m` and `yaw_error_deg` at the end of
//! the episode; `success_rate`: the share of episodes that end within [`SUCCESS_POSITION_M`] and
//! [`SUCCESS_YAW_DEG`] of the goal and stopped (planar speed under [`STOPPED_SPEED_MPS`], yaw rate
//! under [`STOPPED_YAW_RATE_RADPS`]); `time_to_goal_s`: over the successful episodes, the first time
//! the base was within both thresholds; `fall_rate`; `falls`: each fall with its time, the velocity
//! commands before it and the slope's direction seen from the base (to tell which commands topple the
//! locomotion policy beneath).

use std::sync::Arc;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::policy::onnx::OnnxPolicy;
use crate::train::env::Task;
use crate::train::navigation::{NavigationConfig, NavigationError, NavigationTask};

/// Success radius, m.
pub const SUCCESS_POSITION_M: f64 = 0.10;
/// Success heading tolerance, degrees.
pub const SUCCESS_YAW_DEG: f64 = 10.0;
/// Below this planar speed the base counts as stopped, m/s.
pub const STOPPED_SPEED_MPS: f64 = 0.10;
/// Below this yaw rate the base counts as stopped, rad/s.
pub const STOPPED_YAW_RATE_RADPS: f64 = 0.20;

/// What can stop an evaluation.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The env could not be built.
    #[error(transparent)]
    Navigation(#[from] NavigationError),
    /// The navigation policy failed to run.
    #[error(transparent)]
    Policy(#[from] crate::policy::onnx::PolicyError),
}

/// Figures of one terrain (or of all).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TerrainEval {
    /// Share of episodes ending at the goal (0.10 m, 10°) and stopped.
    pub success_rate: f64,
    /// Planar distance to the goal at the end, m.
    pub position_error_m: f64,
    /// |heading error| at the end, degrees.
    pub yaw_error_deg: f64,
    /// First time within both thresholds, over the successful episodes, s (null without one).
    pub time_to_goal_s: Option<f64>,
    /// Share of episodes that fell.
    pub fall_rate: f64,
    /// Mean start distance to the goal, m (context).
    pub start_distance_m: f64,
    /// Episodes run.
    pub episodes: usize,
    /// Each fall (none in the all-terrain figures, which would repeat them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub falls: Vec<NavigationFall>,
}

/// One fall of an evaluation episode.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct NavigationFall {
    /// Episode index within its terrain.
    pub episode: usize,
    /// Time since the episode start, s.
    pub t_s: f64,
    /// The velocity command in force (v_x, v_y m/s, ω_z rad/s, base frame) and the one a navigation
    /// step before it.
    pub command: [f64; 3],
    pub previous_command: [f64; 3],
    /// The largest commanded planar speed of the episode up to the fall, m/s.
    pub max_command_speed_mps: f64,
    /// The uphill direction in the base's heading frame at the fall, degrees (0: facing uphill, 90:
    /// uphill on the left); null on flat ground.
    pub uphill_b_deg: Option<f64>,
}

/// The whole evaluation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct NavigationEval {
    /// All episodes together.
    #[serde(flatten)]
    pub all: TerrainEval,
    /// Flat ground.
    pub flat: TerrainEval,
    /// 8° slope, random direction per episode.
    pub slope8: TerrainEval,
}

/// One episode's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeOutcome {
    /// Final planar distance, m.
    pub position_error_m: f64,
    /// Final |heading error|, rad.
    pub yaw_error_rad: f64,
    /// Stopped at the end.
    pub stopped: bool,
    /// First time within both thresholds, s.
    pub reached_s: Option<f64>,
    /// Start distance, m.
    pub start_distance_m: f64,
    /// The fall, if the episode fell.
    pub fall: Option<NavigationFall>,
}

impl EpisodeOutcome {
    /// Fell.
    pub fn fell(&self) -> bool {
        self.fall.is_some()
    }

    /// Within 0.10 m and 10° at the end, stopped, not fallen.
    pub fn success(&self) -> bool {
        !self.fell() && self.stopped && within(self.position_error_m, self.yaw_error_rad)
    }
}

fn within(d: f64, yaw: f64) -> bool {
    d <= SUCCESS_POSITION_M && yaw.abs() <= SUCCESS_YAW_DEG.to_radians()
}

/// The figures of a set of outcomes.
pub fn summarise(results: &[EpisodeOutcome]) -> TerrainEval {
    let n = results.len().max(1) as f64;
    let ok: Vec<&EpisodeOutcome> = results.iter().filter(|r| r.success()).collect();
    let times: Vec<f64> = ok.iter().filter_map(|r| r.reached_s).collect();
    TerrainEval {
        success_rate: ok.len() as f64 / n,
        position_error_m: results.iter().map(|r| r.position_error_m).sum::<f64>() / n,
        yaw_error_deg: results.iter().map(|r| r.yaw_error_rad.abs().to_degrees()).sum::<f64>() / n,
        time_to_goal_s: (!times.is_empty()).then(|| times.iter().sum::<f64>() / times.len() as f64),
        fall_rate: results.iter().filter(|r| r.fell()).count() as f64 / n,
        start_distance_m: results.iter().map(|r| r.start_distance_m).sum::<f64>() / n,
        episodes: results.len(),
        falls: results.iter().filter_map(|r| r.fall).collect(),
    }
}

/// Episode `index` on `slope_deg` terrain with the goal drawn from the config's ranges by `seed`.
pub fn episode(nav: &OnnxPolicy, loco: &Arc<OnnxPolicy>, cfg: &Arc<NavigationConfig>, slope_deg: f64, index: usize, seed: u64) -> Result<EpisodeOutcome, EvalError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let slope_dir = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let mut task = NavigationTask::new(cfg.clone(), loco.clone(), slope_deg.to_radians(), slope_dir)?;
    task.randomize = false;
    task.noiseless = true;
    task.reset(&mut rng);
    let pc0 = task.pose_command();
    let steps = (cfg.env.rollout.episode_s / crate::policy::navigation::DT).round() as usize;
    let mut obs = vec![0.0f32; task.obs_dim()];
    let mut terms = vec![0.0f32; task.term_names().len()];
    let mut out = EpisodeOutcome {
        position_error_m: pc0[0].hypot(pc0[1]),
        yaw_error_rad: pc0[3],
        stopped: false,
        reached_s: None,
        start_distance_m: pc0[0].hypot(pc0[1]),
        fall: None,
    };
    let mut max_speed: f64 = 0.0;
    for _ in 0..steps {
        task.observe(&mut obs);
        let action = nav.run(&obs)?;
        let previous_command = task.cmd;
        let r = task.step(&action, &mut rng, &mut terms);
        max_speed = max_speed.max(task.cmd[0].hypot(task.cmd[1]));
        if r.terminated {
            let uphill_b_deg = (slope_deg != 0.0).then(|| crate::sim::scenario::wrap_angle(slope_dir - task.yaw()).to_degrees());
            out.fall = Some(NavigationFall { episode: index, t_s: task.time_s(), command: task.cmd, previous_command, max_command_speed_mps: max_speed, uphill_b_deg });
            break;
        }
        let pc = task.pose_command();
        let d = pc[0].hypot(pc[1]);
        if out.reached_s.is_none() && within(d, pc[3]) {
            out.reached_s = Some(task.time_s());
        }
        out.position_error_m = d;
        out.yaw_error_rad = pc[3];
    }
    let t = task.world().truth();
    out.stopped = t.v_base_b[0].hypot(t.v_base_b[1]) < STOPPED_SPEED_MPS && t.w_base_b[2].abs() < STOPPED_YAW_RATE_RADPS;
    Ok(out)
}

fn terrain(nav: &OnnxPolicy, loco: &Arc<OnnxPolicy>, cfg: &Arc<NavigationConfig>, slope_deg: f64, episodes: usize, seed: u64) -> Result<Vec<EpisodeOutcome>, EvalError> {
    (0..episodes).into_par_iter().map(|i| episode(nav, loco, cfg, slope_deg, i, seed.wrapping_mul(1000).wrapping_add(i as u64))).collect()
}

/// Runs `episodes` episodes on each terrain.
pub fn evaluate(nav: &OnnxPolicy, cfg: &Arc<NavigationConfig>, episodes: usize, seed: u64) -> Result<NavigationEval, EvalError> {
    let loco = Arc::new(cfg.locomotion.load().map_err(NavigationError::from)?);
    let flat = terrain(nav, &loco, cfg, 0.0, episodes, seed)?;
    let slope = terrain(nav, &loco, cfg, 8.0, episodes, seed + 1)?;
    let all: Vec<EpisodeOutcome> = flat.iter().chain(&slope).copied().collect();
    let mut all = summarise(&all);
    all.falls.clear();
    Ok(NavigationEval { all, flat: summarise(&flat), slope8: summarise(&slope) })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(d: f64, yaw_deg: f64, stopped: bool, reached: Option<f64>, fell: bool) -> EpisodeOutcome {
        let fall = fell.then_some(NavigationFall { episode: 3, t_s: 1.0, command: [1.0, 1.0, 0.0], previous_command: [1.0, 0.9, 0.0], max_command_speed_mps: 1.41, uphill_b_deg: Some(90.0) });
        EpisodeOutcome { position_error_m: d, yaw_error_rad: yaw_deg.to_radians(), stopped, reached_s: reached, start_distance_m: 2.0, fall }
    }

    #[test]
    fn success_needs_position_heading_and_a_stop() {
        assert!(outcome(0.08, -9.0, true, Some(3.0), false).success());
        assert!(!outcome(0.12, 0.0, true, Some(3.0), false).success(), "too far");
        assert!(!outcome(0.05, 11.0, true, Some(3.0), false).success(), "heading off");
        assert!(!outcome(0.05, 1.0, false, Some(3.0), false).success(), "still moving");
        assert!(!outcome(0.05, 1.0, true, Some(3.0), true).success(), "fell");
    }

    #[test]
    fn summary_by_hand() {
        let r = [
            outcome(0.04, 2.0, true, Some(4.0), false),
            outcome(0.06, -4.0, true, Some(6.0), false),
            outcome(1.0, 30.0, false, None, false),
            outcome(0.5, 10.0, false, None, true),
        ];
        let s = summarise(&r);
        assert_eq!(s.success_rate, 0.5);
        assert!((s.position_error_m - 1.6 / 4.0).abs() < 1e-12);
        assert!((s.yaw_error_deg - 46.0 / 4.0).abs() < 1e-9);
        assert_eq!(s.time_to_goal_s, Some(5.0));
        assert_eq!(s.fall_rate, 0.25);
        assert_eq!(s.falls.len(), 1);
        assert_eq!(s.falls[0].episode, 3);
        assert_eq!(summarise(&r[2..]).time_to_goal_s, None);
    }
}
