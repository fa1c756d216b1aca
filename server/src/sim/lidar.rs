//! The Go2's Unitree L1 LiDAR (go2-facts.md §3.2): a rotating range finder on the chin (URDF mount
//! (0.289, 0, −0.047) m, pitched 2.8782 rad) covering a 360° × 90° dome about its axis at 21,600
//! samples/s. Rays are cast against the world (terrain and rock, never the robot) with range noise
//! and dropouts; each published cloud holds the returns of the last `accumulate_s` seconds, kept in
//! the world frame as a deskewed cloud would be, and is also given in the current base frame.
//!
//! The sample pattern is non-repetitive like the L1's: sample k points along azimuth 2π·frac(k·φ)
//! (φ the golden ratio) at a polar angle with cos θ = frac(k·√2), area-uniform over the dome.

use std::collections::VecDeque;

use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::scenario::LidarConfig;
use super::world::World;

/// Which world object a return came from (ground truth, for tests and labels in evaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum HitObject {
    /// The terrain.
    Terrain,
    /// The rock.
    Rock,
    /// Something else.
    Other,
}

/// One return.
#[derive(Debug, Clone, Copy)]
struct Return {
    time_s: f64,
    p_w: [f64; 3],
    hit: HitObject,
}

/// A published cloud.
#[derive(Debug, Clone, Default)]
pub struct LidarScan {
    /// Publication time, s.
    pub time_s: f64,
    /// Points, world frame, m.
    pub points_w: Vec<[f32; 3]>,
    /// The same points in the base frame at publication time, m.
    pub points_b: Vec<[f32; 3]>,
    /// What each point hit (truth).
    pub hits: Vec<HitObject>,
    /// Rays cast for this scan and how long casting took, s.
    pub rays_cast: usize,
    /// Wall time spent casting, s.
    pub cast_wall_s: f64,
}

impl LidarScan {
    /// Number of points on the rock.
    pub fn rock_points(&self) -> usize {
        self.hits.iter().filter(|h| **h == HitObject::Rock).count()
    }
}

/// The LiDAR's state: where the pattern is, the accumulated returns, its noise stream.
pub struct Lidar {
    cfg: LidarConfig,
    sample: u64,
    buffer: VecDeque<Return>,
    rng: ChaCha8Rng,
    last_scan_s: Option<f64>,
}

const GOLDEN: f64 = 0.618_033_988_749_894_8;
const SQRT2_FRAC: f64 = 0.414_213_562_373_095_1;

/// Direction of pattern sample `k` in the sensor frame (dome about +z).
pub fn pattern_direction(k: u64) -> [f64; 3] {
    let kf = k as f64;
    let phi = 2.0 * std::f64::consts::PI * (kf * GOLDEN).fract();
    let cos_t = (kf * SQRT2_FRAC).fract();
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    [sin_t * phi.cos(), sin_t * phi.sin(), cos_t]
}

impl Lidar {
    /// A LiDAR with its noise stream seeded by `seed`.
    pub fn new(cfg: LidarConfig, seed: u64) -> Self {
        Self { cfg, sample: 0, buffer: VecDeque::new(), rng: ChaCha8Rng::seed_from_u64(seed ^ 0x11DA_8000), last_scan_s: None }
    }

    /// Seconds between clouds.
    pub fn period_s(&self) -> f64 {
        1.0 / self.cfg.scan_rate_hz
    }

    /// Forgets the accumulated returns (after a reset).
    pub fn clear(&mut self) {
        self.buffer.clear();
        self.last_scan_s = None;
    }

    /// Casts the rays due since the last scan (one scan period's worth at least; a full accumulation
    /// window on the first call) and publishes the cloud.
    pub fn scan(&mut self, world: &mut World) -> LidarScan {
        let now = world.time();
        let window = self.cfg.accumulate_s;
        let since = match self.last_scan_s {
            Some(t) => (now - t).clamp(self.period_s(), window),
            None => window,
        };
        let count = (self.cfg.samples_per_second * since).round().max(1.0) as usize;
        let site = world.ids().lidar_site;
        let (origin, rot) = {
            let data = world.data();
            let m = data.site_xmat()[site];
            (data.site_xpos()[site], Matrix3::from_row_slice(&m))
        };
        let dirs: Vec<[f64; 3]> = (0..count)
            .map(|i| {
                let d = rot * Vector3::from(pattern_direction(self.sample + i as u64));
                [d[0], d[1], d[2]]
            })
            .collect();
        self.sample += count as u64;
        // Only geom group 0 (the world) is visible to the LiDAR.
        let groups = [1, 0, 0, 0, 0, 0];
        let started = std::time::Instant::now();
        let (geoms, dists) = world.data_mut().multi_ray(&origin, &dirs, Some(&groups), true, None, self.cfg.max_range_m, None);
        let cast_wall_s = started.elapsed().as_secs_f64();
        let terrain = world.ids().terrain_geom;
        let rock = world.ids().rock.map(|r| r.geom);
        let noise = Normal::new(0.0, self.cfg.range_noise_m.max(0.0)).ok();
        // Samples are spread evenly over the interval since the last scan.
        for (i, (geom, dist)) in geoms.iter().zip(&dists).enumerate() {
            let Some(g) = geom else { continue };
            if *dist < self.cfg.min_range_m || *dist > self.cfg.max_range_m || self.rng.random_bool(self.cfg.dropout) {
                continue;
            }
            let r = dist + noise.map(|n| n.sample(&mut self.rng)).unwrap_or(0.0);
            let d = dirs[i];
            let hit = if *g == terrain {
                HitObject::Terrain
            } else if Some(*g) == rock {
                HitObject::Rock
            } else {
                HitObject::Other
            };
            let t = now - since + since * (i as f64 + 1.0) / count as f64;
            self.buffer.push_back(Return { time_s: t, p_w: [origin[0] + r * d[0], origin[1] + r * d[1], origin[2] + r * d[2]], hit });
        }
        while self.buffer.front().is_some_and(|p| p.time_s < now - window) {
            self.buffer.pop_front();
        }
        self.last_scan_s = Some(now);
        let r_base = world.base_rotation();
        let p_base = Vector3::from(world.base_position());
        let mut scan = LidarScan { time_s: now, rays_cast: count, cast_wall_s, ..Default::default() };
        for p in &self.buffer {
            let pw = Vector3::from(p.p_w);
            let pb = r_base.inverse_transform_vector(&(pw - p_base));
            scan.points_w.push([pw[0] as f32, pw[1] as f32, pw[2] as f32]);
            scan.points_b.push([pb[0] as f32, pb[1] as f32, pb[2] as f32]);
            scan.hits.push(p.hit);
        }
        scan
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_covers_the_dome_area_uniformly() {
        let n = 20_000;
        let mut upper = 0;
        for k in 0..n {
            let d = pattern_direction(k);
            assert!((d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - 1.0).abs() < 1e-9);
            assert!(d[2] >= 0.0);
            if d[2] > 0.5 {
                upper += 1;
            }
        }
        // Area-uniform on the hemisphere: half the samples have cos θ > 0.5.
        assert!((upper as f64 / n as f64 - 0.5).abs() < 0.01);
    }
}
