//! The route to the base-pose goal (paper III-B, V "Testing"): intermediate navigation goals that
//! bring the base in from behind the goal, along the pushing heading, and around the object when
//! the straight way passes through it.
//!
//! Not in the paper, whose navigation policy sees only the goal (10-D observation, no obstacle) and
//! whose robot started in front of the rock. Measured here over 100 `felis experiment trials`: with
//! the goal sent directly the base walked into the rock on the way in 23 times (the rock moved
//! before the push: the *bumped* column) and 21 pushes touched; with the route 4 and 34, since the
//! goal lies 0.4 m from the object's centre and the robot starts on whatever side it saw the rock
//! from. `[approach] enabled = false` in a mission config sends the goal directly, as the paper. The route is pure geometry on the plan (goal,
//! heading, object centre and footprint radius): a point `pre_goal_m` behind the goal on the
//! pushing heading, and before it one point beside the object when the segment to it comes within
//! the object's radius plus `clearance_m`. Hand-written: one disc and two segments, no planner
//! crate needed.

use serde::{Deserialize, Serialize};

/// Settings of the route.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ApproachConfig {
    /// Route through intermediate goals (false: the goal is sent directly, as the paper).
    pub enabled: bool,
    /// The pre-goal lies this far behind the goal on the pushing heading, m.
    pub pre_goal_m: f64,
    /// The base's centre keeps this far from the object's footprint on the way to the pre-goal, m.
    /// More than the Go2's half length (~0.3 m to the front feet) since the navigation policy does
    /// not walk straight lines (`docs/tuning.md`).
    pub clearance_m: f64,
    /// An intermediate goal counts as passed within this distance, m (no heading required).
    pub via_reach_m: f64,
    /// The object's footprint radius is taken as at least this, m (seen from afar, a rock's
    /// cluster is its near side: 0.095 m measured for a rock of 0.15 m).
    pub min_object_radius_m: f64,
    /// A base within this angle of straight behind the goal (the direction from the goal to the
    /// base against the reversed heading) goes straight in, degrees.
    pub direct_cone_deg: f64,
}

impl Default for ApproachConfig {
    fn default() -> Self {
        Self { enabled: true, pre_goal_m: 0.6, clearance_m: 0.50, via_reach_m: 0.25, min_object_radius_m: 0.15, direct_cone_deg: 30.0 }
    }
}

impl ApproachConfig {
    /// Checks the values, naming the first bad one.
    pub fn validate(&self) -> Result<(), super::MissionConfigError> {
        let invalid = |m: String| Err(super::MissionConfigError::Invalid(m));
        for (k, v) in [("pre_goal_m", self.pre_goal_m), ("clearance_m", self.clearance_m), ("via_reach_m", self.via_reach_m), ("min_object_radius_m", self.min_object_radius_m)] {
            if !(v.is_finite() && v > 0.0) {
                return invalid(format!("mission.approach.{k} = {v} must be a positive number"));
            }
        }
        if !(self.direct_cone_deg.is_finite() && (0.0..=90.0).contains(&self.direct_cone_deg)) {
            return invalid(format!("mission.approach.direct_cone_deg = {} must be within 0..=90", self.direct_cone_deg));
        }
        Ok(())
    }
}

/// One intermediate navigation goal: world position and heading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Waypoint {
    /// Position, world xy, m.
    pub p_w: [f64; 2],
    /// Heading, world, rad.
    pub yaw_w: f64,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// Distance from `c` to the segment `a`–`b`, m.
pub fn segment_distance(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let ab = sub(b, a);
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 { (((c[0] - a[0]) * ab[0] + (c[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    norm(sub(c, [a[0] + t * ab[0], a[1] + t * ab[1]]))
}

/// The intermediate goals from the base at `p_base_w` to the goal (`p_goal_w`, heading
/// `yaw_goal_w`) around an object at `p_obj_w` of footprint radius `r_obj_m`; the goal itself is
/// not in the list. Empty when the base is already behind the goal (within `direct_cone_deg` of
/// the reversed heading and at least `pre_goal_m` back or as far as the pre-goal), or when
/// the route is disabled.
pub fn route(p_base_w: [f64; 2], p_goal_w: [f64; 2], yaw_goal_w: f64, p_obj_w: [f64; 2], r_obj_m: f64, cfg: &ApproachConfig) -> Vec<Waypoint> {
    if !cfg.enabled {
        return Vec::new();
    }
    let heading = [yaw_goal_w.cos(), yaw_goal_w.sin()];
    let back = sub(p_base_w, p_goal_w);
    let behind = -(back[0] * heading[0] + back[1] * heading[1]);
    let d_back = norm(back);
    if d_back < 1e-9 || (behind > 0.0 && behind >= d_back * cfg.direct_cone_deg.to_radians().cos()) {
        return Vec::new(); // at the goal, or coming in from behind it already
    }
    let p_pre = [p_goal_w[0] - cfg.pre_goal_m * heading[0], p_goal_w[1] - cfg.pre_goal_m * heading[1]];
    let pre = Waypoint { p_w: p_pre, yaw_w: yaw_goal_w };
    if norm(sub(p_base_w, p_pre)) <= cfg.via_reach_m {
        return vec![pre];
    }
    let keep_off = r_obj_m.max(cfg.min_object_radius_m) + cfg.clearance_m;
    if segment_distance(p_base_w, p_pre, p_obj_w) >= keep_off {
        return vec![pre];
    }
    // Beside the object, on the side of the straight way the base is already on: perpendicular to
    // it, through the object's centre, 1.2 × the keep-off distance out (both legs then clear the
    // disc unless the base starts next to it).
    let d = sub(p_pre, p_base_w);
    let len = norm(d).max(1e-9);
    let n = [-d[1] / len, d[0] / len];
    let to_obj = sub(p_obj_w, p_base_w);
    let side = if to_obj[0] * n[0] + to_obj[1] * n[1] > 0.0 { -1.0 } else { 1.0 };
    let r = 1.2 * keep_off;
    let p_via = [p_obj_w[0] + side * r * n[0], p_obj_w[1] + side * r * n[1]];
    let to_pre = sub(p_pre, p_via);
    vec![Waypoint { p_w: p_via, yaw_w: to_pre[1].atan2(to_pre[0]) }, pre]
}

/// The object's footprint radius from its box's horizontal half extents, m.
pub fn footprint_radius(half_extents: [f64; 2]) -> f64 {
    half_extents[0].hypot(half_extents[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    const CFG: ApproachConfig = ApproachConfig { enabled: true, pre_goal_m: 0.6, clearance_m: 0.30, via_reach_m: 0.25, min_object_radius_m: 0.15, direct_cone_deg: 30.0 };

    #[test]
    fn segment_distance_of_hand_checked_cases() {
        assert!((segment_distance([0.0, 0.0], [2.0, 0.0], [1.0, 0.5]) - 0.5).abs() < 1e-12, "beside the middle");
        assert!((segment_distance([0.0, 0.0], [2.0, 0.0], [3.0, 0.0]) - 1.0).abs() < 1e-12, "past the end");
        assert!((segment_distance([0.0, 0.0], [2.0, 0.0], [-0.3, 0.4]) - 0.5).abs() < 1e-12, "before the start");
        assert!((segment_distance([1.0, 1.0], [1.0, 1.0], [1.0, 2.0]) - 1.0).abs() < 1e-12, "a point");
    }

    #[test]
    fn a_base_behind_the_goal_goes_straight_in() {
        // Goal at the origin facing +x, object 0.4 m ahead; base 1.5 m behind, 0.3 m aside (11°).
        assert!(route([-1.5, 0.3], [0.0, 0.0], 0.0, [0.4, -0.1], 0.15, &CFG).is_empty());
        // Disabled: the goal directly, whatever the geometry.
        assert!(route([2.0, 0.0], [0.0, 0.0], 0.0, [0.4, 0.0], 0.15, &ApproachConfig { enabled: false, ..CFG }).is_empty());
    }

    #[test]
    fn a_base_to_the_side_gets_the_pre_goal_only() {
        // Base 1.5 m to the left of the goal: 90° off the reversed heading, the way to the
        // pre-goal (−0.6, 0) passes 1.1+ m from the object.
        let r = route([0.0, 1.5], [0.0, 0.0], 0.0, [0.4, -0.1], 0.15, &CFG);
        assert_eq!(r.len(), 1);
        assert!((r[0].p_w[0] + 0.6).abs() < 1e-12 && r[0].p_w[1].abs() < 1e-12 && r[0].yaw_w == 0.0, "{r:?}");
    }

    #[test]
    fn a_base_beyond_the_object_walks_around_it() {
        // Base 2 m ahead of the goal, the object between them: the straight way to the pre-goal
        // runs through the object's centre.
        let p_obj = [0.4, 0.0];
        let r = route([2.0, 0.05], [0.0, 0.0], 0.0, p_obj, 0.15, &CFG);
        assert_eq!(r.len(), 2, "{r:?}");
        let (via, pre) = (r[0], r[1]);
        assert!((pre.p_w[0] + 0.6).abs() < 1e-12 && pre.p_w[1].abs() < 1e-12);
        // The via point is beside the object, on the base's side (+y), 1.2 × 0.45 m out.
        assert!(via.p_w[1] > 0.5 && (norm(sub(via.p_w, p_obj)) - 1.2 * 0.45).abs() < 1e-9, "{via:?}");
        // Both legs keep the base's centre off the object's disc plus clearance.
        assert!(segment_distance([2.0, 0.05], via.p_w, p_obj) >= 0.45 - 1e-9);
        assert!(segment_distance(via.p_w, pre.p_w, p_obj) >= 0.45 - 1e-9);
        // The via point faces the pre-goal.
        let d = sub(pre.p_w, via.p_w);
        assert!((via.yaw_w - d[1].atan2(d[0])).abs() < 1e-12);
    }

    #[test]
    fn the_route_follows_the_heading() {
        // The same scene turned by 90°: the pre-goal is 0.6 m behind along −y.
        let r = route([0.0, -1.5], [0.0, 0.0], FRAC_PI_2, [0.0, 0.4], 0.15, &CFG);
        assert!(r.is_empty(), "behind the goal when facing +y: {r:?}");
        let r = route([1.5, 0.0], [0.0, 0.0], FRAC_PI_2, [0.0, 0.4], 0.15, &CFG);
        assert_eq!(r.len(), 1);
        assert!(r[0].p_w[0].abs() < 1e-12 && (r[0].p_w[1] + 0.6).abs() < 1e-12 && r[0].yaw_w == FRAC_PI_2);
    }

    #[test]
    fn footprint_radius_is_the_half_diagonal() {
        assert!((footprint_radius([0.3, 0.4]) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_settings_are_named() {
        assert!(CFG.validate().is_ok());
        assert!(ApproachConfig { pre_goal_m: -1.0, ..CFG }.validate().unwrap_err().to_string().contains("pre_goal_m"));
        assert!(ApproachConfig { direct_cone_deg: 120.0, ..CFG }.validate().unwrap_err().to_string().contains("direct_cone_deg"));
    }
}
