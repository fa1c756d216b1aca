//! Per-cluster geometry (paper V: "after computing the 3D bounding box of the object cluster"):
//! centroid, axis-aligned and PCA-oriented bounding boxes, extent, point count, the closest
//! surface point to a query (the contact-point strategies of paper IV use it), and the object's
//! centre completed from the side the sensor saw (`view_completed_centre`).

use nalgebra::{Matrix3, Point3, Vector3};
use serde::Serialize;

/// Axis-aligned bounding box, input frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Aabb {
    pub min: Point3<f64>,
    pub max: Point3<f64>,
}

impl Aabb {
    /// The smallest box holding all points; `None` for no points.
    pub fn of(points: impl IntoIterator<Item = Point3<f64>>) -> Option<Self> {
        let mut it = points.into_iter();
        let first = it.next()?;
        Some(it.fold(Self { min: first, max: first }, |b, p| Self { min: b.min.inf(&p), max: b.max.sup(&p) }))
    }

    /// Edge lengths (x, y, z), m.
    pub fn extent(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// Does the xy footprint, grown by `margin_m` on every side, contain `p`'s xy?
    pub fn footprint_contains(&self, p: &Point3<f64>, margin_m: f64) -> bool {
        p.x >= self.min.x - margin_m && p.x <= self.max.x + margin_m && p.y >= self.min.y - margin_m && p.y <= self.max.y + margin_m
    }
}

/// Oriented bounding box along the principal axes of the points, input frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Obb {
    /// Box centre, m.
    pub centre: Point3<f64>,
    /// Columns: the box axes (unit, right-handed), major axis first.
    pub axes: Matrix3<f64>,
    /// Half edge lengths along `axes`, m.
    pub half_extents: Vector3<f64>,
}

impl Obb {
    /// The PCA-aligned box of the points; `None` for no points.
    pub fn of(points: &[Point3<f64>]) -> Option<Self> {
        let n = points.len();
        if n == 0 {
            return None;
        }
        let mean = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n as f64;
        let scatter = points.iter().fold(Matrix3::zeros(), |c, p| {
            let d = p.coords - mean;
            c + d * d.transpose()
        });
        let eig = scatter.symmetric_eigen();
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let a0 = eig.eigenvectors.column(order[0]).normalize();
        let a1 = eig.eigenvectors.column(order[1]).normalize();
        let axes = Matrix3::from_columns(&[a0, a1, a0.cross(&a1)]);
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in points {
            let local = axes.transpose() * (p.coords - mean);
            lo = lo.inf(&local);
            hi = hi.sup(&local);
        }
        Some(Self { centre: Point3::from(mean + axes * (lo + hi) / 2.0), axes, half_extents: (hi - lo) / 2.0 })
    }
}

/// Geometry of one cluster, input frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClusterFeatures {
    /// Mean of the cluster's points, m.
    pub centroid: Point3<f64>,
    pub aabb: Aabb,
    pub obb: Obb,
    /// Number of points.
    pub point_count: usize,
}

impl ClusterFeatures {
    /// Features of a non-empty point set; `None` when empty.
    pub fn of(points: &[Point3<f64>]) -> Option<Self> {
        let aabb = Aabb::of(points.iter().copied())?;
        let obb = Obb::of(points)?;
        let centroid = Point3::from(points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64);
        Some(Self { centroid, aabb, obb, point_count: points.len() })
    }
}

/// How the object's centre `o` (Algorithm 1's input) is taken from its cluster.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectCentre {
    /// The mean of the points seen (the paper's box centre is the same idea). A LiDAR sees the side
    /// facing it, so this lies between the sensor and the true centre: in the simulator's scenes by
    /// 3–11 cm for rocks of 10–18 cm radius (`server/tests/perceive_cli.rs`).
    Centroid,
    /// [`view_completed_centre`]: the seen side completed to a round footprint.
    #[default]
    ViewCompleted,
}

/// The centre of an object of which only the side facing `p_sensor` was seen, assuming its
/// footprint is about as deep as it is wide (a rock, not a wall). In the horizontal plane, with `u`
/// the direction from the sensor to the centroid and `v` across it: the centre lies half the seen
/// width `w` beyond the nearest point along `u` (never nearer than the centroid), and in the middle of
/// the seen extent along `v`; its height is the centroid's. Written here rather than taken from a
/// crate: it is a few dot products over the cluster, specific to this single-view setting.
pub fn view_completed_centre(points: &[Point3<f64>], centroid: &Point3<f64>, p_sensor: &Point3<f64>) -> Point3<f64> {
    let d = centroid.xy() - p_sensor.xy();
    let n = d.norm();
    if points.is_empty() || n < 1e-6 {
        return *centroid;
    }
    let u = d / n;
    let v = nalgebra::Vector2::new(-u.y, u.x);
    let (mut u_min, mut v_min, mut v_max) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        let (a, b) = (p.coords.xy().dot(&u), p.coords.xy().dot(&v));
        u_min = u_min.min(a);
        v_min = v_min.min(b);
        v_max = v_max.max(b);
    }
    let along = (u_min + (v_max - v_min) / 2.0).max(centroid.coords.xy().dot(&u));
    let xy = u * along + v * ((v_min + v_max) / 2.0);
    Point3::new(xy.x, xy.y, centroid.z)
}

/// The surface point (one of `points`) closest to `query`; `None` for no points.
pub fn closest_point(points: &[Point3<f64>], query: &Point3<f64>) -> Option<Point3<f64>> {
    points.iter().copied().min_by(|a, b| (a - query).norm_squared().total_cmp(&(b - query).norm_squared()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The half of a vertical cylinder (radius 0.15 m, centre (2, 1)) that faces a sensor at the
    /// origin, as a LiDAR sees it: its centroid lies 2r/π ≈ 0.095 m short; the completed centre is
    /// on it (the seen width is the diameter, the nearest point r short of the centre).
    #[test]
    fn the_seen_half_of_a_cylinder_completes_to_its_centre() {
        let (c, r) = (nalgebra::Vector2::new(2.0f64, 1.0), 0.15f64);
        let toward = -c.normalize();
        let base = toward.y.atan2(toward.x);
        let mut pts = Vec::new();
        for i in 0..=60 {
            let a = base - std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 60.0;
            for k in 0..5 {
                pts.push(Point3::new(c.x + r * a.cos(), c.y + r * a.sin(), 0.02 + 0.04 * k as f64));
            }
        }
        let centroid = Point3::from(pts.iter().map(|p| p.coords).sum::<Vector3<f64>>() / pts.len() as f64);
        let short = (centroid.xy() - Point3::new(c.x, c.y, 0.0).xy()).norm();
        assert!((short - 2.0 * r / std::f64::consts::PI).abs() < 0.003, "centroid {short:.4} m short");
        let o = view_completed_centre(&pts, &centroid, &Point3::origin());
        assert!((o.xy() - Point3::new(c.x, c.y, 0.0).xy()).norm() < 0.002, "{o:?}");
        assert!((o.z - centroid.z).abs() < 1e-12, "the height is the centroid's");
        // A cloud seen from on top of its centroid (no direction) keeps the centroid.
        assert_eq!(view_completed_centre(&pts, &centroid, &Point3::new(centroid.x, centroid.y, 1.0)), centroid);
        // A thin wall seen face-on is not pushed back by its width: the centroid is the floor... and a
        // point cloud already deeper than wide keeps its centroid.
        let deep: Vec<Point3<f64>> = (0..50).map(|i| Point3::new(1.0 + 0.01 * i as f64, 0.0, 0.1)).collect();
        let c_deep = Point3::new(1.245, 0.0, 0.1);
        assert!((view_completed_centre(&deep, &c_deep, &Point3::origin()) - c_deep).norm() < 1e-12);
    }

    /// The eight corners of a box 0.4 × 0.2 × 0.1 centred at (1, 2, 0.05), turned 30° about z.
    fn turned_box() -> Vec<Point3<f64>> {
        let r = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians());
        let mut pts = Vec::new();
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    pts.push(Point3::new(1.0, 2.0, 0.05) + r * Vector3::new(0.2 * sx, 0.1 * sy, 0.05 * sz));
                }
            }
        }
        pts
    }

    #[test]
    fn boxes_of_a_turned_box() {
        let f = ClusterFeatures::of(&turned_box()).unwrap();
        assert!((f.centroid - Point3::new(1.0, 2.0, 0.05)).norm() < 1e-12);
        assert_eq!(f.point_count, 8);
        // OBB recovers the box: half extents 0.2, 0.1, 0.05 along the turned axes.
        assert!((f.obb.half_extents - Vector3::new(0.2, 0.1, 0.05)).norm() < 1e-9);
        assert!((f.obb.centre - f.centroid).norm() < 1e-9);
        let major = f.obb.axes.column(0);
        assert!(major.dot(&Vector3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0)).abs() > 1.0 - 1e-9);
        assert!((f.obb.axes.determinant() - 1.0).abs() < 1e-9);
        // AABB of the turned box: x half-width 0.2 cos30 + 0.1 sin30.
        let hx = 0.2 * 30f64.to_radians().cos() + 0.1 * 30f64.to_radians().sin();
        assert!((f.aabb.extent().x - 2.0 * hx).abs() < 1e-12);
        assert!(f.aabb.footprint_contains(&Point3::new(1.0 + hx + 0.05, 2.0, 9.0), 0.1));
        assert!(!f.aabb.footprint_contains(&Point3::new(1.0 + hx + 0.05, 2.0, 9.0), 0.0));
    }

    #[test]
    fn closest_point_and_empty_sets() {
        let pts = turned_box();
        let q = Point3::new(0.0, 2.0, 0.0);
        let c = closest_point(&pts, &q).unwrap();
        assert!(pts.iter().all(|p| (p - q).norm() >= (c - q).norm()));
        assert!(closest_point(&[], &q).is_none());
        assert!(ClusterFeatures::of(&[]).is_none());
        let one = ClusterFeatures::of(&[Point3::new(1.0, 1.0, 1.0)]).unwrap();
        assert_eq!(one.obb.half_extents, Vector3::zeros());
    }
}
