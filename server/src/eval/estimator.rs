//! State-estimator evaluation (issue 31, paper V "State Estimation"): the estimator against the
//! simulator's truth on flat ground and an 8° slope, the robot first standing, then walking under
//! random commands (each of v_x, v_y, ω_z uniform in [−1, 1], resampled every 2.5 s) with the shipped
//! locomotion policy driven by the estimate itself. The sensors are the default scenario's noise
//! model (IMU noise and per-world biases, encoder noise). Per terrain and mode: velocity RMSE, base
//! height RMSE, yaw drift, planar position drift per distance walked, OCELOT's contact F1 against
//! the feet's terrain contacts (> 5 N), the touchdown detection delay, and the update's wall time.

use std::time::Instant;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::estimation::{Estimator, EstimatorConfig, StateSource};
use crate::go2::{self, NUM_FEET};
use crate::policy::driver::{LocomotionDriver, LocomotionLayout};
use crate::policy::onnx::OnnxPolicy;
use crate::robot::{MissionRobot, Robot};
use crate::sim::lidar::Lidar;
use crate::sim::sensors::SensorModel;
use crate::sim::{Scenario, SimError, SimRobot, World, WorldSpec};

/// Normal force above which a foot counts as standing on the terrain in truth, N.
pub const TRUTH_CONTACT_N: f64 = 5.0;
/// Seconds standing, then walking, per episode.
pub const STAND_S: f64 = 3.0;
pub const WALK_S: f64 = 20.0;
/// Command period while walking, s.
pub const COMMAND_S: f64 = 2.5;

/// Figures of one terrain and mode.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct Figures {
    /// RMSE of the base velocity (base frame, 3-D), m/s.
    pub velocity_rmse_mps: f64,
    /// RMSE of the base height over the terrain under it, m.
    pub height_rmse_m: f64,
    /// Mean |change of the yaw error| per minute, degrees.
    pub yaw_drift_deg_per_min: f64,
    /// Planar position error grown over the mode, % of the distance walked (None standing).
    pub position_drift_pct_of_distance: Option<f64>,
    /// |Growth of the world-height error| over the mode, per minute, m (the height over the ground
    /// may stay right while the odometry frame sinks or rises).
    pub vertical_drift_m_per_min: f64,
    /// Contact F1 over every leg and tick.
    pub contact_f1: f64,
    /// Contact precision and recall.
    pub contact_precision: f64,
    pub contact_recall: f64,
    /// Mean delay from a truth touchdown to the detector's, ms (touchdowns detected).
    pub contact_delay_ms: Option<f64>,
    /// Touchdowns in truth and how many the detector found while the foot stood.
    pub touchdowns: usize,
    pub touchdowns_detected: usize,
    /// Mean distance walked per episode, m.
    pub distance_m: f64,
    /// Ticks evaluated.
    pub samples: usize,
}

/// One terrain.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TerrainEstimate {
    /// Standing still (the first seconds).
    pub standing: Figures,
    /// Walking under random commands.
    pub walking: Figures,
    /// Mean wall time of one estimator update (one 5 ms LowState), µs, and its 99th percentile.
    pub update_us: f64,
    pub update_us_p99: f64,
    /// Episodes run, and those that fell.
    pub episodes: usize,
    pub falls: usize,
    /// Episodes whose estimate diverged (they end there).
    pub diverged: usize,
}

/// The whole evaluation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EstimatorEval {
    /// Which state the policy was driven by.
    pub drive: StateSource,
    pub flat: TerrainEstimate,
    pub slope8: TerrainEstimate,
}

#[derive(Default, Clone)]
struct Acc {
    v_sq: f64,
    h_sq: f64,
    n: usize,
    tp: usize,
    fp: usize,
    fn_: usize,
    delays_ms: Vec<f64>,
    touchdowns: usize,
    yaw_drift_deg_per_min: Option<f64>,
    z_drift_m_per_min: Option<f64>,
    pos_drift_pct: Option<f64>,
    distance_m: f64,
}

/// One episode's accumulators.
pub struct EpisodeResult {
    stand: Acc,
    walk: Acc,
    update_ns: Vec<u64>,
    /// The robot fell.
    pub fell: bool,
    /// The estimate diverged (with the estimator's reason).
    pub diverged: Option<String>,
    /// Seconds simulated.
    pub sim_s: f64,
    /// The largest base-velocity error seen, m/s.
    pub max_velocity_error_mps: f64,
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// Runs one episode: `stand_s` standing, then `walk_s` under random commands, on a slope of
/// `slope_deg` in a random direction, the policy driven by `drive`.
#[allow(clippy::too_many_arguments)]
pub fn episode(policy: &OnnxPolicy, cfg: &EstimatorConfig, scenario: &Scenario, slope_deg: f64, seed: u64, stand_s: f64, walk_s: f64, drive: StateSource) -> Result<EpisodeResult, SimError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut spec = WorldSpec::flat();
    spec.slope_rad = slope_deg.to_radians();
    spec.slope_dir_rad = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    spec.robot_yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let world = World::new(spec)?;
    let sensors = SensorModel::new(scenario.imu.clone(), scenario.encoders.clone(), seed ^ 0x5eed);
    let mut robot = SimRobot::assemble(world, sensors, Lidar::new(scenario.lidar.clone(), seed));
    let mut est = Estimator::standing(cfg.clone(), robot.low_state(), robot.base_state().p_base_w);
    let mut driver = LocomotionDriver::new(LocomotionLayout::Locomotion);
    let dt = go2::PHYSICS_DT;
    let (stand_ticks, walk_ticks) = ((stand_s / dt).round() as usize, (walk_s / dt).round() as usize);
    let per_cmd = (COMMAND_S / dt).round() as usize;
    let mut out = EpisodeResult { stand: Acc::default(), walk: Acc::default(), update_ns: Vec::with_capacity(stand_ticks + walk_ticks), fell: false, diverged: None, sim_s: 0.0, max_velocity_error_mps: 0.0 };
    let mut cmd = [0.0; 3];
    let mut truth_prev = [true; NUM_FEET];
    let mut pending: [Option<usize>; NUM_FEET] = [None; NUM_FEET];
    let mut mode_start: Option<ModeStart> = None;
    let mut last_xy = robot.base_state().p_base_w;
    for k in 0..stand_ticks + walk_ticks {
        let walking = k >= stand_ticks;
        if walking && (k - stand_ticks).is_multiple_of(per_cmd) {
            cmd = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        }
        if k == stand_ticks
            && let Some(start) = mode_start.take()
        {
            close_mode(&mut out.stand, &robot, &est, start, stand_s, false);
        }
        if k.is_multiple_of(go2::POLICY_DECIMATION) {
            let state = match drive {
                StateSource::Estimate => est.state().clone(),
                StateSource::Truth => robot.base_state(),
            };
            match driver.act(policy, &state, &cmd) {
                Ok(low) => robot.send(&low).map_err(|e| SimError::Model(e.to_string()))?,
                Err(e) => {
                    tracing::warn!("policy step failed: {e}");
                    out.fell = true;
                    break;
                }
            }
        }
        robot.advance().map_err(|e| SimError::Model(e.to_string()))?;
        let t0 = Instant::now();
        let r = est.update(robot.low_state());
        out.update_ns.push(t0.elapsed().as_nanos() as u64);
        if let Err(e) = r {
            out.diverged = Some(e.to_string());
            break;
        }
        let truth = robot.truth();
        out.sim_s = truth.time_s;
        if crate::sim::fall::fallen(robot.world(), &truth) {
            out.fell = true;
            break;
        }
        let t_state = robot.base_state_of(&truth);
        let e_state = est.state();
        if mode_start.is_none() {
            let yaw_err = wrap(e_state.yaw_rad - t_state.yaw_rad);
            let p_err = std::array::from_fn(|i| e_state.p_base_w[i] - t_state.p_base_w[i]);
            mode_start = Some(ModeStart { yaw_err, p_err });
            last_xy = t_state.p_base_w;
        }
        let acc = if walking { &mut out.walk } else { &mut out.stand };
        acc.distance_m += (t_state.p_base_w[0] - last_xy[0]).hypot(t_state.p_base_w[1] - last_xy[1]);
        last_xy = t_state.p_base_w;
        let dv = Vector3::from(e_state.v_base_b) - Vector3::from(t_state.v_base_b);
        out.max_velocity_error_mps = out.max_velocity_error_mps.max(dv.norm());
        acc.v_sq += dv.norm_squared();
        acc.h_sq += (e_state.height_m() - t_state.height_m()).powi(2);
        acc.n += 1;
        let contacts = robot.world().contact_forces();
        let stance = est.diagnostics().stance;
        for l in 0..NUM_FEET {
            let on_rock = l == go2::FR_FOOT && contacts.fr_foot_rock_n() > 1.0;
            let truth_on = contacts.feet_normal[l] > TRUTH_CONTACT_N && !on_rock;
            match (truth_on, stance[l]) {
                (true, true) => acc.tp += 1,
                (false, true) => acc.fp += 1,
                (true, false) => acc.fn_ += 1,
                _ => {}
            }
            if truth_on && !truth_prev[l] {
                acc.touchdowns += 1;
                pending[l] = Some(k);
            }
            if !truth_on {
                pending[l] = None;
            }
            if let Some(k0) = pending[l]
                && stance[l]
            {
                acc.delays_ms.push((k - k0) as f64 * dt * 1e3);
                pending[l] = None;
            }
            truth_prev[l] = truth_on;
        }
    }
    if let Some(start) = mode_start.take() {
        let (acc, span) = if out.sim_s > stand_s + 1e-9 { (&mut out.walk, out.sim_s - stand_s) } else { (&mut out.stand, out.sim_s) };
        close_mode(acc, &robot, &est, start, span, true);
    }
    Ok(out)
}

/// The estimate's errors at the start of a mode.
struct ModeStart {
    yaw_err: f64,
    p_err: [f64; 3],
}

/// The mode's drifts: the yaw error's and the position error's growth since its start.
fn close_mode(acc: &mut Acc, robot: &SimRobot, est: &Estimator, start: ModeStart, span_s: f64, walking: bool) {
    let t = robot.base_state();
    let e = est.state();
    let yaw_err = wrap(e.yaw_rad - t.yaw_rad);
    let off: [f64; 3] = std::array::from_fn(|i| e.p_base_w[i] - t.p_base_w[i] - start.p_err[i]);
    if span_s > 0.5 {
        acc.yaw_drift_deg_per_min = Some(wrap(yaw_err - start.yaw_err).abs().to_degrees() / (span_s / 60.0));
        acc.z_drift_m_per_min = Some(off[2].abs() / (span_s / 60.0));
    }
    if walking && acc.distance_m > 0.5 {
        acc.pos_drift_pct = Some(100.0 * off[0].hypot(off[1]) / acc.distance_m);
    }
}

fn figures(accs: &[&Acc], episodes: usize) -> Figures {
    let n: usize = accs.iter().map(|a| a.n).sum();
    let sum = |f: &dyn Fn(&Acc) -> f64| accs.iter().map(|a| f(a)).sum::<f64>();
    let mean_opt = |f: &dyn Fn(&Acc) -> Option<f64>| {
        let v: Vec<f64> = accs.iter().filter_map(|a| f(a)).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let (tp, fp, fn_) = (sum(&|a| a.tp as f64), sum(&|a| a.fp as f64), sum(&|a| a.fn_ as f64));
    let precision = tp / (tp + fp).max(1.0);
    let recall = tp / (tp + fn_).max(1.0);
    let delays: Vec<f64> = accs.iter().flat_map(|a| a.delays_ms.iter().copied()).collect();
    Figures {
        velocity_rmse_mps: (sum(&|a| a.v_sq) / n.max(1) as f64).sqrt(),
        height_rmse_m: (sum(&|a| a.h_sq) / n.max(1) as f64).sqrt(),
        yaw_drift_deg_per_min: mean_opt(&|a| a.yaw_drift_deg_per_min).unwrap_or(f64::NAN),
        vertical_drift_m_per_min: mean_opt(&|a| a.z_drift_m_per_min).unwrap_or(f64::NAN),
        position_drift_pct_of_distance: mean_opt(&|a| a.pos_drift_pct),
        contact_f1: 2.0 * precision * recall / (precision + recall).max(1e-12),
        contact_precision: precision,
        contact_recall: recall,
        contact_delay_ms: (!delays.is_empty()).then(|| delays.iter().sum::<f64>() / delays.len() as f64),
        touchdowns: accs.iter().map(|a| a.touchdowns).sum(),
        touchdowns_detected: delays.len(),
        distance_m: sum(&|a| a.distance_m) / episodes.max(1) as f64,
        samples: n,
    }
}

fn terrain(policy: &OnnxPolicy, cfg: &EstimatorConfig, scenario: &Scenario, slope_deg: f64, episodes: usize, seed: u64, drive: StateSource) -> Result<TerrainEstimate, SimError> {
    let results: Vec<EpisodeResult> = (0..episodes)
        .into_par_iter()
        .map(|i| episode(policy, cfg, scenario, slope_deg, seed.wrapping_mul(1000).wrapping_add(i as u64), STAND_S, WALK_S, drive))
        .collect::<Result<_, _>>()?;
    let mut ns: Vec<u64> = results.iter().flat_map(|r| r.update_ns.iter().copied()).collect();
    ns.sort_unstable();
    let mean_us = ns.iter().sum::<u64>() as f64 / ns.len().max(1) as f64 / 1e3;
    let p99_us = ns.get((ns.len() as f64 * 0.99) as usize).copied().unwrap_or(0) as f64 / 1e3;
    for (i, r) in results.iter().enumerate() {
        if let Some(why) = &r.diverged {
            tracing::warn!(episode = i, slope_deg, "estimate diverged: {why}");
        }
    }
    Ok(TerrainEstimate {
        standing: figures(&results.iter().map(|r| &r.stand).collect::<Vec<_>>(), episodes),
        walking: figures(&results.iter().map(|r| &r.walk).collect::<Vec<_>>(), episodes),
        update_us: mean_us,
        update_us_p99: p99_us,
        episodes,
        falls: results.iter().filter(|r| r.fell).count(),
        diverged: results.iter().filter(|r| r.diverged.is_some()).count(),
    })
}

/// Runs `episodes` episodes on flat ground and on an 8° slope.
pub fn evaluate(policy: &OnnxPolicy, cfg: &EstimatorConfig, episodes: usize, seed: u64, drive: StateSource) -> Result<EstimatorEval, SimError> {
    let scenario = Scenario::load("default")?;
    Ok(EstimatorEval {
        drive,
        flat: terrain(policy, cfg, &scenario, 0.0, episodes, seed, drive)?,
        slope8: terrain(policy, cfg, &scenario, 8.0, episodes, seed + 1, drive)?,
    })
}
