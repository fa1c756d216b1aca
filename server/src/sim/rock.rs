//! Random convex rocks (paper IV: "randomly parameterized rock obstacles"): a convex hull of random
//! points or a perturbed ellipsoid, 10–40 cm across, as MuJoCo mesh vertices (MuJoCo takes the hull).

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// Shape family of a rock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RockShape {
    /// Convex hull of a few random points on an ellipsoid.
    Hull,
    /// Many points on an ellipsoid, each pushed in or out a little.
    Ellipsoid,
}

/// One concrete rock.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RockSpec {
    /// Shape family it was drawn from.
    pub shape: RockShape,
    /// Mesh vertices in the rock's own frame, centred on their mean, m.
    pub vertices: Vec<[f64; 3]>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Sliding friction coefficient.
    pub friction: f64,
    /// Yaw of the rock about world z at spawn, rad.
    pub yaw: f64,
}

impl RockSpec {
    /// Draws a rock whose largest extent is `size_m` and whose other two semi-axes are `aspect`
    /// times the largest.
    pub fn generate(shape: RockShape, size_m: f64, aspect: [f64; 2], mass_kg: f64, friction: f64, yaw: f64, rng: &mut impl Rng) -> Self {
        let a = size_m / 2.0;
        let semi = [a, a * aspect[0], a * aspect[0].min(aspect[1])];
        let (count, jitter) = match shape {
            RockShape::Hull => (14, 0.0),
            RockShape::Ellipsoid => (48, 0.12),
        };
        let mut vertices: Vec<[f64; 3]> = (0..count)
            .map(|_| {
                let d = random_unit(rng);
                let r = match shape {
                    // Points strictly inside the shell make flatter facets.
                    RockShape::Hull => rng.random_range(0.75..1.0),
                    RockShape::Ellipsoid => 1.0 + jitter * rng.random_range(-1.0..1.0),
                };
                [d[0] * semi[0] * r, d[1] * semi[1] * r, d[2] * semi[2] * r]
            })
            .collect();
        // Rescale so the largest extent is exactly size_m, then centre.
        let extent = axis_extent(&vertices).into_iter().fold(0.0, f64::max);
        let k = if extent > 0.0 { size_m / extent } else { 1.0 };
        let mean = centroid(&vertices);
        for v in &mut vertices {
            for i in 0..3 {
                v[i] = (v[i] - mean[i]) * k;
            }
        }
        Self { shape, vertices, mass_kg, friction, yaw }
    }

    /// Extent along the rock's own x, y, z axes, m.
    pub fn extent(&self) -> [f64; 3] {
        axis_extent(&self.vertices)
    }

    /// The largest horizontal distance of a vertex from the centre, m: the radius of a circle that
    /// holds the footprint at any yaw.
    pub fn footprint_radius(&self) -> f64 {
        self.vertices.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max)
    }

    /// Vertices rotated by the spawn yaw (world orientation, rock frame origin at the centroid).
    pub fn vertices_yawed(&self) -> Vec<[f64; 3]> {
        let (s, c) = self.yaw.sin_cos();
        self.vertices.iter().map(|v| [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]).collect()
    }
}

fn random_unit(rng: &mut impl Rng) -> [f64; 3] {
    loop {
        let v: [f64; 3] = [StandardNormal.sample(rng), StandardNormal.sample(rng), StandardNormal.sample(rng)];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 1e-6 {
            return [v[0] / n, v[1] / n, v[2] / n];
        }
    }
}

fn centroid(points: &[[f64; 3]]) -> [f64; 3] {
    let n = points.len().max(1) as f64;
    let mut c = [0.0; 3];
    for p in points {
        for i in 0..3 {
            c[i] += p[i] / n;
        }
    }
    c
}

fn axis_extent(points: &[[f64; 3]]) -> [f64; 3] {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    std::array::from_fn(|i| (hi[i] - lo[i]).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn rocks_have_the_drawn_size_and_are_centred() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for shape in [RockShape::Hull, RockShape::Ellipsoid] {
            let r = RockSpec::generate(shape, 0.25, [0.7, 0.6], 1.0, 0.7, 0.3, &mut rng);
            let e = r.extent();
            assert!((e.into_iter().fold(0.0, f64::max) - 0.25).abs() < 1e-9);
            let c = centroid(&r.vertices);
            assert!(c.iter().all(|v| v.abs() < 1e-9));
            assert!(e[2] < 0.25 * 0.75);
        }
    }
}
