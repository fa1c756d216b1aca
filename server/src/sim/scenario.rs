//! Scenarios: TOML descriptions of a trial's world (paper IV: sloped terrain, one random rock, the
//! robot spawned about 1 m away) and their seeded draw into one concrete `WorldSpec`.
//!
//! Every random number of a world comes from one ChaCha8 stream seeded by the scenario seed, in a
//! fixed order, so the same seed gives the same world bit for bit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::path::{Path, PathBuf};

use super::rock::{RockShape, RockSpec};
use super::SimError;

/// A value that is either fixed or drawn uniformly from `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Uniform {
    /// Always this value.
    Fixed(f64),
    /// Drawn from `[min, max]`.
    Range([f64; 2]),
}

impl Uniform {
    /// Draws one value.
    pub fn draw(&self, rng: &mut impl Rng) -> f64 {
        match *self {
            Uniform::Fixed(v) => v,
            Uniform::Range([lo, hi]) if hi > lo => rng.random_range(lo..hi),
            Uniform::Range([lo, _]) => lo,
        }
    }

    /// Smallest and largest value it can take.
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Uniform::Fixed(v) => (v, v),
            Uniform::Range([lo, hi]) => (lo.min(hi), lo.max(hi)),
        }
    }

    fn check(&self, key: &'static str, lo: f64, hi: f64) -> Result<(), ScenarioError> {
        let (a, b) = self.bounds();
        if !(a.is_finite() && b.is_finite()) || a < lo || b > hi {
            return Err(ScenarioError::OutOfRange { key, value: format!("{self:?}"), allowed: format!("{lo}..={hi}") });
        }
        Ok(())
    }
}

/// Why a scenario's TOML is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Not TOML, or a key the scenario does not have.
    #[error("malformed scenario TOML: {0}")]
    Malformed(String),
    /// A value out of its range.
    #[error("{key} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// The key.
        key: &'static str,
        /// Its value as written.
        value: String,
        /// What it may be.
        allowed: String,
    },
}

/// Terrain: a plane tilted toward a direction.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainConfig {
    /// Tilt of the plane, degrees (0–15).
    pub slope_deg: Uniform,
    /// World azimuth of the direction of steepest ascent, degrees.
    pub slope_dir_deg: Uniform,
    /// Sliding friction coefficient of the ground.
    pub friction: Uniform,
}

/// The rock to push.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RockConfig {
    /// Shape family.
    pub shape: RockShapeChoice,
    /// Largest extent across, m (0.10–0.40).
    pub size_m: Uniform,
    /// The two smaller axes relative to the largest (0.3–1).
    pub aspect: Uniform,
    /// Mass, kg.
    pub mass_kg: Uniform,
    /// Sliding friction coefficient.
    pub friction: Uniform,
}

/// Which rock shape family to draw from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RockShapeChoice {
    /// Convex hull of random points.
    Hull,
    /// Perturbed ellipsoid.
    Ellipsoid,
    /// Either, half and half.
    Random,
}

/// Where the robot starts.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpawnConfig {
    /// Horizontal distance from the rock centre, m.
    pub distance_m: Uniform,
    /// Robot yaw relative to facing the rock, degrees.
    pub heading_offset_deg: Uniform,
}

/// The simulated Unitree L1 LiDAR (go2-facts.md §3.2).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LidarConfig {
    /// Ranging samples per second.
    pub samples_per_second: f64,
    /// Clouds published per second.
    pub scan_rate_hz: f64,
    /// Each cloud holds the returns of this many past seconds.
    pub accumulate_s: f64,
    /// Blind zone, m.
    pub min_range_m: f64,
    /// Maximum range, m.
    pub max_range_m: f64,
    /// Range noise standard deviation, m.
    pub range_noise_m: f64,
    /// Probability that a return is lost.
    pub dropout: f64,
}

/// IMU noise model.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuConfig {
    /// Gyro white noise, rad/s.
    pub gyro_noise: f64,
    /// Gyro bias bound, rad/s (drawn once per world).
    pub gyro_bias: f64,
    /// Accelerometer white noise, m/s².
    pub acc_noise: f64,
    /// Accelerometer bias bound, m/s².
    pub acc_bias: f64,
    /// Orientation noise, rad (small rotation about a random axis).
    pub orientation_noise: f64,
}

/// Joint encoder noise.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncoderConfig {
    /// Position noise, rad.
    pub q_noise: f64,
    /// Velocity noise, rad/s.
    pub dq_noise: f64,
}

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Terrain.
    pub terrain: TerrainConfig,
    /// Rock; absent for a world without one (locomotion training).
    pub rock: Option<RockConfig>,
    /// Robot spawn.
    pub spawn: SpawnConfig,
    /// LiDAR.
    pub lidar: LidarConfig,
    /// IMU.
    pub imu: ImuConfig,
    /// Encoders.
    pub encoders: EncoderConfig,
}

/// Folder of the shipped assets (robot model, scenarios, policies).
pub fn assets_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

impl Scenario {
    /// Loads `assets/scenarios/<name>.toml`, or the file `name` when it is a path to a `.toml`.
    pub fn load(name: &str) -> Result<Self, SimError> {
        let path = if name.ends_with(".toml") || name.contains('/') {
            PathBuf::from(name)
        } else {
            assets_dir().join("scenarios").join(format!("{name}.toml"))
        };
        if !path.exists() {
            let known = Self::names().join(", ");
            return Err(SimError::Scenario {
                path,
                reason: format!("no such scenario (shipped: {known}); pass a name from assets/scenarios or a .toml path"),
            });
        }
        let text = std::fs::read_to_string(&path).map_err(|e| SimError::Scenario { path: path.clone(), reason: e.to_string() })?;
        Self::parse(&text).map_err(|e| SimError::Scenario { path, reason: e.to_string() })
    }

    /// Parses and validates scenario TOML.
    pub fn parse(text: &str) -> Result<Self, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Malformed(e.message().to_string()))?;
        s.validate()?;
        Ok(s)
    }

    /// Names of the shipped scenarios.
    pub fn names() -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(assets_dir().join("scenarios"))
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .filter_map(|e| e.path().file_stem().map(|s| s.to_string_lossy().into_owned()))
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        names
    }

    fn validate(&self) -> Result<(), ScenarioError> {
        self.terrain.slope_deg.check("terrain.slope_deg", 0.0, 15.0)?;
        self.terrain.slope_dir_deg.check("terrain.slope_dir_deg", -360.0, 720.0)?;
        self.terrain.friction.check("terrain.friction", 0.05, 3.0)?;
        if let Some(rock) = &self.rock {
            rock.size_m.check("rock.size_m", 0.10, 0.40)?;
            rock.aspect.check("rock.aspect", 0.3, 1.0)?;
            rock.mass_kg.check("rock.mass_kg", 0.05, 50.0)?;
            rock.friction.check("rock.friction", 0.05, 3.0)?;
        }
        self.spawn.distance_m.check("spawn.distance_m", 0.3, 5.0)?;
        self.spawn.heading_offset_deg.check("spawn.heading_offset_deg", -180.0, 180.0)?;
        let l = &self.lidar;
        let positive = [
            ("lidar.samples_per_second", l.samples_per_second),
            ("lidar.scan_rate_hz", l.scan_rate_hz),
            ("lidar.accumulate_s", l.accumulate_s),
            ("lidar.max_range_m", l.max_range_m),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ScenarioError::OutOfRange { key, value: v.to_string(), allowed: "a positive number".into() });
            }
        }
        if !(0.0..1.0).contains(&l.dropout) {
            return Err(ScenarioError::OutOfRange { key: "lidar.dropout", value: l.dropout.to_string(), allowed: "[0, 1)".into() });
        }
        // Noise and bias bounds: NaN or ∞ here would reach the sensor model at every world (re)build.
        let (i, e) = (&self.imu, &self.encoders);
        let non_negative = [
            ("lidar.min_range_m", l.min_range_m),
            ("lidar.range_noise_m", l.range_noise_m),
            ("imu.gyro_noise", i.gyro_noise),
            ("imu.gyro_bias", i.gyro_bias),
            ("imu.acc_noise", i.acc_noise),
            ("imu.acc_bias", i.acc_bias),
            ("imu.orientation_noise", i.orientation_noise),
            ("encoders.q_noise", e.q_noise),
            ("encoders.dq_noise", e.dq_noise),
        ];
        for (key, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ScenarioError::OutOfRange { key, value: v.to_string(), allowed: "a finite number ≥ 0".into() });
            }
        }
        Ok(())
    }

    /// Draws the concrete world of `seed`.
    pub fn draw(&self, seed: u64) -> WorldSpec {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let slope_rad = self.terrain.slope_deg.draw(&mut rng).to_radians();
        let slope_dir_rad = self.terrain.slope_dir_deg.draw(&mut rng).to_radians();
        let ground_friction = self.terrain.friction.draw(&mut rng);
        let rock = self.rock.as_ref().map(|r| {
            let shape = match r.shape {
                RockShapeChoice::Hull => RockShape::Hull,
                RockShapeChoice::Ellipsoid => RockShape::Ellipsoid,
                RockShapeChoice::Random => {
                    if rng.random_bool(0.5) {
                        RockShape::Hull
                    } else {
                        RockShape::Ellipsoid
                    }
                }
            };
            let size = r.size_m.draw(&mut rng);
            let aspect = [r.aspect.draw(&mut rng), r.aspect.draw(&mut rng)];
            let mass = r.mass_kg.draw(&mut rng);
            let friction = r.friction.draw(&mut rng);
            let yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            RockSpec::generate(shape, size, aspect, mass, friction, yaw, &mut rng)
        });
        let distance = self.spawn.distance_m.draw(&mut rng);
        let bearing = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let offset = self.spawn.heading_offset_deg.draw(&mut rng).to_radians();
        let robot_xy = [distance * bearing.cos(), distance * bearing.sin()];
        // Facing the rock (at the origin) means looking along -bearing.
        let robot_yaw = wrap_angle(bearing + std::f64::consts::PI + offset);
        WorldSpec {
            seed,
            slope_rad,
            slope_dir_rad,
            ground_friction,
            rock,
            robot_xy,
            robot_yaw,
            sensor_seed: rng.random(),
        }
    }
}

/// Wraps an angle into [−π, π).
pub use crate::affordance::transforms::wrap_to_pi as wrap_angle;

/// One concrete world, drawn from a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldSpec {
    /// The seed it was drawn from.
    pub seed: u64,
    /// Terrain tilt, rad.
    pub slope_rad: f64,
    /// World azimuth of the steepest ascent, rad.
    pub slope_dir_rad: f64,
    /// Ground friction.
    pub ground_friction: f64,
    /// The rock, centred at the world origin's xy.
    pub rock: Option<RockSpec>,
    /// Robot base start, world xy, m.
    pub robot_xy: [f64; 2],
    /// Robot start yaw, rad.
    pub robot_yaw: f64,
    /// Seed of the sensor noise streams.
    pub sensor_seed: u64,
}

impl WorldSpec {
    /// A flat, rock-free world with the robot at the origin (training and unit tests).
    pub fn flat() -> Self {
        Self {
            seed: 0,
            slope_rad: 0.0,
            slope_dir_rad: 0.0,
            ground_friction: 0.8,
            rock: None,
            robot_xy: [0.0, 0.0],
            robot_yaw: 0.0,
            sensor_seed: 0,
        }
    }

    /// Unit normal of the terrain plane, world frame.
    pub fn ground_normal_w(&self) -> [f64; 3] {
        let (s, c) = self.slope_rad.sin_cos();
        [-s * self.slope_dir_rad.cos(), -s * self.slope_dir_rad.sin(), c]
    }

    /// Height of the terrain at world (x, y), m: the plane passes through the origin.
    pub fn ground_height(&self, x: f64, y: f64) -> f64 {
        self.slope_rad.tan() * (x * self.slope_dir_rad.cos() + y * self.slope_dir_rad.sin())
    }
}

/// Path of a scenario file, for error messages.
pub fn scenario_path(name: &str) -> PathBuf {
    if Path::new(name).extension().is_some() {
        PathBuf::from(name)
    } else {
        assets_dir().join("scenarios").join(format!("{name}.toml"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scenario_loads_and_draws_deterministically() {
        let s = Scenario::load("default").unwrap();
        assert_eq!(s.draw(7), s.draw(7));
        assert_ne!(s.draw(7), s.draw(8));
    }

    #[test]
    fn every_shipped_scenario_loads_and_heavy_differs_from_default_only_in_rock_mass() {
        let names = Scenario::names();
        for n in ["default", "flat", "heavy", "slope8"] {
            assert!(names.iter().any(|x| x == n), "{n} missing from {names:?}");
        }
        for n in &names {
            Scenario::load(n).unwrap_or_else(|e| panic!("{n}: {e}"));
        }
        let (d, h) = (Scenario::load("default").unwrap().draw(3), Scenario::load("heavy").unwrap().draw(3));
        let (rd, rh) = (d.rock.as_ref().unwrap(), h.rock.as_ref().unwrap());
        assert!((0.8..=2.5).contains(&rd.mass_kg) && (2.5..=6.0).contains(&rh.mass_kg), "{} {}", rd.mass_kg, rh.mass_kg);
        assert_eq!((d.slope_rad, d.slope_dir_rad, rd.friction, rd.vertices.len()), (h.slope_rad, h.slope_dir_rad, rh.friction, rh.vertices.len()));
    }

    #[test]
    fn out_of_range_slope_is_refused_with_the_key() {
        let text = std::fs::read_to_string(assets_dir().join("scenarios/default.toml")).unwrap();
        let bad = text.replace("slope_deg = [4.0, 10.0]", "slope_deg = 20.0");
        let err = Scenario::parse(&bad).unwrap_err();
        assert!(matches!(err, ScenarioError::OutOfRange { key: "terrain.slope_deg", .. }), "{err}");
        assert!(err.to_string().contains("terrain.slope_deg = Fixed(20.0) is out of range: allowed 0..=15"), "{err}");
    }

    #[test]
    fn non_finite_noise_and_bias_are_refused_with_the_key() {
        let text = std::fs::read_to_string(assets_dir().join("scenarios/default.toml")).unwrap();
        let cases = [
            ("gyro_bias = 0.002", "gyro_bias = nan", "imu.gyro_bias"),
            ("acc_bias = 0.02", "acc_bias = inf", "imu.acc_bias"),
            ("gyro_noise = 0.005", "gyro_noise = -0.1", "imu.gyro_noise"),
            ("orientation_noise = 0.002", "orientation_noise = nan", "imu.orientation_noise"),
            ("q_noise = 0.001", "q_noise = -inf", "encoders.q_noise"),
            ("range_noise_m = 0.01", "range_noise_m = nan", "lidar.range_noise_m"),
        ];
        for (from, to, key) in cases {
            assert!(text.contains(from), "{from}");
            let err = Scenario::parse(&text.replace(from, to)).unwrap_err();
            assert!(matches!(&err, ScenarioError::OutOfRange { key: k, .. } if *k == key), "{to}: {err}");
            assert!(err.to_string().contains(key) && err.to_string().contains("finite"), "{err}");
        }
        // Loaded from a file, the error names the file.
        let dir = std::env::temp_dir().join(format!("felis-scenario-nan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("nan_bias.toml");
        std::fs::write(&path, text.replace("gyro_bias = 0.002", "gyro_bias = nan")).unwrap();
        let err = Scenario::load(path.to_str().unwrap()).unwrap_err().to_string();
        assert!(err.contains("nan_bias.toml") && err.contains("imu.gyro_bias"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn malformed_toml_and_unknown_scenario_give_clear_errors() {
        assert!(Scenario::parse("[terrain\nslope").unwrap_err().to_string().contains("malformed"));
        let err = Scenario::load("no_such_scenario").unwrap_err().to_string();
        assert!(err.contains("no_such_scenario.toml") && err.contains("default"), "{err}");
    }

    #[test]
    fn ground_plane_geometry() {
        let mut w = WorldSpec::flat();
        w.slope_rad = 10f64.to_radians();
        w.slope_dir_rad = std::f64::consts::FRAC_PI_2; // ascending toward +y
        assert!((w.ground_height(0.0, 1.0) - 10f64.to_radians().tan()).abs() < 1e-12);
        assert!(w.ground_height(1.0, 0.0).abs() < 1e-12);
        let n = w.ground_normal_w();
        // The normal leans away from the ascent direction.
        assert!(n[1] < 0.0 && n[2] > 0.9);
        assert!((wrap_angle(std::f64::consts::PI) + std::f64::consts::PI).abs() < 1e-12);
    }
}
