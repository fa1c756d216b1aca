//! Table III's columns from a mission trace (paper V "Testing", IV "Testing"): pure functions over
//! recorded samples, so they can be checked on a hand-made trace.
//!
//! * `position_error_m`, `yaw_error_deg`: the base against the base-pose goal at the last sample
//!   before pedipulation (end of Settle, or of Navigate when there was no Settle).
//! * `waypoint_errors_m`: for each of the spline's four waypoints (as commanded, clamped, command
//!   frame), the minimum distance the FR foot came to it during Push (the paper: "the minimum
//!   distance between the end effector and each intermediate waypoint during a full execution
//!   cycle").
//! * `waypoint_errors_xy_m` (not in the paper): the same minimum over the horizontal distance only
//!   (command-frame x, y), so a researcher can tell a foot that reached the point but stayed low
//!   from one that never got there.
//! * `max_force_n`: the peak FR-foot/rock contact force during Push and ReturnHome over every 5 ms
//!   control tick (200 Hz: the rate at which go2_rl_ws' loop reads the robot's `/lowstate` foot
//!   forces; the 50 Hz samples alone miss the short peaks of an impact); `touch`: that peak above
//!   [`TOUCH_FORCE_N`] (25 N, paper V).
//! * `displacement_m`: planar travel of the rock centre from the push's start to the last sample.
//! * `efficiency`: 100 · displacement / max force (paper IV), only for a touch (the paper prints "-"
//!   otherwise).
//! * `rock_moved_before_push_m` (not in the paper): planar travel of the rock centre from the first
//!   sample to the push's start — the approach bumped the rock when it is more than a few mm.
//! * [`RockFacts`] (not in the paper): the trial's rock as simulated — mass, size, friction and the
//!   force a steady push needs to slide it, which decides whether a push can reach the 25 N touch.

use serde::Serialize;

use super::phase::Phase;
use crate::sim::scenario::wrap_angle;

/// The interaction threshold force, N (paper V).
pub const TOUCH_FORCE_N: f64 = 25.0;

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
    /// FR-foot / rock contact force at this instant, N.
    pub fr_rock_force_n: f64,
    /// The largest FR-foot / rock contact force over the 5 ms control ticks since the previous
    /// sample, this instant included, N.
    pub fr_rock_peak_n: f64,
    /// Rock centre, world, m.
    pub p_rock_w: Option<[f64; 3]>,
}

/// What the metrics compare the trace against.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Targets {
    /// Base-pose goal: world xy, m, and yaw, rad.
    pub goal_w: Option<([f64; 2], f64)>,
    /// The spline's waypoints as commanded (clamped), command frame, m.
    pub waypoints_c: Option<[[f64; 3]; 4]>,
}

/// Table III's columns (those that come from the trace).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// Base to goal at the switch to pedipulation, m.
    pub position_error_m: Option<f64>,
    /// |heading error| at the switch, degrees.
    pub yaw_error_deg: Option<f64>,
    /// Peak force above 25 N.
    pub touch: bool,
    /// Minimum foot distance to WP0..WP3 during the push, m.
    pub waypoint_errors_m: Option<[f64; 4]>,
    /// Minimum horizontal (x, y) foot distance to WP0..WP3 during the push, m.
    pub waypoint_errors_xy_m: Option<[f64; 4]>,
    /// Peak FR-foot / rock force during Push and ReturnHome, N.
    pub max_force_n: Option<f64>,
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

/// Peak force over Push and ReturnHome, every control tick.
pub fn max_force(trace: &[TraceSample]) -> Option<f64> {
    let v: Vec<f64> = trace.iter().filter(|s| matches!(s.phase, Phase::Push | Phase::ReturnHome)).map(|s| s.fr_rock_peak_n).collect();
    (!v.is_empty()).then(|| v.iter().copied().fold(0.0, f64::max))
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
    (max_force_n > TOUCH_FORCE_N).then(|| 100.0 * displacement_m / max_force_n)
}

/// All of Table III's trace columns.
pub fn table_row(trace: &[TraceSample], targets: &Targets) -> TableRow {
    let (position_error_m, yaw_error_deg) = match (targets.goal_w, arrival_sample(trace)) {
        (Some((xy, yaw)), Some(s)) => {
            let (d, y) = pose_error(s, xy, yaw);
            (Some(d), Some(y.to_degrees()))
        }
        _ => (None, None),
    };
    let max_force_n = max_force(trace);
    let displacement_m = displacement(trace);
    let touch = max_force_n.is_some_and(|f| f > TOUCH_FORCE_N);
    TableRow {
        position_error_m,
        yaw_error_deg,
        touch,
        waypoint_errors_m: targets.waypoints_c.as_ref().and_then(|w| waypoint_errors(trace, w)),
        waypoint_errors_xy_m: targets.waypoints_c.as_ref().and_then(|w| waypoint_errors_xy(trace, w)),
        max_force_n,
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

    fn s(t: f64, phase: Phase, base: [f64; 2], yaw_deg: f64, foot: [f64; 3], force: f64, rock: [f64; 2]) -> TraceSample {
        TraceSample {
            t_s: t,
            phase,
            p_base_w: [base[0], base[1], 0.3],
            yaw: yaw_deg.to_radians(),
            foot_c: foot,
            foot_cmd_c: None,
            fr_rock_force_n: force,
            fr_rock_peak_n: force,
            p_rock_w: Some([rock[0], rock[1], 0.1]),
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
        (t, Targets { goal_w: Some(([1.0, 0.0], 100f64.to_radians())), waypoints_c: Some(wp) })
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
        let wp = row.waypoint_errors_m.unwrap();
        assert!(wp[0].abs() < 1e-12 && (wp[1] - 0.01).abs() < 1e-12 && wp[2].abs() < 1e-12 && wp[3].abs() < 1e-12, "{wp:?}");
        assert_eq!(row.waypoint_errors_xy_m.map(|w| w.map(|e| (e * 1e9).round())), Some([0.0, 1e7, 0.0, 0.0]), "the foot passed at WP1's height");
        assert_eq!(row.max_force_n, Some(40.0), "the 3 N in Pedipulate does not count; the push's 40 N does");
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
    }

    #[test]
    fn the_peak_between_samples_decides_the_touch() {
        // Every 50 Hz sample reads at most 20 N, but one sample's 5 ms ticks peaked at 31 N.
        let (mut t, targets) = trace();
        for x in t.iter_mut() {
            x.fr_rock_force_n = x.fr_rock_force_n.min(20.0);
            x.fr_rock_peak_n = x.fr_rock_force_n;
        }
        t[7].fr_rock_peak_n = 31.0;
        let row = table_row(&t, &targets);
        assert_eq!(row.max_force_n, Some(31.0));
        assert!(row.touch);
    }

    #[test]
    fn no_touch_no_efficiency_and_an_aborted_trial_has_no_push_columns() {
        let (mut t, targets) = trace();
        for x in t.iter_mut() {
            x.fr_rock_force_n = x.fr_rock_force_n.min(20.0);
            x.fr_rock_peak_n = x.fr_rock_peak_n.min(20.0);
        }
        let row = table_row(&t, &targets);
        assert!(!row.touch);
        assert_eq!(row.max_force_n, Some(20.0));
        assert_eq!(row.efficiency, None);
        // A trial that failed while navigating: pose error from the last Navigate sample, nothing else.
        let row = table_row(&t[..3], &targets);
        let (d, _) = pose_error(&t[2], [1.0, 0.0], 100f64.to_radians());
        assert_eq!(row.position_error_m, Some(d));
        assert!((row.yaw_error_deg.unwrap() - 90.0).abs() < 1e-9);
        assert_eq!((row.waypoint_errors_m, row.max_force_n, row.displacement_m, row.touch), (None, None, None, false));
        assert_eq!(table_row(&t[..1], &Targets::default()).position_error_m, None);
    }
}
