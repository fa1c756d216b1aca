//! Synthetic LiDAR-like scenes for tests and benchmarks: a tilted plane at a known slope and
//! ascent direction with rocks (ellipsoids) or boxes on it, Gaussian noise and outliers, every
//! point labelled with what it was sampled from. Points are spread uniformly over visible surface
//! area (no range falloff, no occlusion), input frame = base frame with the base at the origin.

use nalgebra::{Point3, Rotation3, Unit, UnitVector3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, StandardNormal};

/// An obstacle's shape, in its own frame (z up, turned by `yaw_rad` about z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Ellipsoid with these semi-axes, m, centred on the ground (half buried, like a rock).
    Ellipsoid { semi_axes: Vector3<f64> },
    /// Box with these half edges, m, its bottom centre on the ground.
    Box { half_extents: Vector3<f64> },
}

/// One obstacle on the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Centre in xy, input frame, m.
    pub centre_xy: Vector2<f64>,
    pub shape: Shape,
    /// Turn about z, rad.
    pub yaw_rad: f64,
}

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// Terrain slope, rad.
    pub slope_rad: f64,
    /// Direction of steepest ascent in xy, angle from +x, rad.
    pub ascent_dir_rad: f64,
    /// Plane height at x = y = 0, m (the base sits about 0.3 m above ground).
    pub ground_z_m: f64,
    /// Ground region in xy: lower corner, m.
    pub region_min: Vector2<f64>,
    /// Ground region in xy: upper corner, m.
    pub region_max: Vector2<f64>,
    pub obstacles: Vec<Obstacle>,
    /// Total points, outliers included.
    pub points: usize,
    /// Gaussian noise per axis, m.
    pub noise_m: f64,
    /// Fraction of points that are uniform outliers in the scene volume.
    pub outlier_fraction: f64,
    pub seed: u64,
}

/// What a point was sampled from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Label {
    Ground,
    /// Index into `SceneSpec::obstacles`.
    Object(usize),
    Outlier,
}

/// A generated cloud with per-point labels.
#[derive(Debug, Clone)]
pub struct Scene {
    pub points: Vec<Point3<f64>>,
    pub labels: Vec<Label>,
}

impl Scene {
    /// The points with a given label.
    pub fn points_labelled(&self, label: Label) -> Vec<Point3<f64>> {
        self.points.iter().zip(&self.labels).filter(|(_, l)| **l == label).map(|(p, _)| *p).collect()
    }
}

impl SceneSpec {
    /// A rock (0.25 × 0.18 × 0.15 m semi-axes) 1.5 m ahead on an 8° slope rising toward 225°,
    /// 3 m × 3 m of ground, 5 mm noise and 1 % outliers: the paper's test setting.
    pub fn rock_on_slope(points: usize, seed: u64) -> Self {
        Self {
            slope_rad: 8f64.to_radians(),
            ascent_dir_rad: 225f64.to_radians(),
            ground_z_m: -0.30,
            region_min: Vector2::new(0.2, -1.5),
            region_max: Vector2::new(3.2, 1.5),
            obstacles: vec![Obstacle {
                centre_xy: Vector2::new(1.5, 0.2),
                shape: Shape::Ellipsoid { semi_axes: Vector3::new(0.25, 0.18, 0.15) },
                yaw_rad: 30f64.to_radians(),
            }],
            points,
            noise_m: 0.005,
            outlier_fraction: 0.01,
            seed,
        }
    }

    /// Unit ascent direction in xy.
    pub fn ascent_dir(&self) -> Vector2<f64> {
        Vector2::new(self.ascent_dir_rad.cos(), self.ascent_dir_rad.sin())
    }

    /// Upward unit normal of the plane.
    pub fn ground_normal(&self) -> UnitVector3<f64> {
        let g = self.ascent_dir() * self.slope_rad.tan();
        Unit::new_normalize(Vector3::new(-g.x, -g.y, 1.0))
    }

    /// Plane height at (x, y), m.
    pub fn ground_z(&self, x: f64, y: f64) -> f64 {
        self.ground_z_m + self.slope_rad.tan() * self.ascent_dir().dot(&Vector2::new(x, y))
    }

    /// Height of `p` above the plane, along its normal, m.
    fn height(&self, p: &Point3<f64>) -> f64 {
        (p.z - self.ground_z(p.x, p.y)) * self.ground_normal().z
    }

    /// Base-of-obstacle reference point: centre xy at plane height.
    fn anchor(&self, o: &Obstacle) -> Point3<f64> {
        Point3::new(o.centre_xy.x, o.centre_xy.y, self.ground_z(o.centre_xy.x, o.centre_xy.y))
    }
}

/// A candidate surface point of obstacle `o`, area-uniform over its full surface (bottom excluded
/// for boxes), or `None` when the rejection step discards the draw.
fn surface_sample(spec: &SceneSpec, o: &Obstacle, rng: &mut ChaCha8Rng) -> Option<Point3<f64>> {
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), o.yaw_rad);
    let anchor = spec.anchor(o);
    let local = match o.shape {
        Shape::Ellipsoid { semi_axes: s } => {
            let u = Vector3::<f64>::from_fn(|_, _| StandardNormal.sample(rng)).normalize();
            // Area element of the stretched sphere ∝ ‖(s_y s_z u_x, s_x s_z u_y, s_x s_y u_z)‖.
            let w = Vector3::new(s.y * s.z * u.x, s.x * s.z * u.y, s.x * s.y * u.z).norm();
            let w_max = (s.y * s.z).max(s.x * s.z).max(s.x * s.y);
            if rng.random::<f64>() * w_max > w {
                return None;
            }
            u.component_mul(&s)
        }
        Shape::Box { half_extents: h } => {
            let (top, side_x, side_y) = (4.0 * h.x * h.y, 8.0 * h.y * h.z, 8.0 * h.x * h.z);
            let pick = rng.random::<f64>() * (top + 2.0 * side_x + 2.0 * side_y);
            let (a, b) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
            if pick < top {
                Vector3::new(a * h.x, b * h.y, 2.0 * h.z)
            } else if pick < top + 2.0 * side_x {
                Vector3::new(sign * h.x, a * h.y, (b + 1.0) * h.z)
            } else {
                Vector3::new(a * h.x, sign * h.y, (b + 1.0) * h.z)
            }
        }
    };
    Some(anchor + turn * local)
}

/// Is the xy point (on the plane) hidden under obstacle `o`?
fn under(spec: &SceneSpec, o: &Obstacle, p: &Point3<f64>) -> bool {
    let local = Rotation3::from_axis_angle(&Vector3::z_axis(), -o.yaw_rad) * (p - spec.anchor(o));
    match o.shape {
        Shape::Ellipsoid { semi_axes: s } => local.component_div(&s).norm_squared() < 1.0,
        Shape::Box { half_extents: h } => local.x.abs() < h.x && local.y.abs() < h.y,
    }
}

/// Visible area estimates for obstacle `o` by Monte Carlo over its surface, m².
fn visible_area(spec: &SceneSpec, o: &Obstacle, rng: &mut ChaCha8Rng) -> f64 {
    let full = match o.shape {
        Shape::Ellipsoid { semi_axes: s } => {
            let p = 1.6075; // Knud Thomsen's approximation, ≤ 1.1 % error
            let m = ((s.x * s.y).powf(p) + (s.x * s.z).powf(p) + (s.y * s.z).powf(p)) / 3.0;
            4.0 * std::f64::consts::PI * m.powf(1.0 / p)
        }
        Shape::Box { half_extents: h } => 4.0 * h.x * h.y + 16.0 * h.z * (h.x + h.y),
    };
    let (mut drawn, mut above) = (0, 0);
    while drawn < 2000 {
        if let Some(p) = surface_sample(spec, o, rng) {
            drawn += 1;
            above += usize::from(spec.height(&p) > 0.0);
        }
    }
    full * above as f64 / drawn as f64
}

/// Generates the scene.
pub fn generate(spec: &SceneSpec) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let outliers = (spec.points as f64 * spec.outlier_fraction).round() as usize;
    let inliers = spec.points.saturating_sub(outliers);
    let size = spec.region_max - spec.region_min;
    let footprint: f64 = spec
        .obstacles
        .iter()
        .map(|o| match o.shape {
            Shape::Ellipsoid { semi_axes: s } => std::f64::consts::PI * s.x * s.y,
            Shape::Box { half_extents: h } => 4.0 * h.x * h.y,
        })
        .sum();
    let ground_area = ((size.x * size.y - footprint) / spec.slope_rad.cos()).max(0.0);
    let areas: Vec<f64> = spec.obstacles.iter().map(|o| visible_area(spec, o, &mut rng)).collect();
    let total_area = ground_area + areas.iter().sum::<f64>();
    let counts: Vec<usize> =
        areas.iter().map(|a| if total_area > 0.0 { (inliers as f64 * a / total_area).round() as usize } else { 0 }).collect();
    let n_ground = inliers.saturating_sub(counts.iter().sum());
    // `max` maps a NaN σ to 0 too, so the distribution is always valid.
    let noise = Normal::new(0.0, spec.noise_m.max(0.0)).expect("σ ≥ 0 is a valid normal distribution");
    let jitter = |p: Point3<f64>, rng: &mut ChaCha8Rng| p + Vector3::from_fn(|_, _| noise.sample(rng));
    let mut points = Vec::with_capacity(spec.points);
    let mut labels = Vec::with_capacity(spec.points);
    let (mut ground, mut tries) = (0usize, 0usize);
    while ground < n_ground && tries < 100 * spec.points + 100 {
        tries += 1;
        let (x, y) = (rng.random_range(spec.region_min.x..=spec.region_max.x), rng.random_range(spec.region_min.y..=spec.region_max.y));
        let p = Point3::new(x, y, spec.ground_z(x, y));
        if spec.obstacles.iter().any(|o| under(spec, o, &p)) {
            continue;
        }
        points.push(jitter(p, &mut rng));
        labels.push(Label::Ground);
        ground += 1;
    }
    for (k, (o, &n)) in spec.obstacles.iter().zip(&counts).enumerate() {
        let mut got = 0;
        while got < n {
            if let Some(p) = surface_sample(spec, o, &mut rng).filter(|p| spec.height(p) > 0.0) {
                points.push(jitter(p, &mut rng));
                labels.push(Label::Object(k));
                got += 1;
            }
        }
    }
    let (z_lo, z_hi) = (spec.ground_z_m - size.norm() * spec.slope_rad.tan() - 0.3, spec.ground_z_m + size.norm() * spec.slope_rad.tan() + 1.0);
    for _ in 0..outliers {
        points.push(Point3::new(
            rng.random_range(spec.region_min.x..=spec.region_max.x),
            rng.random_range(spec.region_min.y..=spec.region_max.y),
            rng.random_range(z_lo..=z_hi),
        ));
        labels.push(Label::Outlier);
    }
    Scene { points, labels }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_labels_and_geometry() {
        let spec = SceneSpec::rock_on_slope(5000, 1);
        let s = generate(&spec);
        assert_eq!(s.points.len(), 5000);
        assert_eq!(s.labels.iter().filter(|l| **l == Label::Outlier).count(), 50);
        let rock = s.points_labelled(Label::Object(0));
        assert!(rock.len() > 100 && rock.len() < 1000, "{}", rock.len());
        // Ground points lie on the plane (within noise), rock points above it.
        for p in s.points_labelled(Label::Ground) {
            assert!((p.z - spec.ground_z(p.x, p.y)).abs() < 0.04);
        }
        assert!(rock.iter().all(|p| spec.height(p) > -0.03));
        // The normal tilts 8° with ascent toward 225°: n ∝ −(cos225, sin225)·tan8 in xy.
        let n = spec.ground_normal();
        assert!((n.z.acos() - 8f64.to_radians()).abs() < 1e-12);
        assert!(n.x > 0.0 && n.y > 0.0, "ascent toward −x −y means the normal leans toward +x +y");
    }

    #[test]
    fn same_seed_same_scene() {
        let spec = SceneSpec::rock_on_slope(1000, 9);
        assert_eq!(generate(&spec).points, generate(&spec).points);
    }

    #[test]
    fn boxes_are_sampled_on_top_and_sides() {
        let spec = SceneSpec {
            obstacles: vec![Obstacle {
                centre_xy: Vector2::new(1.0, 0.0),
                shape: Shape::Box { half_extents: Vector3::new(0.15, 0.1, 0.1) },
                yaw_rad: 0.0,
            }],
            slope_rad: 0.0,
            ..SceneSpec::rock_on_slope(4000, 3)
        };
        let s = generate(&spec);
        let b = s.points_labelled(Label::Object(0));
        assert!(b.iter().all(|p| (p.x - 1.0).abs() < 0.17 && p.y.abs() < 0.12 && p.z > -0.32 && p.z < -0.08));
        assert!(b.iter().any(|p| p.z > -0.11), "top face sampled");
    }
}
