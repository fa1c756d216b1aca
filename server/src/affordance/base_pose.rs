//! Algorithm 1 (paper III-C, "Robot Base Pose Goal"): the base pose the navigation policy is sent
//! to, from the pushing heading ψ, the object centre o and the trained foot command p_ee,d.
//!
//! # Sign convention (what the robot does on a slope)
//! Paper V: "the navigation goal is defined along the surface gradient (direction of steepest
//! ascent), applying a robot morphology-dependent translational offset from the object's geometric
//! center keeping the object in robot's reach". So, with the default [`PushSense::Downhill`]:
//! * the pushing heading ψ is the direction of steepest **descent** (minus the gradient): the push
//!   runs along the gradient line, down the slope, with gravity;
//! * the robot **faces down-slope** (its goal yaw is ψ) and stands on the **uphill side** of the
//!   object, 0.45 m up-slope and 0.20 m to its left of it, so the object is ahead and to the right,
//!   where the front-right foot was trained to reach.
//!
//! [`PushSense::Uphill`] flips ψ (face up-slope, stand below the object) for experiments.
//! On level ground (slope under `min_slope_rad`) the gradient has no direction; ψ is then the
//! bearing from the robot to the object (approach straight on, push away from the robot).
//!
//! # Line 2
//! The paper writes `ComposeTransform(o, q01, p_ee,d, q_ee)`. Read literally, p_g = o + q01·p_ee,d
//! places the base so that the object lies at −p_ee,d in its frame (behind and left of the base),
//! out of the front-right foot's reach, contradicting V. We compose the object frame with the
//! inverse of the foot pose, T_WG = T_WO(ψ) · T_BE⁻¹, which is the same operation on the pose the
//! composition is meant to produce: at the goal the object centre sits exactly at p_ee,d in the
//! base frame, the mean of the pedipulation policy's training command box. The test
//! `object_lands_at_p_ee_d_in_goal_frame` pins this.

use nalgebra::{Point3, UnitQuaternion, UnitVector2, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::transforms::{compose_transform, invert_transform, quat_about_axis, quat_apply_inverse, wrap_to_pi, yaw_from_quat};

/// Which way along the gradient the object is pushed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PushSense {
    /// Push down the slope (face down-slope, stand uphill of the object). Paper V.
    #[default]
    Downhill,
    /// Push up the slope (face up-slope, stand downhill of the object).
    Uphill,
}

/// Where the pushing heading came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeadingSource {
    /// Along the terrain gradient.
    Slope,
    /// Level ground: the bearing from the robot to the object.
    Bearing,
}

/// Algorithm 1 settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BasePoseConfig {
    /// Lower corner of the pedipulation training command box, base frame, m.
    pub command_box_min_b: [f64; 3],
    /// Upper corner of the pedipulation training command box, base frame, m.
    pub command_box_max_b: [f64; 3],
    /// Desired end-effector orientation q_ee relative to the base, (w, x, y, z).
    pub q_ee_wxyz: [f64; 4],
    pub push_sense: PushSense,
    /// Below this slope the heading falls back to the robot→object bearing, rad.
    pub min_slope_rad: f64,
    /// p_ee,d given directly, base frame, m; `None`: the paper's mean of the command box,
    /// (0.45, −0.20, 0.15). The default (0.35, −0.20, 0.15) brings the object 10 cm nearer: under the
    /// robot's joint-limit monitor the foot reaches ~0.46–0.48 m ahead at most and the base backs off
    /// ~0.1 m while it reaches. The paper's real-robot section describes the same thing as "a robot
    /// morphology-dependent translational offset ... keeping the object in robot's reach". How it
    /// was chosen: `docs/tuning.md`.
    pub p_ee_d_b: Option<[f64; 3]>,
    /// Not in the paper (off: `None`): p_ee,d's x grows with the object, by how far its near face
    /// (toward the base, along ψ) lies from its centre beyond this reference depth, m; so a large
    /// object's face, not its centre, keeps its distance from the trunk (`p_ee_d_for`). Measured and
    /// left off: `docs/tuning.md`.
    pub size_aware_ref_m: Option<f64>,
}

impl Default for BasePoseConfig {
    fn default() -> Self {
        Self {
            command_box_min_b: [0.35, -0.30, 0.0],
            command_box_max_b: [0.55, -0.10, 0.30],
            q_ee_wxyz: [1.0, 0.0, 0.0, 0.0],
            push_sense: PushSense::Downhill,
            min_slope_rad: 1f64.to_radians(),
            p_ee_d_b: Some([0.35, -0.20, 0.15]),
            size_aware_ref_m: None,
        }
    }
}

impl BasePoseConfig {
    /// p_ee,d, base frame, m: `p_ee_d_b` when set, else the mean (centre) of the training
    /// command box (the paper).
    pub fn p_ee_d_b(&self) -> Vector3<f64> {
        if let Some(p) = self.p_ee_d_b {
            return Vector3::from(p);
        }
        (Vector3::from(self.command_box_min_b) + Vector3::from(self.command_box_max_b)) / 2.0
    }

    /// p_ee,d for an object with centre `o_w` and points `points_w` pushed along ψ: [`Self::p_ee_d_b`],
    /// its x moved by the near face's depth beyond `size_aware_ref_m` when that is set.
    pub fn p_ee_d_for(&self, points_w: &[Point3<f64>], o_w: &Point3<f64>, psi: f64) -> Vector3<f64> {
        let mut p = self.p_ee_d_b();
        if let Some(reference) = self.size_aware_ref_m {
            p.x += near_face_depth(points_w, o_w, psi) - reference;
        }
        p
    }

    /// q_ee as a unit quaternion (normalised; identity if degenerate).
    pub fn q_ee(&self) -> UnitQuaternion<f64> {
        let [w, x, y, z] = self.q_ee_wxyz;
        UnitQuaternion::try_new(nalgebra::Quaternion::new(w, x, y, z), 1e-9).unwrap_or_default()
    }
}

/// The pushing heading ψ in the world frame (rad, in [−π, π)) and where it came from.
pub fn push_heading(
    ascent_dir_w: Option<UnitVector2<f64>>,
    slope_rad: f64,
    o_w: &Point3<f64>,
    p_robot_w: &Point3<f64>,
    cfg: &BasePoseConfig,
) -> (f64, HeadingSource) {
    match ascent_dir_w {
        Some(up) if slope_rad >= cfg.min_slope_rad => {
            let d: Vector2<f64> = match cfg.push_sense {
                PushSense::Downhill => -up.into_inner(),
                PushSense::Uphill => up.into_inner(),
            };
            (wrap_to_pi(d.y.atan2(d.x)), HeadingSource::Slope)
        }
        _ => {
            let d = o_w.xy() - p_robot_w.xy();
            (wrap_to_pi(d.y.atan2(d.x)), HeadingSource::Bearing)
        }
    }
}

/// How far the object reaches from its centre back toward a base that pushes it along ψ: the
/// largest planar extent of its points against the heading, m (0 without points).
pub fn near_face_depth(points_w: &[Point3<f64>], o_w: &Point3<f64>, psi: f64) -> f64 {
    let h = Vector2::new(psi.cos(), psi.sin());
    points_w.iter().map(|p| -(p.xy() - o_w.xy()).dot(&h)).fold(0.0, f64::max)
}

/// The base-pose goal 𝓟 = (p_g^{x,y}, ψ_g) in the current base frame, and the same goal in the world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BasePoseGoal {
    /// Goal position, current base frame (z dropped), m.
    pub p_goal_b: Vector2<f64>,
    /// Goal yaw relative to the current heading, rad in [−π, π).
    pub yaw_goal_b: f64,
    /// Goal position, world frame (z: object centre minus p_ee,d's z, unused by navigation), m.
    pub p_goal_w: Vector3<f64>,
    /// Goal yaw in the world (= ψ), rad in [−π, π).
    pub yaw_goal_w: f64,
}

/// Algorithm 1, line by line.
pub fn base_pose_goal(
    psi: f64,
    p_robot_w: &Point3<f64>,
    q_robot_w: &UnitQuaternion<f64>,
    o_w: &Point3<f64>,
    p_ee_d_b: &Vector3<f64>,
    q_ee: &UnitQuaternion<f64>,
) -> BasePoseGoal {
    let z_w = Vector3::z_axis();
    let q01 = quat_about_axis(psi, &z_w); // 1: q01 ← quat(ψ, z)
    let (p_b_in_ee, q_b_in_ee) = invert_transform(p_ee_d_b, q_ee); //    the base seen from the foot target
    let (p_goal_w, _) = compose_transform(&o_w.coords, &q01, &p_b_in_ee, &q_b_in_ee); // 2
    let p_goal_b = quat_apply_inverse(q_robot_w, &(p_goal_w - p_robot_w.coords)).xy(); // 3 (z dropped)
    let psi_robot = yaw_from_quat(q_robot_w); // 4
    let delta_psi = psi - psi_robot; // 5
    let yaw_goal_b = wrap_to_pi(delta_psi); // 6
    BasePoseGoal { p_goal_b, yaw_goal_b, p_goal_w, yaw_goal_w: wrap_to_pi(psi) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Unit;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn a_size_aware_p_ee_d_moves_by_the_near_face_depth_beyond_the_reference() {
        // A 0.30 m wide object centred at (1, 0), pushed along +x (ψ = 0): its near face lies
        // 0.15 m behind the centre; along +y (ψ = π/2) 0.05 m (it is 0.10 m deep in y).
        let o = Point3::new(1.0, 0.0, 0.1);
        let pts = [Point3::new(0.85, -0.05, 0.0), Point3::new(1.15, 0.05, 0.2), Point3::new(1.0, -0.05, 0.1)];
        assert!((near_face_depth(&pts, &o, 0.0) - 0.15).abs() < 1e-12);
        assert!((near_face_depth(&pts, &o, FRAC_PI_2) - 0.05).abs() < 1e-12);
        assert_eq!(near_face_depth(&[], &o, 0.0), 0.0);
        let off = BasePoseConfig::default();
        assert_eq!(off.p_ee_d_for(&pts, &o, 0.0), off.p_ee_d_b(), "off by default: the paper's fixed offset");
        let on = BasePoseConfig { size_aware_ref_m: Some(0.10), ..BasePoseConfig::default() };
        assert!((on.p_ee_d_for(&pts, &o, 0.0) - Vector3::new(0.40, -0.20, 0.15)).norm() < 1e-12);
        assert!((on.p_ee_d_for(&pts, &o, FRAC_PI_2) - Vector3::new(0.30, -0.20, 0.15)).norm() < 1e-12);
    }

    /// Algorithm 1 with the paper's p_ee,d (the box mean, 0.45, −0.20, 0.15): the hand-computed
    /// numbers below use it.
    fn goal(psi: f64, p_robot: Point3<f64>, q_robot: UnitQuaternion<f64>, o: Point3<f64>) -> BasePoseGoal {
        let cfg = BasePoseConfig { p_ee_d_b: None, ..BasePoseConfig::default() };
        base_pose_goal(psi, &p_robot, &q_robot, &o, &cfg.p_ee_d_b(), &cfg.q_ee())
    }

    #[test]
    fn p_ee_d_is_the_command_box_mean_unless_given() {
        let paper = BasePoseConfig { p_ee_d_b: None, ..BasePoseConfig::default() };
        assert!((paper.p_ee_d_b() - Vector3::new(0.45, -0.20, 0.15)).norm() < 1e-12);
        assert!((BasePoseConfig::default().p_ee_d_b() - Vector3::new(0.35, -0.20, 0.15)).norm() < 1e-12);
    }

    /// Slope rising toward +x, object at (2, 0, 0), robot at the origin facing +x.
    /// Downhill push: ψ = π; goal = o − R(π)·(0.45, −0.20) = (2.45, −0.20): uphill of the object,
    /// facing −x; the yaw goal π wraps to −π.
    #[test]
    fn on_a_slope_the_robot_stands_uphill_and_faces_down() {
        let cfg = BasePoseConfig::default();
        let o = Point3::new(2.0, 0.0, 0.0);
        let up = Some(Unit::new_normalize(Vector2::new(1.0, 0.0)));
        let (psi, src) = push_heading(up, 5f64.to_radians(), &o, &Point3::origin(), &cfg);
        assert_eq!((psi, src), (-PI, HeadingSource::Slope));
        let g = goal(psi, Point3::origin(), UnitQuaternion::identity(), o);
        assert!((g.p_goal_b - Vector2::new(2.45, -0.20)).norm() < 1e-12, "{:?}", g.p_goal_b);
        assert_eq!(g.yaw_goal_b, -PI);
        assert!(g.p_goal_w.x > o.x, "the goal is up-slope of the object");
        let uphill = BasePoseConfig { push_sense: PushSense::Uphill, ..cfg.clone() };
        let (psi_up, _) = push_heading(up, 5f64.to_radians(), &o, &Point3::origin(), &uphill);
        assert_eq!(psi_up, 0.0);
        let g_up = goal(psi_up, Point3::origin(), UnitQuaternion::identity(), o);
        assert!((g_up.p_goal_b - Vector2::new(1.55, 0.20)).norm() < 1e-12, "below the object, facing up");
    }

    #[test]
    fn object_lands_at_p_ee_d_in_goal_frame() {
        for psi in [-3.0, -1.0, 0.0, 0.4, 2.0, 3.1] {
            let o = Point3::new(1.3, -0.7, 0.2);
            let g = goal(psi, Point3::new(0.1, 0.2, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3), o);
            let q_goal = quat_about_axis(g.yaw_goal_w, &Vector3::z_axis());
            let o_in_goal = quat_apply_inverse(&q_goal, &(o.coords - g.p_goal_w));
            assert!((o_in_goal - Vector3::new(0.45, -0.20, 0.15)).norm() < 1e-12, "ψ {psi}: {o_in_goal:?}");
        }
    }

    /// Robot at (1, 1) facing +y, ψ = 0, object at (3, 1, 0.1): goal (2.55, 1.20) in the world,
    /// (0.20, −1.55) in the robot's frame, yaw goal −π/2.
    #[test]
    fn hand_computed_goal_for_a_turned_robot() {
        let q_robot = quat_about_axis(FRAC_PI_2, &Vector3::z_axis());
        let g = goal(0.0, Point3::new(1.0, 1.0, 0.0), q_robot, Point3::new(3.0, 1.0, 0.1));
        assert!((g.p_goal_w.xy() - Vector2::new(2.55, 1.20)).norm() < 1e-12);
        assert!((g.p_goal_b - Vector2::new(0.20, -1.55)).norm() < 1e-12, "{:?}", g.p_goal_b);
        assert!((g.yaw_goal_b + FRAC_PI_2).abs() < 1e-12);
        // Robot heading 170°, ψ = −170°: Δψ = −340° wraps to +20°.
        let g = goal((-170f64).to_radians(), Point3::origin(), quat_about_axis(170f64.to_radians(), &Vector3::z_axis()), Point3::new(1.0, 0.0, 0.0));
        assert!((g.yaw_goal_b - 20f64.to_radians()).abs() < 1e-12);
    }

    /// A pitched base: line 3 rotates by the full attitude (the paper's QuatApplyInverse), z dropped.
    #[test]
    fn pitched_robot_uses_full_attitude() {
        let pitch = 0.2;
        let q_robot = UnitQuaternion::from_euler_angles(0.0, pitch, 0.0);
        let o = Point3::new(2.0, 0.2, 0.15);
        let g = goal(0.0, Point3::origin(), q_robot, o);
        let d = Vector3::new(2.0 - 0.45, 0.2 + 0.20, 0.15 - 0.15);
        let expect = Vector2::new(pitch.cos() * d.x - pitch.sin() * d.z, d.y);
        assert!((g.p_goal_b - expect).norm() < 1e-12, "{:?} vs {expect:?}", g.p_goal_b);
        assert_eq!(g.yaw_goal_b, 0.0);
    }

    #[test]
    fn level_ground_uses_the_bearing() {
        let cfg = BasePoseConfig::default();
        let o = Point3::new(0.0, 2.0, 0.0);
        let (psi, src) = push_heading(None, 0.0, &o, &Point3::origin(), &cfg);
        assert_eq!(src, HeadingSource::Bearing);
        assert!((psi - FRAC_PI_2).abs() < 1e-12);
        let small = Some(Unit::new_normalize(Vector2::new(1.0, 0.0)));
        assert_eq!(push_heading(small, 0.5f64.to_radians(), &o, &Point3::origin(), &cfg).1, HeadingSource::Bearing);
        // Straight-on approach: the goal lies between the robot and the object.
        let g = goal(psi, Point3::origin(), UnitQuaternion::identity(), o);
        assert!((g.p_goal_b - Vector2::new(-0.20, 2.0 - 0.45)).norm() < 1e-12, "{:?}", g.p_goal_b);
    }
}
