//! Contact-point strategies for the pedipulation goal p_push (paper IV, Figure 5; paper V uses the
//! surface point closest to the base): `closest-to-base`, `closest-to-foot` (the front-right foot
//! at its home position) and `centre` (the object centroid, no surface point).
//!
//! Queries are made at the goal pose, where the push happens: the goal base frame is taken
//! yaw-only (gravity aligned), its origin `base_height_m` above the local ground, and the foot at
//! the executor's home position in that frame (x, y in the base frame, z above ground).

use std::borrow::Cow;

use nalgebra::{Point3, Rotation2, Vector2, Vector3};
pub use felis_shared::mission::{Strategy, UnknownStrategy};

use super::spline::PushSplineConfig;
use crate::perception::cluster::closest_point;

/// Where the base and the foot will be at the goal pose, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactQueries {
    pub p_base_w: Point3<f64>,
    pub p_foot_w: Point3<f64>,
}

/// The executor's push box (x, y of `push_min` … `push_max`, goal base frame) placed at a goal pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushBox {
    p_goal_xy_w: Vector2<f64>,
    yaw_w: f64,
    min_b: [f64; 2],
    max_b: [f64; 2],
}

impl PushBox {
    /// The box of `cfg` for a goal at `p_goal_xy_w` with world yaw `yaw_w`.
    pub fn at_goal(p_goal_xy_w: &Vector2<f64>, yaw_w: f64, cfg: &PushSplineConfig) -> Self {
        Self { p_goal_xy_w: *p_goal_xy_w, yaw_w, min_b: [cfg.push_min[0], cfg.push_min[1]], max_b: [cfg.push_max[0], cfg.push_max[1]] }
    }

    /// Whether `p_w`'s x, y in the goal base frame lie inside the box (edges included).
    pub fn contains(&self, p_w: &Point3<f64>) -> bool {
        let p_b = Rotation2::new(-self.yaw_w) * (p_w.coords.xy() - self.p_goal_xy_w);
        (0..2).all(|i| (self.min_b[i]..=self.max_b[i]).contains(&p_b[i]))
    }

    /// The surface points inside the box, or all of `points` when none is: the surface the
    /// strategies choose from with `within_push_box`.
    pub fn surface<'a>(&self, points: Cow<'a, [Point3<f64>]>) -> Cow<'a, [Point3<f64>]> {
        keep_or_all(points, |p| self.contains(p))
    }
}

impl ContactQueries {
    /// Base and foot-home positions for a goal at `p_goal_xy_w` with world yaw `yaw_w`;
    /// `ground_z(x, y)` gives the terrain height.
    pub fn at_goal(
        p_goal_xy_w: &Vector2<f64>,
        yaw_w: f64,
        ground_z: impl Fn(f64, f64) -> f64,
        base_height_m: f64,
        p_foot_home_b: &Vector3<f64>,
    ) -> Self {
        let foot_xy = p_goal_xy_w + Rotation2::new(yaw_w) * p_foot_home_b.xy();
        Self {
            p_base_w: Point3::new(p_goal_xy_w.x, p_goal_xy_w.y, ground_z(p_goal_xy_w.x, p_goal_xy_w.y) + base_height_m),
            p_foot_w: Point3::new(foot_xy.x, foot_xy.y, ground_z(foot_xy.x, foot_xy.y) + p_foot_home_b.z),
        }
    }
}

/// The points that pass `keep`, or all of `points` when none does: how a restricted surface
/// (`within_push_box`, `within_cap_height`) falls back rather than leaving no contact point.
pub fn keep_or_all<'a>(points: Cow<'a, [Point3<f64>]>, keep: impl Fn(&Point3<f64>) -> bool) -> Cow<'a, [Point3<f64>]> {
    if points.iter().all(&keep) {
        return points;
    }
    let kept: Vec<Point3<f64>> = points.iter().copied().filter(|p| keep(p)).collect();
    if kept.is_empty() { points } else { Cow::Owned(kept) }
}

/// The contact point for `strategy` on an object with surface `points` and `centroid`, world frame;
/// `None` for an empty surface with a surface strategy.
pub fn contact_point(
    strategy: Strategy,
    points: &[Point3<f64>],
    centroid: &Point3<f64>,
    queries: &ContactQueries,
) -> Option<Point3<f64>> {
    match strategy {
        Strategy::ClosestToBase => closest_point(points, &queries.p_base_w),
        Strategy::ClosestToFoot => closest_point(points, &queries.p_foot_w),
        Strategy::Centre => Some(*centroid),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn names_round_trip_everywhere() {
        for s in Strategy::ALL {
            assert_eq!(s.name().parse::<Strategy>(), Ok(s));
            assert_eq!(serde_json::to_string(&s).unwrap(), format!("\"{}\"", s.name()));
            assert_eq!(serde_json::from_str::<Strategy>(&format!("\"{s}\"")).unwrap(), s);
        }
        assert!("center".parse::<Strategy>().unwrap_err().to_string().contains("closest-to-foot"));
    }

    /// Goal at (1, 0) facing +y on flat ground z = −0.3: base at (1, 0, −0.03), foot home
    /// (0.20, −0.30) in the base frame is (1.30, 0.20) in the world.
    #[test]
    fn queries_at_a_turned_goal() {
        let q = ContactQueries::at_goal(&Vector2::new(1.0, 0.0), FRAC_PI_2, |_, _| -0.3, 0.27, &Vector3::new(0.20, -0.30, 0.0));
        assert!((q.p_base_w - Point3::new(1.0, 0.0, -0.03)).norm() < 1e-12);
        assert!((q.p_foot_w - Point3::new(1.30, 0.20, -0.3)).norm() < 1e-12, "{:?}", q.p_foot_w);
    }

    #[test]
    fn each_strategy_picks_its_point() {
        // A bar of points along y at x = 2; the base is level with y = 0, the foot with y = −0.5.
        let pts: Vec<Point3<f64>> = (-10..=10).map(|i| Point3::new(2.0, i as f64 * 0.1, 0.0)).collect();
        let centroid = Point3::new(2.1, 0.0, 0.05);
        let q = ContactQueries { p_base_w: Point3::new(1.0, 0.02, 0.3), p_foot_w: Point3::new(1.7, -0.48, 0.0) };
        let at = |s| contact_point(s, &pts, &centroid, &q).unwrap();
        assert!((at(Strategy::ClosestToBase) - Point3::new(2.0, 0.0, 0.0)).norm() < 1e-12);
        assert!((at(Strategy::ClosestToFoot) - Point3::new(2.0, -0.5, 0.0)).norm() < 1e-12);
        assert_eq!(at(Strategy::Centre), centroid);
        assert!(contact_point(Strategy::ClosestToBase, &[], &centroid, &q).is_none());
    }

    /// A bar along y at x = 2 (points every 1/16 m, exact in binary) seen from a goal at (1.7, 0)
    /// facing +x: the default push box (x 0.20–0.50, y −0.30 … −0.15 in that frame) holds only the
    /// points at y = −0.1875 and −0.25. Closest to the base (1.0, 0.02) among them: −0.1875 (the
    /// bar's nearest, y = 0, lies outside); closest to the foot (1.7, −0.48): −0.25 (the bar's
    /// nearest, −0.5, lies outside).
    #[test]
    fn within_the_push_box_the_nearest_inside_wins() {
        let pts: Vec<Point3<f64>> = (-16..=16).map(|i| Point3::new(2.0, i as f64 * 0.0625, 0.0)).collect();
        let centroid = Point3::new(2.1, 0.0, 0.05);
        let b = PushBox::at_goal(&Vector2::new(1.7, 0.0), 0.0, &PushSplineConfig::default());
        let q = ContactQueries { p_base_w: Point3::new(1.0, 0.02, 0.3), p_foot_w: Point3::new(1.7, -0.48, 0.0) };
        let surface = b.surface(Cow::Borrowed(&pts));
        assert_eq!(surface.len(), 2);
        let at = |s| contact_point(s, &surface, &centroid, &q).unwrap();
        assert_eq!(at(Strategy::ClosestToBase), Point3::new(2.0, -0.1875, 0.0));
        assert_eq!(at(Strategy::ClosestToFoot), Point3::new(2.0, -0.25, 0.0));
        assert_eq!(at(Strategy::Centre), centroid, "the centre is no surface point");
        // No point inside: all of them again.
        let far = PushBox::at_goal(&Vector2::new(-5.0, 0.0), 0.0, &PushSplineConfig::default()).surface(Cow::Borrowed(&pts));
        assert!(matches!(far, Cow::Borrowed(_)) && far.len() == pts.len());
        assert_eq!(contact_point(Strategy::ClosestToBase, &far, &centroid, &q), Some(Point3::new(2.0, 0.0, 0.0)));
    }

    /// `keep_or_all` hands back the input untouched when every point passes, the passing points
    /// when some do, and the input again when none does.
    #[test]
    fn keep_or_all_keeps_some_or_falls_back_to_all() {
        let pts: Vec<Point3<f64>> = (0..5).map(|i| Point3::new(0.0, 0.0, 0.05 * i as f64)).collect();
        let all = keep_or_all(Cow::Borrowed(&pts), |p| p.z <= 1.0);
        assert!(matches!(all, Cow::Borrowed(_)) && all.len() == 5);
        let low = keep_or_all(Cow::Borrowed(&pts), |p| p.z <= 0.075);
        assert_eq!(low.iter().map(|p| p.z).collect::<Vec<_>>(), vec![0.0, 0.05]);
        let none = keep_or_all(Cow::Borrowed(&pts), |p| p.z < 0.0);
        assert!(matches!(none, Cow::Borrowed(_)) && none.len() == 5);
    }

    /// At the origin the box's edges count as inside; a goal facing +y turns the box with it (0.3 m
    /// ahead is +y, the right side is +x).
    #[test]
    fn the_push_box_has_closed_edges_and_turns_with_the_goal() {
        let b = PushBox::at_goal(&Vector2::zeros(), 0.0, &PushSplineConfig::default());
        assert!(b.contains(&Point3::new(0.2, -0.15, 0.3)) && b.contains(&Point3::new(0.5, -0.3, 0.0)));
        assert!(!b.contains(&Point3::new(0.3, -0.1, 0.0)) && !b.contains(&Point3::new(0.51, -0.2, 0.0)));
        let b = PushBox::at_goal(&Vector2::zeros(), FRAC_PI_2, &PushSplineConfig::default());
        assert!(b.contains(&Point3::new(0.2, 0.3, 0.0)));
        assert!(!b.contains(&Point3::new(-0.2, 0.3, 0.0)) && !b.contains(&Point3::new(0.35, 0.1, 0.0)));
    }
}
