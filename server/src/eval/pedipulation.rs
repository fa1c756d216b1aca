//! Pedipulation evaluation (issue "Policies II", paper Table III): each episode holds home, follows
//! an Algorithm-2 spline (home → random push point → offset → home, T = 4 s), returns home and holds
//! a random static target, on flat ground and on a 10° slope; every other episode has a rock where
//! Algorithm 1 puts it (its centre at p_ee,d in the base frame, off by a navigation error), and there
//! the push point is the rock's surface facing the foot once the base has settled on three legs (the
//! contact point as the mission takes it), so the push meets the rock.
//!
//! The commands are ones the foot can reach from where the trunk has settled on three legs: home,
//! the static target and a free push point are raised onto the terrain under them where they lie
//! lower (z = 0 is the terrain under the base, and the foot's centre rides a sphere's radius above
//! the terrain under the foot, higher than that on half the slope's directions), and a free push
//! point (no rock) is drawn from the command box until it and its offset point lie in the leg's
//! reach ([`PedipulationTask::free_push_in_reach`]). The static target is still drawn from the paper's box, unchecked; its
//! floor counts whatever part of it lies out of reach. The rock episodes' push point is the
//! rock's (its height counted from the rock's ground, [`ContactHeight::OnRock`]), and its offset
//! point may lie out of reach: those floors stay in the figures.
//!
//! Figures: `foot_error_m` is the mean foot–command distance, sampled through the spline and from
//! 0.5 s into each static hold (the foot needs that long to cross to a new target);
//! `waypoint_errors_m` is, for WP0..WP3 (the clamped waypoints the policy is commanded), the
//! minimum distance the foot came to it during the spline, as the paper's Table III measures it;
//! `max_force_n` and `displacement_m` are the peak FR-leg/rock force (over every 5 ms physics step,
//! as the missions take it) and the rock's planar travel from the start of the spline (after it
//! settled) to the end of the episode. `reach_floor_m` and `waypoint_floors_m` are the same means
//! for the least error any policy could have had: each command's distance to where the front-right
//! foot can be with the trunk where it was (`go2::reach`, inside the monitor's hard limits, the
//! foot's centre a sphere's radius above the terrain).

use std::sync::Arc;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::affordance::spline::PushSpline;
use crate::go2;
use crate::go2::reach::FrontRightReach;
use crate::policy::foot_target::{self, COMMAND_BOX, PAPER_BOX};
use crate::policy::onnx::OnnxPolicy;
use crate::train::env::Task;
use crate::train::pedipulation::{rock, ContactHeight, PedipulationConfig, PedipulationTask, Segment};

/// What can stop an evaluation.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The world could not be built.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// The policy failed to run.
    #[error(transparent)]
    Policy(#[from] crate::policy::onnx::PolicyError),
    /// The spline was refused.
    #[error(transparent)]
    Spline(#[from] crate::affordance::spline::SplineError),
}

/// Home hold at the start, s.
pub const START_HOLD_S: f64 = 1.0;
/// Home hold after the spline, s.
pub const RETURN_HOLD_S: f64 = 0.5;
/// Static target hold, s.
pub const STATIC_HOLD_S: f64 = 3.0;
/// Settling time excluded at the start of each hold, s.
pub const SETTLE_S: f64 = 0.5;
/// Rock placement error around Algorithm 1's p_ee,d, each planar axis, m (the navigation
/// policy's flat-ground position error is about 0.05 m).
pub const ROCK_PLACEMENT_ERROR_M: f64 = 0.05;
/// Push-point height range, m (below the spline's δ_h cap).
pub const PUSH_Z_M: [f64; 2] = [0.02, 0.075];

/// Figures of one terrain (or of all).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TerrainEval {
    /// Mean foot–command distance, m.
    pub foot_error_m: f64,
    /// Minimum foot distance to WP0..WP3 during the spline, mean over episodes, m.
    pub waypoint_errors_m: [f64; 4],
    /// The same over the episodes without a rock, m.
    pub waypoint_errors_free_m: [f64; 4],
    /// The same over the episodes with a rock, m.
    pub waypoint_errors_rock_m: [f64; 4],
    /// Of the rock episodes, the share in which each waypoint lay inside the rock's outline when the
    /// foot came closest to it (the rock stood where the foot was sent).
    pub waypoints_in_rock_rate: [f64; 4],
    /// The least `foot_error_m` any policy could have had with the trunk where it was: each
    /// command's distance to the front-right foot's reachable set (`go2::reach`), same samples, m.
    pub reach_floor_m: f64,
    /// The same for `waypoint_errors_m`: per episode the least, over the spline, of each waypoint's
    /// distance to the reachable set, mean over episodes, m.
    pub waypoint_floors_m: [f64; 4],
    /// The same over the episodes with a rock (the rock is not in the reachable set: it counts the
    /// leg and the terrain only), m.
    pub waypoint_floors_rock_m: [f64; 4],
    /// Fraction of episodes that fell.
    pub fall_rate: f64,
    /// Fraction of episodes in which the trunk, a hip or a thigh touched the rock (training ends an
    /// episode there; the robot still stands, so the evaluation goes on; not a fall).
    pub body_rock_rate: f64,
    /// Fraction of episodes in which a joint left the robot's monitor limits (the deployed
    /// controller would have gone to EmergencySitting; the episode ends there).
    pub joint_limit_rate: f64,
    /// Peak FR-leg/rock force over every physics step, mean over rock episodes, N.
    pub max_force_n: f64,
    /// Rock planar displacement, mean over rock episodes, m.
    pub displacement_m: f64,
    /// Share of rock episodes whose peak force passed the paper's 25 N touch threshold.
    pub touch_rate: f64,
    /// How far the base moved horizontally from where it stood when the spline began, at the most
    /// during the spline, mean over episodes, m (the push only reaches a rock the base stays at).
    pub base_drift_m: f64,
    /// How far the base turned from its heading when the spline began, at the most during the
    /// spline, mean over episodes, degrees (a base that yaws swings a push point held in the world
    /// toward the body, where the command box clamps it: the foot then passes beside the rock).
    pub base_yaw_change_deg: f64,
    /// Highest the front-right foot's centre rose above the terrain under it during the spline, mean
    /// over episodes, m (the foot sphere's radius, 0.022 m, when it never leaves the ground); beside
    /// `command_height_m`, the spline's own peak, it shows whether the foot lifts or slides.
    pub foot_height_m: f64,
    /// Highest command z during the spline (Algorithm 2 caps it at δ_h = 0.075 m), mean, m.
    pub command_height_m: f64,
    /// Episodes run (of them with a rock).
    pub episodes: usize,
    /// Episodes with a rock.
    pub rock_episodes: usize,
}

/// The whole evaluation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PedipulationEval {
    /// All episodes together.
    #[serde(flatten)]
    pub all: TerrainEval,
    /// Flat ground.
    pub flat: TerrainEval,
    /// 10° slope, random direction per episode.
    pub slope10: TerrainEval,
}

/// One policy step of an episode, for `--trace` (the command frame of `policy::foot_target`).
#[derive(Debug, Clone, Serialize)]
pub struct TraceRow {
    /// Terrain slope, degrees.
    pub slope_deg: f64,
    /// Episode index within its terrain.
    pub episode: usize,
    /// The episode has a rock.
    pub rock: bool,
    /// Time since the episode start, s.
    pub t_s: f64,
    /// Segment running: "start", "spline", "home", "static".
    pub segment: &'static str,
    /// Command (clamped), m.
    pub target_x: f64,
    pub target_y: f64,
    pub target_z: f64,
    /// Front-right foot centre, m.
    pub foot_x: f64,
    pub foot_y: f64,
    pub foot_z: f64,
    /// Rock centroid (NaN without a rock), m.
    pub rock_x: f64,
    pub rock_y: f64,
    pub rock_z: f64,
    /// FR lower leg / rock contact force, N.
    pub fr_rock_force_n: f64,
    /// Base height over the terrain under it, m.
    pub base_height_m: f64,
}

struct EpisodeResult {
    trace: Vec<TraceRow>,
    err_sum: f64,
    floor_sum: f64,
    samples: usize,
    wp_min: [f64; 4],
    wp_floor_min: [f64; 4],
    fell: bool,
    limit: bool,
    /// The trunk, a hip or a thigh touched the rock at some step.
    body_on_rock: bool,
    rock: Option<(f64, f64)>,
    /// The episode had a rock.
    with_rock: bool,
    /// Whether each waypoint lay inside the rock's outline at the foot's closest approach to it.
    wp_in_rock: [bool; 4],
    /// Base position (world xy) at the spline's start, and the largest distance from it since.
    spline_start_xy_w: Option<[f64; 2]>,
    drift_max: f64,
    /// Base yaw at the spline's start, and the largest turn from it since, rad.
    spline_start_yaw: Option<f64>,
    yaw_change_max: f64,
    /// Highest foot centre over the terrain under it and highest command z during the spline, m.
    foot_z_max: f64,
    cmd_z_max: f64,
}

/// The step ended the episode: a joint left the monitor limits (`limit`), or the robot fell.
fn ended(task: &PedipulationTask, terminated: bool, r: &mut EpisodeResult) -> bool {
    let t = task.world().truth();
    r.body_on_rock |= t.body_on_rock;
    if crate::control::posture::check_joint_limits(&t.q, &t.dq).hard_violation.is_some() {
        r.limit = true;
    } else if terminated {
        r.fell = true;
    }
    r.limit || r.fell
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

fn trace_row(task: &PedipulationTask, slope_deg: f64, episode: usize, with_rock: bool, segment: &'static str) -> TraceRow {
    let world = task.world();
    let t = world.truth();
    let foot = task.foot_c(&t);
    let ground = world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
    let rock = rock::centre_c(world, &t).filter(|_| with_rock).unwrap_or([f64::NAN; 3]);
    TraceRow {
        slope_deg,
        episode,
        rock: with_rock,
        t_s: t.time_s,
        segment,
        target_x: task.target_c[0],
        target_y: task.target_c[1],
        target_z: task.target_c[2],
        foot_x: foot[0],
        foot_y: foot[1],
        foot_z: foot[2],
        rock_x: rock[0],
        rock_y: rock[1],
        rock_z: rock[2],
        fr_rock_force_n: t.fr_rock_force_n,
        base_height_m: t.p_base_w[2] - ground,
    }
}

#[allow(clippy::too_many_arguments)]
fn episode(
    policy: &OnnxPolicy,
    reach: &FrontRightReach,
    cfg: &Arc<PedipulationConfig>,
    slope_deg: f64,
    with_rock: bool,
    seed: u64,
    index: usize,
    trace: bool,
) -> Result<EpisodeResult, EvalError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rock = with_rock.then(|| rock::draw(&cfg.env, &mut rng));
    let slope_dir = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let mut task = PedipulationTask::new(cfg.clone(), slope_deg.to_radians(), slope_dir, rock)?;
    task.randomize = false;
    task.noiseless = true;
    // A bump of the trunk or a thigh against the rock ends a training episode, but the robot still
    // stands: the evaluation goes on and counts it apart (`body_rock_rate`).
    task.set_bump_ends(false);
    task.track_rock_peak();
    let s = &cfg.spline;
    let mut push = PAPER_BOX.sample(&mut rng);
    push[2] = rng.random_range(PUSH_Z_M[0]..PUSH_Z_M[1]);
    let static_target = PAPER_BOX.sample(&mut rng);
    let rock_yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    task.set_schedule(vec![Segment::Hold { target: s.home, duration_s: START_HOLD_S }]);
    task.reset(&mut rng);
    if with_rock {
        // Where Algorithm 1 puts the rock relative to the base at the goal (its centre at p_ee,d),
        // off by a navigation error of up to ROCK_PLACEMENT_ERROR_M along each axis.
        let p_ee_d = crate::affordance::base_pose::BasePoseConfig::default().p_ee_d_b();
        let e = [rng.random_range(-ROCK_PLACEMENT_ERROR_M..=ROCK_PLACEMENT_ERROR_M), rng.random_range(-ROCK_PLACEMENT_ERROR_M..=ROCK_PLACEMENT_ERROR_M)];
        let t = task.world().truth();
        let yaw = task.yaw();
        let c = foot_target::command_to_world(&[p_ee_d[0] + e[0], p_ee_d[1] + e[1], 0.0], &t.p_base_w, yaw, 0.0);
        task.put_rock([c[0], c[1]], rock_yaw);
    }
    let mut obs = vec![0.0f32; task.obs_dim()];
    let mut terms = vec![0.0f32; task.term_names().len()];
    let mut r = EpisodeResult { trace: Vec::new(), err_sum: 0.0, floor_sum: 0.0, samples: 0, wp_min: [f64::INFINITY; 4], wp_floor_min: [f64::INFINITY; 4], fell: false, limit: false, body_on_rock: false, rock: None, with_rock, wp_in_rock: [false; 4], spline_start_xy_w: None, drift_max: 0.0, spline_start_yaw: None, yaw_change_max: 0.0, foot_z_max: f64::NEG_INFINITY, cmd_z_max: f64::NEG_INFINITY };
    // The start hold: the base settles on three legs (it moves while it does).
    for _ in 0..(START_HOLD_S / go2::POLICY_DT).round() as usize {
        task.observe(&mut obs);
        let action = policy.run(&obs)?;
        let terminated = task.step(&action, &mut rng, &mut terms).terminated;
        if ended(&task, terminated, &mut r) {
            return Ok(r);
        }
        if trace {
            r.trace.push(trace_row(&task, slope_deg, index, with_rock, "start"));
        }
    }
    // Home, the static target and a free push point are raised onto the terrain under them, and a
    // free push point is drawn again while it or its offset point lies out of the leg's reach.
    let home = task.onto_terrain(&s.home);
    let static_target = task.onto_terrain(&static_target);
    if with_rock {
        // The contact point as the mission takes it: the rock's surface toward the foot, now, the
        // drawn height up from the rock's ground (the mission's points are LiDAR returns off the
        // rock; above the terrain under the base, a rock uphill would be pushed under its ground).
        if let Some(p) = rock::surface_toward_foot(task.world(), s, ContactHeight::OnRock(push[2])) {
            push = p;
        }
    } else {
        push = task.free_push_in_reach(reach, push, PUSH_Z_M[0]..PUSH_Z_M[1], &mut rng);
    }
    let spline = PushSpline::new(&Vector3::from(home), &Vector3::from(push), &Vector3::from(s.offset), s.duration_s, s.z_cap_m)?;
    // In the spline's command frame at its start; each sample takes them into the frame of now, as
    // the command (held in the world when the config says so).
    let waypoints_start: [[f64; 3]; 4] = spline.waypoints().map(|w| w.into());
    task.set_schedule(vec![
        Segment::Spline(spline),
        Segment::Hold { target: home, duration_s: RETURN_HOLD_S },
        Segment::Hold { target: static_target, duration_s: STATIC_HOLD_S },
    ]);
    let steps = ((s.duration_s + RETURN_HOLD_S + STATIC_HOLD_S) / go2::POLICY_DT).round() as usize;
    let mut max_force: f64 = 0.0;
    // The rock's force on the leg counts from the spline's start.
    task.take_rock_peak();
    let mut rock_start = None;
    for _ in 0..steps {
        task.observe(&mut obs);
        let action = policy.run(&obs)?;
        let step = task.step(&action, &mut rng, &mut terms);
        if ended(&task, step.terminated, &mut r) {
            break;
        }
        let truth = task.world().truth();
        if trace {
            let name = match task.segment() {
                Some(Segment::Spline(_)) => "spline",
                Some(Segment::Hold { target, .. }) if *target == home => "home",
                _ => "static",
            };
            r.trace.push(trace_row(&task, slope_deg, index, with_rock, name));
        }
        // Every physics step, as the missions measure it (a 50 Hz sample misses an impact's peak).
        max_force = max_force.max(task.take_rock_peak().unwrap_or(truth.fr_rock_force_n));
        let foot = task.foot_c(&truth);
        match task.segment() {
            Some(Segment::Spline(_)) => {
                // The rock has settled by now (it was dropped onto the terrain at the reset).
                rock_start = rock_start.or(truth.p_rock_w);
                let start = *r.spline_start_xy_w.get_or_insert([truth.p_base_w[0], truth.p_base_w[1]]);
                r.drift_max = r.drift_max.max(crate::train::rewards::base_drift_l2(&truth.p_base_w, &start).sqrt());
                let yaw = task.yaw();
                let yaw0 = *r.spline_start_yaw.get_or_insert(yaw);
                r.yaw_change_max = r.yaw_change_max.max(crate::sim::scenario::wrap_angle(yaw - yaw0).abs());
                let p_foot_w = truth.p_feet_w[go2::FR_FOOT];
                r.foot_z_max = r.foot_z_max.max(p_foot_w[2] - task.world().spec.ground_height(p_foot_w[0], p_foot_w[1]));
                r.cmd_z_max = r.cmd_z_max.max(task.target_c[2]);
                for (k, w) in waypoints_start.iter().enumerate() {
                    let w = COMMAND_BOX.clamp(&task.spline_point_now(w)).0;
                    let d = dist(&foot, &w);
                    if d < r.wp_min[k] {
                        r.wp_min[k] = d;
                        r.wp_in_rock[k] = rock::covers_xy(task.world(), &w);
                    }
                    r.wp_floor_min[k] = r.wp_floor_min[k].min(task.reach_floor(reach, &w));
                }
                r.err_sum += dist(&foot, &task.target_c);
                r.floor_sum += task.reach_floor(reach, &task.target_c);
                r.samples += 1;
            }
            Some(Segment::Hold { .. }) if task.segment_time() >= SETTLE_S => {
                r.err_sum += dist(&foot, &task.target_c);
                r.floor_sum += task.reach_floor(reach, &task.target_c);
                r.samples += 1;
            }
            _ => {}
        }
    }
    if let (true, Some(start), Some(end)) = (with_rock, rock_start.or(task.rock_start_w), task.world().truth().p_rock_w) {
        r.rock = Some((max_force, ((end[0] - start[0]).powi(2) + (end[1] - start[1]).powi(2)).sqrt()));
    }
    Ok(r)
}

fn summarise(results: &[EpisodeResult]) -> TerrainEval {
    let samples = results.iter().map(|r| r.samples).sum::<usize>().max(1);
    let reached: Vec<&EpisodeResult> = results.iter().filter(|r| r.wp_min.iter().all(|v| v.is_finite())).collect();
    let n_reached = reached.len().max(1) as f64;
    let rocks: Vec<(f64, f64)> = results.iter().filter_map(|r| r.rock).collect();
    let n_rocks = rocks.len().max(1) as f64;
    let mean_of = |rock: Option<bool>, per_wp: fn(&EpisodeResult) -> [f64; 4]| -> [f64; 4] {
        let of: Vec<&&EpisodeResult> = reached.iter().filter(|r| rock.is_none_or(|w| r.with_rock == w)).collect();
        std::array::from_fn(|k| of.iter().map(|r| per_wp(r)[k]).sum::<f64>() / of.len().max(1) as f64)
    };
    let wp_mean = |rock: Option<bool>| mean_of(rock, |r| r.wp_min);
    let rock_reached: Vec<&&EpisodeResult> = reached.iter().filter(|r| r.with_rock).collect();
    TerrainEval {
        foot_error_m: results.iter().map(|r| r.err_sum).sum::<f64>() / samples as f64,
        waypoint_errors_m: wp_mean(None),
        waypoint_errors_free_m: wp_mean(Some(false)),
        waypoint_errors_rock_m: wp_mean(Some(true)),
        waypoints_in_rock_rate: std::array::from_fn(|k| rock_reached.iter().filter(|r| r.wp_in_rock[k]).count() as f64 / rock_reached.len().max(1) as f64),
        reach_floor_m: results.iter().map(|r| r.floor_sum).sum::<f64>() / samples as f64,
        waypoint_floors_m: mean_of(None, |r| r.wp_floor_min),
        waypoint_floors_rock_m: mean_of(Some(true), |r| r.wp_floor_min),
        fall_rate: results.iter().filter(|r| r.fell).count() as f64 / results.len().max(1) as f64,
        body_rock_rate: results.iter().filter(|r| r.body_on_rock).count() as f64 / results.len().max(1) as f64,
        joint_limit_rate: results.iter().filter(|r| r.limit).count() as f64 / results.len().max(1) as f64,
        max_force_n: rocks.iter().map(|r| r.0).sum::<f64>() / n_rocks,
        displacement_m: rocks.iter().map(|r| r.1).sum::<f64>() / n_rocks,
        touch_rate: rocks.iter().filter(|r| r.0 >= 25.0).count() as f64 / n_rocks,
        base_drift_m: reached.iter().map(|r| r.drift_max).sum::<f64>() / n_reached,
        base_yaw_change_deg: reached.iter().map(|r| r.yaw_change_max.to_degrees()).sum::<f64>() / n_reached,
        foot_height_m: reached.iter().map(|r| r.foot_z_max).sum::<f64>() / n_reached,
        command_height_m: reached.iter().map(|r| r.cmd_z_max).sum::<f64>() / n_reached,
        episodes: results.len(),
        rock_episodes: rocks.len(),
    }
}

fn terrain(policy: &OnnxPolicy, reach: &FrontRightReach, cfg: &Arc<PedipulationConfig>, slope_deg: f64, episodes: usize, seed: u64, trace: bool) -> Result<Vec<EpisodeResult>, EvalError> {
    (0..episodes)
        .into_par_iter()
        .map(|i| episode(policy, reach, cfg, slope_deg, i % 2 == 1, seed.wrapping_mul(1000).wrapping_add(i as u64), i, trace))
        .collect()
}

/// Runs `episodes` episodes on each terrain.
pub fn evaluate(policy: &OnnxPolicy, cfg: &Arc<PedipulationConfig>, episodes: usize, seed: u64) -> Result<PedipulationEval, EvalError> {
    Ok(evaluate_traced(policy, cfg, episodes, seed, false)?.0)
}

/// As [`evaluate`], and with `trace` every policy step of every episode (flat first, then 10°).
pub fn evaluate_traced(
    policy: &OnnxPolicy,
    cfg: &Arc<PedipulationConfig>,
    episodes: usize,
    seed: u64,
    trace: bool,
) -> Result<(PedipulationEval, Vec<TraceRow>), EvalError> {
    let reach = FrontRightReach::shared();
    let flat = terrain(policy, reach, cfg, 0.0, episodes, seed, trace)?;
    let slope = terrain(policy, reach, cfg, 10.0, episodes, seed + 1, trace)?;
    let mut all: Vec<EpisodeResult> = flat.into_iter().chain(slope).collect();
    let rows = all.iter_mut().flat_map(|r| std::mem::take(&mut r.trace)).collect();
    let (f, s) = all.split_at(episodes);
    Ok((PedipulationEval { all: summarise(&all), flat: summarise(f), slope10: summarise(s) }, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(err: f64, wp: f64, rock: Option<(f64, f64)>, foot_z: f64) -> EpisodeResult {
        EpisodeResult {
            trace: Vec::new(),
            err_sum: err * 100.0,
            floor_sum: 0.5 * err * 100.0,
            samples: 100,
            wp_min: [wp; 4],
            wp_floor_min: [0.5 * wp; 4],
            fell: false,
            limit: false,
            body_on_rock: false,
            rock,
            with_rock: rock.is_some(),
            wp_in_rock: [false; 4],
            spline_start_xy_w: Some([0.0, 0.0]),
            drift_max: 0.1,
            spline_start_yaw: Some(0.0),
            yaw_change_max: 0.2,
            foot_z_max: foot_z,
            cmd_z_max: 0.075,
        }
    }

    fn standing_task(slope_deg: f64, slope_dir_rad: f64) -> PedipulationTask {
        let mut task = PedipulationTask::new(crate::train::pedipulation::config::shipped(), slope_deg.to_radians(), slope_dir_rad, None).unwrap();
        task.randomize = false;
        task.noiseless = true;
        task.reset(&mut ChaCha8Rng::seed_from_u64(1));
        task
    }

    #[test]
    fn a_command_below_the_terrain_is_raised_onto_it() {
        let flat = standing_task(0.0, 0.0);
        let home = flat.onto_terrain(&[0.20, -0.30, 0.0]);
        assert!((home[2] - 0.022).abs() < 1e-9 && home[..2] == [0.20, -0.30], "the sphere's radius above flat ground: {home:?}");
        assert_eq!(flat.onto_terrain(&[0.4, -0.2, 0.15]), [0.4, -0.2, 0.15], "a command above the terrain is kept");
        // 10° rising along the heading: 0.20 tan 10° = 0.03527 m higher 0.20 m ahead, and the
        // radius along the normal is 0.022 / cos 10° = 0.02234 m of height.
        let uphill = standing_task(10.0, flat.yaw());
        let home = uphill.onto_terrain(&[0.20, -0.30, 0.0]);
        assert!((home[2] - (0.03527 + 0.02234)).abs() < 1e-4, "{home:?}");
    }

    #[test]
    fn a_free_push_and_its_offset_point_lie_in_reach() {
        let task = standing_task(0.0, 0.0);
        let reach = FrontRightReach::monitor_limits(40);
        let s = crate::affordance::spline::PushSplineConfig::default();
        // Out at the paper box's far edge the offset point (0.70 → 0.55, −0.35 → −0.30) is beyond reach.
        let far = [0.55, -0.20, 0.05];
        let offset = |p: &[f64; 3]| COMMAND_BOX.clamp(&std::array::from_fn(|i| p[i] + s.offset[i])).0;
        assert!(task.reach_floor(&reach, &offset(&far)) > 0.03, "no test: the far offset point is in reach");
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // The trunk here stands on four legs as reset (the evaluation's has settled on three, and
        // leans toward the free foot), so its reachable set is smaller: within 1 cm.
        for _ in 0..5 {
            let push = task.free_push_in_reach(&reach, far, PUSH_Z_M[0]..PUSH_Z_M[1], &mut rng);
            let floors = (task.reach_floor(&reach, &push), task.reach_floor(&reach, &offset(&push)));
            assert!(floors.0.max(floors.1) <= 0.01, "{push:?}: floors {floors:?}");
            assert!(!COMMAND_BOX.clamp(&push).1, "{push:?} leaves the command box");
        }
        // A push in reach is kept as it is.
        let near = [0.20, -0.10, 0.06];
        assert_eq!(task.free_push_in_reach(&reach, near, PUSH_Z_M[0]..PUSH_Z_M[1], &mut rng), near);
    }

    #[test]
    fn summary_means_and_touches_by_hand() {
        // Two episodes that reached every waypoint, one with a rock pushed at 30 N by 2 cm, and a
        // fall before the spline (its waypoints never reached: out of the waypoint and height means).
        let mut fell = result(0.0, f64::INFINITY, None, f64::NEG_INFINITY);
        fell.samples = 0;
        fell.err_sum = 0.0;
        fell.fell = true;
        let mut bumped = result(0.04, 0.02, Some((30.0, 0.02)), 0.022);
        bumped.body_on_rock = true;
        bumped.wp_in_rock[2] = true;
        let s = summarise(&[bumped, result(0.08, 0.04, None, 0.062), fell]);
        assert!((s.body_rock_rate - 1.0 / 3.0).abs() < 1e-12, "a bump is counted apart: {}", s.body_rock_rate);
        assert!((s.foot_error_m - 0.06).abs() < 1e-12, "{}", s.foot_error_m);
        assert!((s.waypoint_errors_m[2] - 0.03).abs() < 1e-12);
        // Split by the rock: 0.04 without, 0.02 with; WP2 stood in the rock in the one rock episode.
        assert_eq!((s.waypoint_errors_free_m[2], s.waypoint_errors_rock_m[2]), (0.04, 0.02));
        assert_eq!(s.waypoints_in_rock_rate, [0.0, 0.0, 1.0, 0.0]);
        // The floors take the same samples and episodes (half the errors here, by construction).
        assert!((s.reach_floor_m - 0.03).abs() < 1e-12 && (s.waypoint_floors_m[2] - 0.015).abs() < 1e-12, "{s:?}");
        assert_eq!(s.waypoint_floors_rock_m[2], 0.01, "the rock episode's alone");
        assert!((s.fall_rate - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!((s.rock_episodes, s.touch_rate, s.max_force_n, s.displacement_m), (1, 1.0, 30.0, 0.02));
        assert!((s.foot_height_m - 0.042).abs() < 1e-12 && (s.command_height_m - 0.075).abs() < 1e-12, "{s:?}");
        // 0.2 rad in both reached episodes (the fall never began its spline).
        assert!((s.base_yaw_change_deg - 0.2f64.to_degrees()).abs() < 1e-9, "{}", s.base_yaw_change_deg);
    }
}
