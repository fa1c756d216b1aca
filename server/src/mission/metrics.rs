//! Table III's columns from a mission trace (paper V "Testing", IV "Testing"), and the paper's
//! aggregates over many trials: pure functions over recorded samples, so they can be checked on a
//! hand-made trace.
//!
//! Per trial, as the paper measures them:
//! * `position_error_m`, `yaw_error_deg`: the base against the base-pose goal at the last sample
//!   before pedipulation (end of Settle, or of Navigate when there was no Settle);
//!   `position_error_nav_m`, `yaw_error_nav_deg`: the same at the moment navigation first reported
//!   the goal reached (inside the reach thresholds, the route behind it), before any docking.
//! * `waypoint_errors_m`: for each of the spline's four waypoints (as commanded, clamped, command
//!   frame), the minimum distance the FR foot came to it during Push (the paper: "the minimum
//!   distance between the end effector and each intermediate waypoint during a full execution
//!   cycle").
//! * `max_force_n`: the FR foot's force sensor reading (the normal contact force on the foot geom,
//!   ground or rock alike, as the Go2's `foot_force` reads it) relative to its idle reading, the
//!   mean over the last [`IDLE_WINDOW_S`] of Pedipulate with the foot held at home; the peak from
//!   the push trigger to the end of the spline (Push), over every 5 ms control tick (the rate at
//!   which go2_rl_ws reads `/lowstate`). `touch`: that peak reaching [`TOUCH_FORCE_N`] (paper V:
//!   "the interaction threshold force is defined as 25 N, extracted from the force readings when
//!   the end effector is idle"; Table III's row 3 reads 25 N as YES, so ≥).
//! * `displacement_m`: planar travel of the rock centre from the push's start to the last sample.
//! * `efficiency`: 100 · displacement / max force, only for a touch (the paper prints "-").
//!
//! Over trials ([`efficiency_paper`], [`efficiency_per_trial_mean`]): the paper's 0.51 is the ratio
//! of the means over all its 14 trials, a trial without a touch counting displacement 0 (100 ·
//! 0.167 m / 32.8 N); Table I's rows are ratios of means too. The mean of the per-trial ratios over
//! the touches (0.57 for Table III) is kept beside it under its own name.
//!
//! Not in the paper, for debugging:
//! * `leg_rock_force_max_n`: the peak force between the rock and the FR lower leg, foot *or calf*,
//!   over Push and ReturnHome (sim truth).
//! * `foot_rock_force_max_n`: the peak force between the rock and the FR foot geom alone during Push
//!   (sim truth): what part of the sensor's peak came from the rock rather than the ground.
//! * `waypoint_errors_xy_m`: the waypoint minimum over the horizontal distance only (command-frame
//!   x, y), so a researcher can tell a foot that reached the point but stayed low from one that
//!   never got there.
//! * `rock_moved_before_push_m`: planar travel of the rock centre from the first sample to the
//!   push's start — the approach bumped the rock when it is more than a few mm.
//! * [`RockFacts`]: the trial's rock as simulated — mass, size, friction and the force a steady
//!   push needs to slide it, which decides whether a push can reach the 25 N touch.

use serde::Serialize;

use super::phase::Phase;
use crate::sim::scenario::wrap_angle;

/// The interaction threshold force, N (paper V).
pub const TOUCH_FORCE_N: f64 = 25.0;

/// The foot sensor's idle reading is its mean over this last stretch of Pedipulate before the push
/// trigger, s (the foot held at home).
pub const IDLE_WINDOW_S: f64 = 0.25;

/// One recorded instant (50 Hz).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TraceSample {
    /// Sim time, s.
    pub t_s: f64,
    /// Phase at that time.
    pub phase: Phase,
    /// Base position, world, m.
    pub p_base_w: [f64; 3],
    /// Base yaw, rad.
    pub yaw: f64,
    /// FR foot in the command frame (`policy::foot_target`), m.
    pub foot_c: [f64; 3],
    /// The foot command in force, command frame, m (Pedipulate, Push, ReturnHome).
    pub foot_cmd_c: Option<[f64; 3]>,
    /// The FR foot's force sensor at this instant (normal contact force on the foot geom), N.
    pub fr_foot_sensor_n: f64,
    /// Its largest reading over the 5 ms control ticks since the previous sample, this instant
    /// included, N.
    pub fr_foot_sensor_peak_n: f64,
    /// The rock's force on the FR foot geom alone, largest over the ticks since the previous
    /// sample, N (sim truth).
    pub fr_foot_rock_peak_n: f64,
    /// The rock's force on the FR lower leg (foot or calf) at this instant, N (sim truth).
    pub fr_rock_force_n: f64,
    /// Its largest over the 5 ms control ticks since the previous sample, this instant included, N.
    pub fr_rock_peak_n: f64,
    /// Rock centre, world, m.
    pub p_rock_w: Option<[f64; 3]>,
    /// The pose the mission steered by, when it is an estimate: base x, y, z (world, m) and yaw
    /// (rad). The columns above are the robot where it is.
    pub estimate: Option<[f64; 4]>,
}

/// What the metrics compare the trace against.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Targets {
    /// Base-pose goal: world xy, m, and yaw, rad.
    pub goal_w: Option<([f64; 2], f64)>,
    /// The spline's waypoints as commanded (clamped), command frame, m.
    pub waypoints_c: Option<[[f64; 3]; 4]>,
    /// When navigation first reported the goal reached, sim s (`None`: it never did, or the base
    /// was placed at the goal).
    pub nav_arrival_t_s: Option<f64>,
}

/// Table III's columns (those that come from the trace).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// Base to goal at the switch to pedipulation, m.
    pub position_error_m: Option<f64>,
    /// |heading error| at the switch, degrees.
    pub yaw_error_deg: Option<f64>,
    /// Base to goal when navigation first reported arrival (before docking), m.
    pub position_error_nav_m: Option<f64>,
    /// |heading error| then, degrees.
    pub yaw_error_nav_deg: Option<f64>,
    /// The foot sensor's peak over its idle reading reached 25 N during Push.
    pub touch: bool,
    /// Minimum foot distance to WP0..WP3 during the push, m.
    pub waypoint_errors_m: Option<[f64; 4]>,
    /// Minimum horizontal (x, y) foot distance to WP0..WP3 during the push, m.
    pub waypoint_errors_xy_m: Option<[f64; 4]>,
    /// The foot sensor's peak over its idle reading during Push, N.
    pub max_force_n: Option<f64>,
    /// The foot sensor's idle reading the peak is taken against, N.
    pub foot_idle_n: Option<f64>,
    /// Peak rock force on the FR foot or calf during Push and ReturnHome, N (sim truth).
    pub leg_rock_force_max_n: Option<f64>,
    /// Peak rock force on the FR foot geom alone during Push, N (sim truth).
    pub foot_rock_force_max_n: Option<f64>,
    /// Rock centre's planar travel from the push's start, m.
    pub displacement_m: Option<f64>,
    /// 100 · displacement / max force, only for a touch.
    pub efficiency: Option<f64>,
    /// Rock centre's planar travel before the push (the approach bumped it), m.
    pub rock_moved_before_push_m: Option<f64>,
}

/// Standard gravity, m/s².
const G_MPS2: f64 = 9.81;

/// The trial's rock as the simulator holds it (sim truth; the real robot knows none of it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RockFacts {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Largest extent along its own axes, m.
    pub size_m: f64,
    /// Height of its own z extent, m.
    pub height_m: f64,
    /// The friction coefficient of its contact with the terrain: MuJoCo takes the larger of the
    /// two geoms' coefficients.
    pub friction: f64,
    /// μ·m·g·cos(slope), N: what a steady horizontal push must overcome to slide it (the slope's
    /// own pull, ±m·g·sin(slope) depending on the push's direction, left out). Below 25 N a steady
    /// push slides the rock before the force can reach paper V's touch threshold.
    pub slide_force_n: f64,
}

impl RockFacts {
    /// The facts of a world's rock; `None` without one.
    pub fn of(spec: &crate::sim::scenario::WorldSpec) -> Option<Self> {
        let rock = spec.rock.as_ref()?;
        let extent = rock.extent();
        let friction = rock.friction.max(spec.ground_friction);
        Some(Self {
            mass_kg: rock.mass_kg,
            size_m: extent[0].max(extent[1]).max(extent[2]),
            height_m: extent[2],
            friction,
            slide_force_n: slide_force(rock.mass_kg, friction, spec.slope_rad),
        })
    }
}

/// μ·m·g·cos(slope), N.
pub fn slide_force(mass_kg: f64, friction: f64, slope_rad: f64) -> f64 {
    friction * mass_kg * G_MPS2 * slope_rad.cos()
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

fn dist_xy(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Position and heading error of a sample against a goal.
pub fn pose_error(s: &TraceSample, goal_xy_w: [f64; 2], goal_yaw: f64) -> (f64, f64) {
    ((s.p_base_w[0] - goal_xy_w[0]).hypot(s.p_base_w[1] - goal_xy_w[1]), wrap_angle(goal_yaw - s.yaw).abs())
}

/// The last sample before pedipulation: the end of Settle, else of Navigate.
pub fn arrival_sample(trace: &[TraceSample]) -> Option<&TraceSample> {
    trace.iter().rev().find(|s| s.phase == Phase::Settle).or_else(|| trace.iter().rev().find(|s| s.phase == Phase::Navigate))
}

/// The first sample at or after `t_s` (navigation's arrival).
pub fn sample_at(trace: &[TraceSample], t_s: f64) -> Option<&TraceSample> {
    trace.iter().find(|s| s.t_s >= t_s)
}

/// Minimum foot distance to each waypoint over the Push samples.
pub fn waypoint_errors(trace: &[TraceSample], waypoints_c: &[[f64; 3]; 4]) -> Option<[f64; 4]> {
    closest_approach(trace, waypoints_c, dist)
}

/// Minimum horizontal foot distance to each waypoint over the Push samples.
pub fn waypoint_errors_xy(trace: &[TraceSample], waypoints_c: &[[f64; 3]; 4]) -> Option<[f64; 4]> {
    closest_approach(trace, waypoints_c, dist_xy)
}

/// The minimum of `d(foot, waypoint)` over the Push samples, per waypoint; `None` without a push.
fn closest_approach(trace: &[TraceSample], waypoints_c: &[[f64; 3]; 4], d: fn(&[f64; 3], &[f64; 3]) -> f64) -> Option<[f64; 4]> {
    let push: Vec<&TraceSample> = trace.iter().filter(|s| s.phase == Phase::Push).collect();
    if push.is_empty() {
        return None;
    }
    Some(std::array::from_fn(|k| push.iter().map(|s| d(&s.foot_c, &waypoints_c[k])).fold(f64::INFINITY, f64::min)))
}

/// The foot sensor's idle reading: its mean over the Pedipulate samples of the last
/// [`IDLE_WINDOW_S`] before the first Push sample; `None` without a push or without such samples.
pub fn foot_idle_reading(trace: &[TraceSample]) -> Option<f64> {
    let trigger = trace.iter().position(|s| s.phase == Phase::Push)?;
    let t0 = trace[trigger].t_s;
    let idle: Vec<f64> = trace[..trigger].iter().rev().take_while(|s| s.phase == Phase::Pedipulate && s.t_s >= t0 - IDLE_WINDOW_S).map(|s| s.fr_foot_sensor_n).collect();
    (!idle.is_empty()).then(|| idle.iter().sum::<f64>() / idle.len() as f64)
}

/// The foot sensor's peak during Push relative to `idle_n`, every control tick; `None` without a push.
pub fn foot_force_peak(trace: &[TraceSample], idle_n: f64) -> Option<f64> {
    peak(trace, &[Phase::Push], |s| s.fr_foot_sensor_peak_n).map(|p| p - idle_n)
}

/// A touch: the relative peak reaches the threshold (paper V; Table III counts 25 N as YES).
pub fn is_touch(max_force_n: f64) -> bool {
    max_force_n >= TOUCH_FORCE_N
}

/// The largest `f` over the samples of `phases`; `None` without such samples.
fn peak(trace: &[TraceSample], phases: &[Phase], f: fn(&TraceSample) -> f64) -> Option<f64> {
    let v: Vec<f64> = trace.iter().filter(|s| phases.contains(&s.phase)).map(f).collect();
    (!v.is_empty()).then(|| v.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// Peak rock force on the FR foot or calf over Push and ReturnHome, every control tick.
pub fn leg_rock_force_max(trace: &[TraceSample]) -> Option<f64> {
    peak(trace, &[Phase::Push, Phase::ReturnHome], |s| s.fr_rock_peak_n)
}

/// Peak rock force on the FR foot geom during Push, every control tick.
pub fn foot_rock_force_max(trace: &[TraceSample]) -> Option<f64> {
    peak(trace, &[Phase::Push], |s| s.fr_foot_rock_peak_n)
}

/// Rock travel from the first Push sample to the last sample, planar, m.
pub fn displacement(trace: &[TraceSample]) -> Option<f64> {
    let start = trace.iter().find(|s| s.phase == Phase::Push)?.p_rock_w?;
    let end = trace.last()?.p_rock_w?;
    Some((end[0] - start[0]).hypot(end[1] - start[1]))
}

/// Rock travel from the first sample to the first Push sample (or the last sample of a trial that
/// never pushed), planar, m.
pub fn rock_moved_before_push(trace: &[TraceSample]) -> Option<f64> {
    let start = trace.first()?.p_rock_w?;
    let end = trace.iter().find(|s| s.phase == Phase::Push).or(trace.last())?.p_rock_w?;
    Some((end[0] - start[0]).hypot(end[1] - start[1]))
}

/// 100 · displacement / max force (m/N × 100, paper IV); `None` without a touch.
pub fn efficiency(displacement_m: f64, max_force_n: f64) -> Option<f64> {
    is_touch(max_force_n).then(|| 100.0 * displacement_m / max_force_n)
}

/// One pushed trial as the aggregates see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushOutcome {
    /// Touch (paper V).
    pub touch: bool,
    /// Rock displacement, m (ignored without a touch).
    pub displacement_m: f64,
    /// Peak force, N.
    pub max_force_n: f64,
}

impl PushOutcome {
    /// The trial's push, `None` when it never pushed.
    pub fn of(row: &TableRow) -> Option<Self> {
        Some(Self { touch: row.touch, displacement_m: row.displacement_m.unwrap_or(0.0), max_force_n: row.max_force_n? })
    }

    /// The displacement as the paper's means count it: 0 without a touch (its "-").
    pub fn displacement_paper_m(&self) -> f64 {
        if self.touch { self.displacement_m } else { 0.0 }
    }
}

/// The paper's efficiency over trials: 100 · mean displacement / mean peak force over every pushed
/// trial, a trial without a touch counting displacement 0 (Table III: 100 · 0.167 / 32.8 = 0.51).
pub fn efficiency_paper(pushes: &[PushOutcome]) -> Option<f64> {
    let n = pushes.len() as f64;
    let f = pushes.iter().map(|p| p.max_force_n).sum::<f64>() / n;
    let d = pushes.iter().map(PushOutcome::displacement_paper_m).sum::<f64>() / n;
    (!pushes.is_empty() && f > 0.0).then(|| 100.0 * d / f)
}

/// The standard error of [`efficiency_paper`] by the delta method for a ratio of means:
/// se(R) ≈ √((s_d² − 2R·s_df + R²·s_f²) / n) / mean f, with sample (co)variances; `None` under two
/// trials.
pub fn efficiency_paper_se(pushes: &[PushOutcome]) -> Option<f64> {
    let n = pushes.len() as f64;
    let r = efficiency_paper(pushes)? / 100.0;
    if pushes.len() < 2 {
        return None;
    }
    let d: Vec<f64> = pushes.iter().map(PushOutcome::displacement_paper_m).collect();
    let f: Vec<f64> = pushes.iter().map(|p| p.max_force_n).collect();
    let (md, mf) = (d.iter().sum::<f64>() / n, f.iter().sum::<f64>() / n);
    let cov = |a: &[f64], ma: f64, b: &[f64], mb: f64| a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum::<f64>() / (n - 1.0);
    let var = cov(&d, md, &d, md) - 2.0 * r * cov(&d, md, &f, mf) + r * r * cov(&f, mf, &f, mf);
    Some(100.0 * var.max(0.0).sqrt() / (n.sqrt() * mf))
}

/// The per-trial efficiencies of the touches (100 · displacement / peak force each).
pub fn efficiencies_per_trial(pushes: &[PushOutcome]) -> Vec<f64> {
    pushes.iter().filter(|p| p.touch).filter_map(|p| efficiency(p.displacement_m, p.max_force_n)).collect()
}

/// The mean of the per-trial efficiencies over the touches (not the paper's aggregate: Table III's
/// rows give 0.57 so, against its printed 0.51).
pub fn efficiency_per_trial_mean(pushes: &[PushOutcome]) -> Option<f64> {
    let e = efficiencies_per_trial(pushes);
    (!e.is_empty()).then(|| e.iter().sum::<f64>() / e.len() as f64)
}

/// All of Table III's trace columns.
pub fn table_row(trace: &[TraceSample], targets: &Targets) -> TableRow {
    let error_at = |s: Option<&TraceSample>| match (targets.goal_w, s) {
        (Some((xy, yaw)), Some(s)) => {
            let (d, y) = pose_error(s, xy, yaw);
            (Some(d), Some(y.to_degrees()))
        }
        _ => (None, None),
    };
    let (position_error_m, yaw_error_deg) = error_at(arrival_sample(trace));
    let (position_error_nav_m, yaw_error_nav_deg) = error_at(targets.nav_arrival_t_s.and_then(|t| sample_at(trace, t)));
    let foot_idle_n = foot_idle_reading(trace);
    let max_force_n = foot_force_peak(trace, foot_idle_n.unwrap_or(0.0));
    let displacement_m = displacement(trace);
    TableRow {
        position_error_m,
        yaw_error_deg,
        position_error_nav_m,
        yaw_error_nav_deg,
        touch: max_force_n.is_some_and(is_touch),
        waypoint_errors_m: targets.waypoints_c.as_ref().and_then(|w| waypoint_errors(trace, w)),
        waypoint_errors_xy_m: targets.waypoints_c.as_ref().and_then(|w| waypoint_errors_xy(trace, w)),
        max_force_n,
        foot_idle_n,
        leg_rock_force_max_n: leg_rock_force_max(trace),
        foot_rock_force_max_n: foot_rock_force_max(trace),
        displacement_m,
        efficiency: match (displacement_m, max_force_n) {
            (Some(d), Some(f)) => efficiency(d, f),
            _ => None,
        },
        rock_moved_before_push_m: rock_moved_before_push(trace),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample whose `force` is the FR foot's on the rock: the sensor, the foot/rock and the
    /// leg/rock forces all read it.
    fn s(t: f64, phase: Phase, base: [f64; 2], yaw_deg: f64, foot: [f64; 3], force: f64, rock: [f64; 2]) -> TraceSample {
        TraceSample {
            t_s: t,
            phase,
            p_base_w: [base[0], base[1], 0.3],
            yaw: yaw_deg.to_radians(),
            foot_c: foot,
            foot_cmd_c: None,
            fr_foot_sensor_n: force,
            fr_foot_sensor_peak_n: force,
            fr_foot_rock_peak_n: force,
            fr_rock_force_n: force,
            fr_rock_peak_n: force,
            p_rock_w: Some([rock[0], rock[1], 0.1]),
            estimate: None,
        }
    }

    /// A hand-made trial: arrives 0.03/0.04 m off (0.05 m) and 5° off, pushes the rock 0.3/0.4 m
    /// (0.5 m) with a 40 N peak; the foot passes 0.01 m from WP1 and exactly through the others.
    fn trace() -> (Vec<TraceSample>, Targets) {
        let home = [0.20, -0.30, 0.0];
        let push = [0.40, -0.20, 0.05];
        let off = [0.55, -0.35, 0.05];
        let wp = [home, push, off, home];
        let rock0 = [1.0, 0.0];
        let t = vec![
            s(0.0, Phase::Perceive, [0.0, 0.0], 0.0, home, 0.0, rock0),
            s(1.0, Phase::Navigate, [0.5, 0.0], 0.0, home, 0.0, rock0),
            s(2.0, Phase::Navigate, [0.9, 0.1], 10.0, home, 0.0, rock0),
            s(3.0, Phase::Settle, [1.03, 0.04], 95.0, home, 0.0, rock0),
            s(4.0, Phase::Pedipulate, [1.03, 0.04], 95.0, home, 3.0, rock0),
            s(5.0, Phase::Push, [1.03, 0.04], 95.0, home, 0.0, rock0),
            s(6.0, Phase::Push, [1.03, 0.04], 95.0, [0.41, -0.20, 0.05], 40.0, [1.1, 0.1]),
            s(7.0, Phase::Push, [1.03, 0.04], 95.0, off, 20.0, [1.3, 0.4]),
            s(8.0, Phase::Push, [1.03, 0.04], 95.0, home, 0.0, [1.3, 0.4]),
            s(9.0, Phase::ReturnHome, [1.03, 0.04], 95.0, home, 10.0, [1.3, 0.4]),
        ];
        (t, Targets { goal_w: Some(([1.0, 0.0], 100f64.to_radians())), waypoints_c: Some(wp), nav_arrival_t_s: Some(1.5) })
    }

    /// Table III's 14 real trials: (touch, max force N, displacement m; "-" as 0).
    const TABLE_III: [(bool, f64, f64); 14] = [
        (true, 30.0, 0.09),
        (true, 28.0, 0.10),
        (true, 25.0, 0.04),
        (true, 29.0, 0.04),
        (true, 48.0, 0.36),
        (true, 36.0, 0.05),
        (true, 42.0, 0.58),
        (true, 55.0, 0.04),
        (true, 35.0, 0.18),
        (true, 28.0, 0.69),
        (false, 24.0, 0.0),
        (true, 26.0, 0.05),
        (true, 31.0, 0.12),
        (false, 22.0, 0.0),
    ];

    fn table_iii() -> Vec<PushOutcome> {
        TABLE_III.iter().map(|&(touch, f, d)| PushOutcome { touch: is_touch(f) && touch, displacement_m: d, max_force_n: f }).collect()
    }

    #[test]
    fn the_papers_own_rows_give_its_051_and_the_per_trial_mean_057() {
        let rows = table_iii();
        // Every row's YES/NO is what ≥ 25 N says (row 3: exactly 25 N is YES).
        assert!(TABLE_III.iter().all(|&(touch, f, _)| touch == is_touch(f)));
        // 100 · (2.34 / 14) / (459 / 14) = 0.5098.
        let paper = efficiency_paper(&rows).unwrap();
        assert!((paper - 100.0 * 2.34 / 459.0).abs() < 1e-12 && format!("{paper:.2}") == "0.51", "{paper}");
        // The mean of the twelve per-row ratios: 0.571.
        let per_trial = efficiency_per_trial_mean(&rows).unwrap();
        assert_eq!(efficiencies_per_trial(&rows).len(), 12);
        assert_eq!(format!("{per_trial:.2}"), "0.57", "{per_trial}");
        assert!(efficiency_paper_se(&rows).unwrap() > 0.0);
    }

    #[test]
    fn a_trial_without_a_touch_counts_zero_displacement_in_the_papers_efficiency() {
        // A touch at 40 N moving 0.2 m; a 20 N push that slid the rock 0.3 m (no touch).
        let touch = PushOutcome { touch: true, displacement_m: 0.2, max_force_n: 40.0 };
        let slid = PushOutcome { touch: false, displacement_m: 0.3, max_force_n: 20.0 };
        // 100 · ((0.2 + 0) / 2) / ((40 + 20) / 2) = 0.3333; the touch alone: 0.5.
        assert!((efficiency_paper(&[touch, slid]).unwrap() - 100.0 * 0.1 / 30.0).abs() < 1e-12);
        assert_eq!(efficiency_per_trial_mean(&[touch, slid]), Some(0.5));
        assert_eq!(slid.displacement_paper_m(), 0.0);
        assert_eq!(efficiency_paper(&[]), None);
        assert_eq!(efficiency_per_trial_mean(&[slid]), None);
        assert_eq!(efficiency_paper_se(&[touch]), None);
        // Identical trials: no spread, se 0.
        assert_eq!(efficiency_paper_se(&[touch, touch]), Some(0.0));
    }

    #[test]
    fn the_ratio_of_means_se_matches_its_delta_method_by_hand() {
        // d = (0.1, 0.3), f = (20, 40): R = 0.2/30 = 1/150; s_d² = 0.02, s_f² = 200, s_df = 2;
        // var = 0.02 − 2·2/150 + 200/150² = 0.02 − 0.026667 + 0.008889 = 0.002222;
        // se = 100 · √(0.002222 / 2) / 30 = 0.11111.
        let p = [PushOutcome { touch: true, displacement_m: 0.1, max_force_n: 20.0 }, PushOutcome { touch: true, displacement_m: 0.3, max_force_n: 40.0 }];
        let se = efficiency_paper_se(&p).unwrap();
        assert!((se - 100.0 * (0.002_222_222_222 / 2.0f64).sqrt() / 30.0).abs() < 1e-6, "{se}");
    }

    #[test]
    fn the_slide_force_is_friction_times_weight_on_the_slope() {
        // 2 kg, μ 0.75 on 60°: 0.75 · 2 · 9.81 · 0.5 = 7.3575 N.
        assert!((slide_force(2.0, 0.75, 60f64.to_radians()) - 7.3575).abs() < 1e-9);
        let mut spec = crate::sim::scenario::WorldSpec::flat();
        assert_eq!(RockFacts::of(&spec), None);
        spec.ground_friction = 0.9;
        spec.rock = Some(crate::sim::rock::RockSpec {
            shape: crate::sim::rock::RockShape::Hull,
            vertices: vec![[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0], [0.0, 0.05, 0.04], [0.0, -0.05, -0.04]],
            mass_kg: 1.0,
            friction: 0.6,
            yaw: 0.0,
        });
        let f = RockFacts::of(&spec).unwrap();
        assert!((f.size_m - 0.2).abs() < 1e-12 && (f.height_m - 0.08).abs() < 1e-12, "{f:?}");
        // The terrain's 0.9 beats the rock's 0.6; flat: 0.9 · 1 · 9.81.
        assert_eq!(f.friction, 0.9);
        assert!((f.slide_force_n - 8.829).abs() < 1e-9);
    }

    /// A foot that slides on the ground under WP1 (0.075 m up) and stops 0.03 m short of it
    /// horizontally: 0.03 m in x, y, √(0.03² + 0.075²) ≈ 0.0808 m in all; no push, no errors.
    #[test]
    fn horizontal_waypoint_errors_leave_the_height_out() {
        let wp = [[0.20, -0.30, 0.0], [0.30, -0.20, 0.075], [0.45, -0.30, 0.075], [0.20, -0.30, 0.0]];
        let t = vec![
            s(0.0, Phase::Push, [0.0, 0.0], 0.0, [0.20, -0.30, 0.0], 0.0, [0.5, -0.2]),
            s(1.0, Phase::Push, [0.0, 0.0], 0.0, [0.27, -0.20, 0.0], 0.0, [0.5, -0.2]),
        ];
        let xy = waypoint_errors_xy(&t, &wp).unwrap();
        let all = waypoint_errors(&t, &wp).unwrap();
        assert!(xy[0].abs() < 1e-12 && (xy[1] - 0.03).abs() < 1e-12, "{xy:?}");
        assert!((all[1] - 0.03f64.hypot(0.075)).abs() < 1e-12, "{all:?}");
        assert!((xy[2] - 0.18f64.hypot(0.10)).abs() < 1e-12, "WP2 from (0.27, −0.20): {xy:?}");
        let before: Vec<TraceSample> = t.iter().map(|x| TraceSample { phase: Phase::Settle, ..*x }).collect();
        assert_eq!(waypoint_errors_xy(&before, &wp), None);
    }

    #[test]
    fn table_row_of_a_hand_made_trace() {
        let (t, targets) = trace();
        let row = table_row(&t, &targets);
        assert!((row.position_error_m.unwrap() - 0.05).abs() < 1e-12, "{row:?}");
        assert!((row.yaw_error_deg.unwrap() - 5.0).abs() < 1e-9);
        // Navigation reported arrival at 1.5 s: the sample at 2.0 s, (0.9, 0.1) against (1.0, 0.0), 90° off.
        assert!((row.position_error_nav_m.unwrap() - 0.1f64.hypot(0.1)).abs() < 1e-12);
        assert!((row.yaw_error_nav_deg.unwrap() - 90.0).abs() < 1e-9);
        let wp = row.waypoint_errors_m.unwrap();
        assert!(wp[0].abs() < 1e-12 && (wp[1] - 0.01).abs() < 1e-12 && wp[2].abs() < 1e-12 && wp[3].abs() < 1e-12, "{wp:?}");
        assert_eq!(row.waypoint_errors_xy_m.map(|w| w.map(|e| (e * 1e9).round())), Some([0.0, 1e7, 0.0, 0.0]), "the foot passed at WP1's height");
        // The Pedipulate sample lies a second before the trigger, outside the idle window: idle unknown, 0 taken.
        assert_eq!((row.foot_idle_n, row.max_force_n), (None, Some(40.0)), "the 3 N in Pedipulate does not count; the push's 40 N does");
        assert_eq!((row.leg_rock_force_max_n, row.foot_rock_force_max_n), (Some(40.0), Some(40.0)));
        assert!(row.touch);
        assert!((row.displacement_m.unwrap() - 0.5).abs() < 1e-12);
        assert!((row.efficiency.unwrap() - 100.0 * 0.5 / 40.0).abs() < 1e-12);
        assert_eq!(row.rock_moved_before_push_m, Some(0.0), "the rock lay still until the push");
        // Bumped 0.03/0.04 m while walking in: 0.05 m, whatever the push did after.
        let mut bumped = t.clone();
        for x in bumped.iter_mut().skip(2) {
            let r = x.p_rock_w.unwrap();
            x.p_rock_w = Some([r[0] + 0.03, r[1] + 0.04, r[2]]);
        }
        assert!((table_row(&bumped, &targets).rock_moved_before_push_m.unwrap() - 0.05).abs() < 1e-12);
        // No arrival reported (teleported): no navigation errors, the switch's stay.
        let teleported = table_row(&t, &Targets { nav_arrival_t_s: None, ..targets });
        assert_eq!((teleported.position_error_nav_m, teleported.position_error_m), (None, row.position_error_m));
    }

    #[test]
    fn the_touch_is_the_foot_sensors_rise_over_its_idle_reading_and_25_n_is_a_touch() {
        let (mut t, targets) = trace();
        // The foot rests on the ground at home reading 12 N over the last 0.25 s of Pedipulate.
        let idle = |t_s: f64| TraceSample { t_s, phase: Phase::Pedipulate, fr_foot_sensor_n: 12.0, fr_foot_sensor_peak_n: 12.0, fr_foot_rock_peak_n: 0.0, fr_rock_force_n: 0.0, fr_rock_peak_n: 0.0, ..t[4] };
        t.splice(5..5, [idle(4.76), idle(4.88)]);
        // The push peaks at 37 N on the sensor: 25 N over idle, a touch exactly at the threshold.
        for x in t.iter_mut().filter(|x| x.phase == Phase::Push) {
            x.fr_foot_sensor_peak_n = x.fr_foot_sensor_peak_n.min(37.0);
        }
        let row = table_row(&t, &targets);
        assert_eq!(row.foot_idle_n, Some(12.0));
        assert_eq!(row.max_force_n, Some(25.0));
        assert!(row.touch, "25.0 N is a touch (Table III, row 3)");
        // 36.9 N: 24.9 over idle, no touch, no efficiency.
        t[8].fr_foot_sensor_peak_n = 36.9;
        let row = table_row(&t, &targets);
        assert!(!row.touch && row.efficiency.is_none(), "{row:?}");
        assert!((row.max_force_n.unwrap() - 24.9).abs() < 1e-12);
    }

    #[test]
    fn a_calf_only_contact_is_not_a_touch() {
        // The calf presses the rock with 60 N through the push; the foot touches nothing.
        let (mut t, targets) = trace();
        for x in t.iter_mut() {
            (x.fr_foot_sensor_n, x.fr_foot_sensor_peak_n, x.fr_foot_rock_peak_n) = (0.0, 0.0, 0.0);
            if x.phase == Phase::Push {
                (x.fr_rock_force_n, x.fr_rock_peak_n) = (60.0, 60.0);
            }
        }
        let row = table_row(&t, &targets);
        assert!(!row.touch);
        assert_eq!((row.max_force_n, row.leg_rock_force_max_n, row.foot_rock_force_max_n), (Some(0.0), Some(60.0), Some(0.0)));
        assert_eq!(row.efficiency, None);
    }

    #[test]
    fn the_peak_between_samples_decides_the_touch_and_return_home_does_not_count() {
        // Every 50 Hz sample reads at most 20 N, but one sample's 5 ms ticks peaked at 31 N.
        let (mut t, targets) = trace();
        for x in t.iter_mut() {
            x.fr_foot_sensor_n = x.fr_foot_sensor_n.min(20.0);
            x.fr_foot_sensor_peak_n = x.fr_foot_sensor_n;
        }
        t[7].fr_foot_sensor_peak_n = 31.0;
        let row = table_row(&t, &targets);
        assert_eq!(row.max_force_n, Some(31.0));
        assert!(row.touch);
        // The same peak after the spline ended (ReturnHome) is no touch.
        t[7].fr_foot_sensor_peak_n = 20.0;
        t[9].fr_foot_sensor_peak_n = 31.0;
        let row = table_row(&t, &targets);
        assert_eq!(row.max_force_n, Some(20.0));
        assert!(!row.touch);
    }

    #[test]
    fn an_aborted_trial_has_no_push_columns() {
        let (t, targets) = trace();
        // A trial that failed while navigating: pose error from the last Navigate sample, nothing else.
        let row = table_row(&t[..3], &targets);
        let (d, _) = pose_error(&t[2], [1.0, 0.0], 100f64.to_radians());
        assert_eq!(row.position_error_m, Some(d));
        assert!((row.yaw_error_deg.unwrap() - 90.0).abs() < 1e-9);
        assert_eq!((row.waypoint_errors_m, row.max_force_n, row.displacement_m, row.touch), (None, None, None, false));
        assert_eq!(PushOutcome::of(&row), None, "a trial that never pushed is no push in the aggregates");
        assert_eq!(table_row(&t[..1], &Targets::default()).position_error_m, None);
    }
}
