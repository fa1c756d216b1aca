//! From what perception found to what the robot does (paper III-C, last paragraph): the pushing
//! heading from the target's local slope, the base-pose goal (Algorithm 1), the contact point for
//! each strategy at that goal, and the push spline (Algorithm 2) for the selected one.

use std::borrow::Cow;

use nalgebra::{Point3, Rotation2, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::base_pose::{self, BasePoseConfig, BasePoseGoal, HeadingSource};
use super::contact::{self, ContactQueries, Strategy, PushBox};
use super::spline::{self, PushSpline, PushSplineConfig, SplineError};
use crate::perception::{ConfigError, Perception};

/// Contact-point settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactConfig {
    /// The strategy whose point feeds the spline.
    pub strategy: Strategy,
    /// Base height above the ground at the goal, for the closest-to-base query, m (Go2 stance).
    pub base_height_m: f64,
    /// Not in the paper (off): the surface strategies choose among the points whose x, y at the goal
    /// lie inside the executor's push box (`spline.push_min` … `push_max`), the points it can command
    /// unclamped; with none inside, among all. go2_rl_ws clamps the closest surface point into that
    /// box, which moves it into the rock when it lies left of y = −0.15 m or nearer than x = 0.20 m.
    /// Measured and left off: `docs/tuning.md`.
    pub within_push_box: bool,
    /// Not in the paper (off): the surface strategies choose among the points no higher above the
    /// ground than the spline's cap δ_h (`spline.z_cap_m`), the points of the surface the capped spline
    /// can reach; with none that low, among all. Without it a point high on the rock (the closest to a
    /// base 0.27 m up usually is) keeps its x, y while its z is capped, which puts WP1 inside a rock
    /// whose face bulges out below that point. Measured and left off: `docs/tuning.md`.
    pub within_cap_height: bool,
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self { strategy: Strategy::ClosestToBase, base_height_m: 0.27, within_push_box: false, within_cap_height: false }
    }
}

/// All affordance settings (TOML table `[affordance]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AffordanceConfig {
    pub base_pose: BasePoseConfig,
    pub contact: ContactConfig,
    pub spline: PushSplineConfig,
    /// Points in the reported spline, evenly spaced over [0, T], ends included.
    pub spline_samples: usize,
}

impl Default for AffordanceConfig {
    fn default() -> Self {
        Self {
            base_pose: BasePoseConfig::default(),
            contact: ContactConfig::default(),
            spline: PushSplineConfig::default(),
            spline_samples: 41,
        }
    }
}

impl AffordanceConfig {
    /// Checks every value, naming the first bad key and why.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |key: &'static str, reason: &str| Err(ConfigError::Invalid { key, reason: reason.into() });
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let b = &self.base_pose;
        if !finite(&b.command_box_min_b) || !finite(&b.command_box_max_b) || (0..3).any(|i| b.command_box_min_b[i] > b.command_box_max_b[i]) {
            return bad("affordance.base_pose.command_box_*", "corners must be finite with min ≤ max");
        }
        if b.p_ee_d_b.is_some_and(|p| !finite(&p)) {
            return bad("affordance.base_pose.p_ee_d_b", "must be three finite numbers (m, base frame)");
        }
        if b.size_aware_ref_m.is_some_and(|r| !(r.is_finite() && (0.0..=0.5).contains(&r))) {
            return bad("affordance.base_pose.size_aware_ref_m", "must be a depth in [0, 0.5] m");
        }
        if !finite(&b.q_ee_wxyz) || b.q_ee_wxyz.iter().map(|v| v * v).sum::<f64>() < 1e-12 {
            return bad("affordance.base_pose.q_ee_wxyz", "must be a finite, non-zero quaternion");
        }
        if !(b.min_slope_rad.is_finite() && b.min_slope_rad >= 0.0) {
            return bad("affordance.base_pose.min_slope_rad", "must be an angle ≥ 0 in radians");
        }
        if !self.contact.base_height_m.is_finite() {
            return bad("affordance.contact.base_height_m", "must be finite");
        }
        let s = &self.spline;
        if !(s.duration_s.is_finite() && s.duration_s > 0.0) {
            return bad("affordance.spline.duration_s", "the push needs a positive duration in seconds");
        }
        if !s.z_cap_m.is_finite() {
            return bad("affordance.spline.z_cap_m", "must be finite");
        }
        if ![&s.home, &s.offset, &s.push_min, &s.push_max].iter().all(|v| finite(&v[..])) || (0..3).any(|i| s.push_min[i] > s.push_max[i]) {
            return bad("affordance.spline", "home, offset and push ranges must be finite with push_min ≤ push_max");
        }
        Ok(())
    }
}

/// The robot's base pose in the cloud's frame (the origin and identity for a base-frame cloud).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotPose {
    pub p_w: Point3<f64>,
    pub q_w: UnitQuaternion<f64>,
}

/// What the robot should do about the target.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Index of the target in `Perception::clusters`.
    pub target: usize,
    /// Pushing heading ψ, world frame, rad.
    pub push_heading_w: f64,
    pub heading_source: HeadingSource,
    pub goal: BasePoseGoal,
    /// The contact point of every strategy, world frame, in `Strategy::ALL` order.
    pub contacts: Vec<(Strategy, Point3<f64>)>,
    /// The strategy whose point feeds the spline.
    pub strategy: Strategy,
    /// p_push after clamping: x, y in the goal base frame, z above the ground, m.
    pub p_push_b: Vector3<f64>,
    pub spline: PushSpline,
}

impl Plan {
    /// The contact point of `strategy`, world frame.
    pub fn contact(&self, strategy: Strategy) -> Option<Point3<f64>> {
        self.contacts.iter().find(|(s, _)| *s == strategy).map(|(_, p)| *p)
    }
}

/// Plans the push on the perceived target; `Ok(None)` when there is no target.
pub fn plan(perception: &Perception, robot: &RobotPose, cfg: &AffordanceConfig) -> Result<Option<Plan>, SplineError> {
    let (Some(choice), Some(cluster)) = (perception.target, perception.target_cluster()) else { return Ok(None) };
    let points = cluster.points(&perception.cloud.points);
    let o_w = cluster.centre;
    let (slope_rad, ascent) = cluster.ground.map_or((0.0, None), |g| (g.slope_rad(), g.ascent_dir_xy()));
    let (psi, heading_source) = base_pose::push_heading(ascent, slope_rad, &o_w, &robot.p_w, &cfg.base_pose);
    let goal = base_pose::base_pose_goal(psi, &robot.p_w, &robot.q_w, &o_w, &cfg.base_pose.p_ee_d_for(&points, &o_w, psi), &cfg.base_pose.q_ee());
    plan_on_points(perception, choice.index, &points, psi, heading_source, goal, cfg)
}

/// The plan for `base`'s target with the pushing heading forced to `psi` (world, rad): Algorithm 1
/// for ψ from the base pose `robot`, the contact points at that goal, the spline of the chosen one
/// (`felis mission --push-heading-deg`, `felis experiment approach`); `None` when the strategy
/// finds no point there.
pub fn with_heading(perception: &Perception, base: &Plan, robot: &RobotPose, cfg: &AffordanceConfig, psi: f64) -> Option<Plan> {
    let cluster = &perception.clusters[base.target];
    let points = cluster.points(&perception.cloud.points);
    let o_w = cluster.centre;
    let psi = super::transforms::wrap_to_pi(psi);
    let goal = base_pose::base_pose_goal(psi, &robot.p_w, &robot.q_w, &o_w, &cfg.base_pose.p_ee_d_for(&points, &o_w, psi), &cfg.base_pose.q_ee());
    plan_on_points(perception, base.target, &points, psi, base.heading_source, goal, cfg).ok().flatten()
}

/// The contact points at `goal` on target `target` (pushed along `psi`), and the spline of the
/// configured strategy's point; `Ok(None)` when that strategy finds no point. Shared by [`plan`]
/// and plans with a forced heading (`felis experiment approach`).
pub fn plan_at_goal(
    perception: &Perception,
    target: usize,
    psi: f64,
    heading_source: HeadingSource,
    goal: BasePoseGoal,
    cfg: &AffordanceConfig,
) -> Result<Option<Plan>, SplineError> {
    let points = perception.clusters[target].points(&perception.cloud.points);
    plan_on_points(perception, target, &points, psi, heading_source, goal, cfg)
}

/// [`plan_at_goal`] on the target's points, already collected (`plan` has them for p_ee,d).
fn plan_on_points(
    perception: &Perception,
    target: usize,
    points: &[Point3<f64>],
    psi: f64,
    heading_source: HeadingSource,
    goal: BasePoseGoal,
    cfg: &AffordanceConfig,
) -> Result<Option<Plan>, SplineError> {
    let cluster = &perception.clusters[target];
    let o_w = cluster.centre;
    // The ground: the local plane when known, else the object's lowest point. Heights are the
    // command frame's z (`policy::foot_target`), above the ground under the goal base, not under
    // the point: where the base stands uphill of the rock, as Algorithm 1 puts it, the rock's
    // ground lies lower by the distance times the slope's tangent.
    let floor_z = cluster.features.aabb.min.z;
    let ground_z = |x: f64, y: f64| cluster.ground.map_or(floor_z, |g| g.z_at(x, y));
    let z_ground_base = ground_z(goal.p_goal_w.x, goal.p_goal_w.y);
    let height = |p: &Point3<f64>| p.z - z_ground_base;
    let queries = ContactQueries::at_goal(
        &goal.p_goal_w.xy(),
        goal.yaw_goal_w,
        ground_z,
        cfg.contact.base_height_m,
        &Vector3::from(cfg.spline.home),
    );
    let mut surface = Cow::Borrowed(points);
    if cfg.contact.within_push_box {
        surface = PushBox::at_goal(&goal.p_goal_w.xy(), goal.yaw_goal_w, &cfg.spline).surface(surface);
    }
    if cfg.contact.within_cap_height {
        surface = contact::keep_or_all(surface, |p| height(p) <= cfg.spline.z_cap_m);
    }
    let contacts: Vec<(Strategy, Point3<f64>)> = Strategy::ALL
        .into_iter()
        .filter_map(|s| contact::contact_point(s, &surface, &o_w, &queries).map(|p| (s, p)))
        .collect();
    let Some(p_contact_w) = contacts.iter().find(|(s, _)| *s == cfg.contact.strategy).map(|(_, p)| *p) else {
        return Ok(None);
    };
    let xy_b = Rotation2::new(-goal.yaw_goal_w) * (p_contact_w.coords.xy() - goal.p_goal_w.xy());
    let p_push_b = spline::clamp_push_point(&Vector3::new(xy_b.x, xy_b.y, height(&p_contact_w)), &cfg.spline);
    let spline = PushSpline::from_config(&p_push_b, &cfg.spline)?;
    Ok(Some(Plan { target, push_heading_w: psi, heading_source, goal, contacts, strategy: cfg.contact.strategy, p_push_b, spline }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::synthetic::{self, SceneSpec};
    use crate::perception::{PerceptionConfig, perceive};
    use nalgebra::Vector2;

    fn scene_plan(cfg: &AffordanceConfig) -> (SceneSpec, Perception, Plan) {
        let spec = SceneSpec::rock_on_slope(20_000, 8);
        let p = perceive(&synthetic::generate(&spec).points, &Point3::origin(), &PerceptionConfig::default());
        let plan = plan(&p, &RobotPose::default(), cfg).unwrap().unwrap();
        (spec, p, plan)
    }

    /// Slope rising toward 225°: push heading 45° (down-slope), goal up-slope of the rock.
    #[test]
    fn rock_on_slope_gives_a_downhill_push_from_above() {
        let (spec, p, plan) = scene_plan(&AffordanceConfig::default());
        assert_eq!(plan.heading_source, HeadingSource::Slope);
        assert!((plan.push_heading_w - 45f64.to_radians()).abs() < 2f64.to_radians(), "{}", plan.push_heading_w.to_degrees());
        let o = p.clusters[plan.target].centre;
        let up = (plan.goal.p_goal_w.xy() - o.coords.xy()).dot(&spec.ascent_dir());
        assert!(up > 0.3, "goal is up-slope of the object by {up} m");
        // The base-frame goal equals the world goal here (robot at the origin, identity attitude).
        assert!((plan.goal.p_goal_b - plan.goal.p_goal_w.xy()).norm() < 1e-12);
        // Contact points lie on the rock; the closest-to-base one faces the goal.
        let c_base = plan.contact(Strategy::ClosestToBase).unwrap();
        assert!((c_base - o).xy().norm() < 0.3);
        let goal_xy = plan.goal.p_goal_w.xy();
        assert!((c_base.coords.xy() - goal_xy).norm() < (o.coords.xy() - goal_xy).norm());
        assert_eq!(plan.contact(Strategy::Centre), Some(o));
        // p_push is inside the executor box, and the spline starts and ends at home.
        let s = &AffordanceConfig::default().spline;
        assert!((0..3).all(|i| plan.p_push_b[i] >= s.push_min[i] && plan.p_push_b[i] <= s.push_max[i]));
        let wp = plan.spline.waypoints();
        assert!((wp[0] - Vector3::from(s.home)).norm() < 1e-12);
        assert!((wp[1] - Vector3::new(plan.p_push_b.x, plan.p_push_b.y, plan.p_push_b.z.min(0.075))).norm() < 1e-12);
    }

    #[test]
    fn strategy_selects_the_spline_point() {
        let cfg = AffordanceConfig { contact: ContactConfig { strategy: Strategy::ClosestToFoot, ..ContactConfig::default() }, ..AffordanceConfig::default() };
        let (_, _, foot) = scene_plan(&cfg);
        let (_, _, base) = scene_plan(&AffordanceConfig::default());
        assert_eq!(foot.strategy, Strategy::ClosestToFoot);
        assert_eq!(foot.contacts, base.contacts, "all strategies are always reported");
        let rotate = |p: Point3<f64>, g: &BasePoseGoal| Rotation2::new(-g.yaw_goal_w) * (p.coords.xy() - g.p_goal_w.xy());
        let expect: Vector2<f64> = rotate(foot.contact(Strategy::ClosestToFoot).unwrap(), &foot.goal);
        let clamped = spline::clamp_push_point(&Vector3::new(expect.x, expect.y, 0.0), &cfg.spline);
        assert!((foot.p_push_b.xy() - clamped.xy()).norm() < 1e-12);
    }

    /// On the slope scene the closest-to-base point lies outside the push box and is clamped into
    /// the rock; inside the box, the chosen point is one the executor commands as it is.
    #[test]
    fn within_the_push_box_the_contact_point_needs_no_clamp() {
        let in_goal_frame = |plan: &Plan| {
            let c = plan.contact(Strategy::ClosestToBase).unwrap();
            Rotation2::new(-plan.goal.yaw_goal_w) * (c.coords.xy() - plan.goal.p_goal_w.xy())
        };
        let (_, _, plain) = scene_plan(&AffordanceConfig::default());
        assert!((plain.p_push_b.xy() - in_goal_frame(&plain)).norm() > 0.01, "clamped by default: {:?} from {:?}", plain.p_push_b, in_goal_frame(&plain));
        let cfg = AffordanceConfig { contact: ContactConfig { within_push_box: true, ..ContactConfig::default() }, ..AffordanceConfig::default() };
        let (_, _, inside) = scene_plan(&cfg);
        assert!((inside.p_push_b.xy() - in_goal_frame(&inside)).norm() < 1e-12, "{:?}", inside.p_push_b);
        assert_eq!(inside.goal, plain.goal, "the base-pose goal does not depend on it");
    }

    /// With δ_h at 0.04 m the slope scene's closest-to-base point lies above it, so WP1 keeps its x, y
    /// at a capped z; within the cap height the chosen point is a surface point the spline reaches
    /// as it is, on the same rock and nearer the ground.
    #[test]
    fn within_the_cap_height_the_contact_point_is_not_capped() {
        let cap = 0.04;
        let mut base = AffordanceConfig::default();
        base.spline.z_cap_m = cap;
        let (_, _, plain) = scene_plan(&base);
        assert!(plain.p_push_b.z > cap, "the default point is above the cap: {:?}", plain.p_push_b);
        let cfg = AffordanceConfig { contact: ContactConfig { within_cap_height: true, ..ContactConfig::default() }, ..base };
        let (_, p, low) = scene_plan(&cfg);
        assert!(low.p_push_b.z <= cap && low.p_push_b.z > cap - 0.03, "the highest allowed band is nearest the base: {:?}", low.p_push_b);
        assert!((low.spline.waypoints()[1] - low.p_push_b).norm() < 1e-12, "WP1 is the point itself");
        let c = low.contact(Strategy::ClosestToBase).unwrap();
        assert!(p.target_cluster().unwrap().points(&p.cloud.points).contains(&c), "a surface point");
        assert_eq!(low.goal, plain.goal, "the base-pose goal does not depend on it");
        assert_eq!(low.contact(Strategy::Centre), plain.contact(Strategy::Centre));
    }

    /// p_push's z is the command frame's: the contact point's height above the ground under the goal
    /// base, not above the plane under the point (on the 8° scene the two differ).
    #[test]
    fn the_push_height_is_above_the_ground_under_the_goal_base() {
        let (_, p, plan) = scene_plan(&AffordanceConfig::default());
        let c = plan.contact(Strategy::ClosestToBase).unwrap();
        let g = p.target_cluster().unwrap().ground.unwrap();
        let z = c.z - g.z_at(plan.goal.p_goal_w.x, plan.goal.p_goal_w.y);
        assert!((plan.p_push_b.z - z.clamp(0.0, 0.30)).abs() < 1e-12, "{} against {z}", plan.p_push_b.z);
        assert!((g.height_of(&c) - z).abs() > 0.01, "the heights differ on the slope: {} against {z}", g.height_of(&c));
    }

    #[test]
    fn no_target_no_plan() {
        let p = perceive(&[], &Point3::origin(), &PerceptionConfig::default());
        assert!(plan(&p, &RobotPose::default(), &AffordanceConfig::default()).unwrap().is_none());
    }

    #[test]
    fn validate_names_the_bad_key() {
        assert!(AffordanceConfig::default().validate().is_ok());
        let mut cfg = AffordanceConfig::default();
        cfg.spline.duration_s = 0.0;
        assert!(cfg.validate().unwrap_err().to_string().contains("affordance.spline.duration_s"));
    }
}
