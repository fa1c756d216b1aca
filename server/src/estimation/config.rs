//! The estimator's settings (paper V "State Estimation"): IMU noise densities, the leg-odometry
//! pseudo-measurement's noise, the attitude aid, the OCELOT contact detector's load model and GLRT,
//! the initial covariance and the divergence limits. Every key has a default that works on the
//! simulated Go2 (`assets/scenarios/*.toml` sensor models); a TOML file may set any subset.

use serde::{Deserialize, Serialize};

/// IMU noise (per 5 ms sample) and the accelerometer's lever arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImuNoise {
    /// Accelerometer white noise, m/s² per sample (the sensor's 0.05 inflated for the unmodelled
    /// angular-acceleration term at the lever arm).
    pub acc_noise: f64,
    /// Gyro white noise, rad/s per sample.
    pub gyro_noise: f64,
    /// Accelerometer bias random walk, m/s² per √s.
    pub acc_bias_walk: f64,
    /// Gyro bias random walk, rad/s per √s.
    pub gyro_bias_walk: f64,
    /// IMU position in the base frame, m (assets/go2/go2.xml site "imu"): its centripetal
    /// acceleration is removed before integration.
    pub lever_arm_b: [f64; 3],
}

impl Default for ImuNoise {
    fn default() -> Self {
        Self { acc_noise: 0.3, gyro_noise: 0.005, acc_bias_walk: 0.002, gyro_bias_walk: 0.0002, lever_arm_b: [-0.02557, 0.0, 0.04232] }
    }
}

/// The leg-odometry pseudo-measurement h(x) = v + R·v_rel,i = 0 of a stance leg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LegOdometry {
    /// Noise of a stance foot's world velocity, m/s (slip, encoder noise, the foot's compliance);
    /// divided by √p for a contact probability p.
    pub velocity_noise_mps: f64,
    /// Innovations whose NIS exceeds this (χ²₃) are dropped as outliers (a slipping foot).
    pub nis_gate: f64,
    /// After a touchdown the foot centre rises off the ground along the ground's normal at this
    /// speed, m/s, until it has risen `touchdown_compression_m`: the contact's compression at impact
    /// (taken before the detector sees the foot still) relaxing through the stance. The defaults
    /// are the simulated Go2's soft contact (3–6 mm at impact, relaxing over the stance, against
    /// MuJoCo truth, `docs/estimation.md`); a real foot's rubber needs its own figures (0: off).
    pub stance_rise_mps: f64,
    pub touchdown_compression_m: f64,
}

impl Default for LegOdometry {
    fn default() -> Self {
        Self { velocity_noise_mps: 0.08, nis_gate: 30.0, stance_rise_mps: 0.035, touchdown_compression_m: 0.005 }
    }
}

/// How the IMU's own orientation (`IMUState_.quaternion`) aids the filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeAid {
    /// The full quaternion (roll, pitch and yaw): yaw then drifts as the IMU's does.
    #[default]
    Full,
    /// Its gravity direction only (roll and pitch): yaw is the gyro's integral.
    Tilt,
    /// None: attitude from the gyro alone.
    Off,
}

/// The attitude aid and its noise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Attitude {
    /// Which part of the IMU's quaternion is used.
    pub aid: AttitudeAid,
    /// Its noise, rad (the sensor's 0.002 inflated).
    pub noise_rad: f64,
}

impl Default for Attitude {
    fn default() -> Self {
        Self { aid: AttitudeAid::Full, noise_rad: 0.01 }
    }
}

/// OCELOT's contact detector per leg: a two-mode Gaussian load model on the foot force and a GLRT
/// on the estimated foot velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactConfig {
    /// Foot force in swing: mean and standard deviation, N.
    pub swing_mean_n: f64,
    pub swing_std_n: f64,
    /// Foot force in stance: mean and standard deviation, N (the Go2's feet carry 20–60 N each
    /// while they stand).
    pub stance_mean_n: f64,
    pub stance_std_n: f64,
    /// Prior probability of stance.
    pub stance_prior: f64,
    /// GLRT window, samples (5 ms each; longer windows delay touchdowns by as many samples).
    pub glrt_window: usize,
    /// Standard deviation of a stance foot's estimated world velocity, m/s.
    pub foot_velocity_std_mps: f64,
    /// GLRT threshold on the window's mean ‖v_foot‖² / σ² (3 expected in stance; 36 with σ = 0.1 m/s is a 0.6 m/s foot).
    pub glrt_threshold: f64,
    /// Contact probability above which a swing leg is declared in stance, and below which a
    /// stance leg is declared in swing (hysteresis).
    pub on_probability: f64,
    pub off_probability: f64,
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self {
            swing_mean_n: 0.0,
            swing_std_n: 2.0,
            stance_mean_n: 25.0,
            stance_std_n: 12.0,
            stance_prior: 0.5,
            glrt_window: 1,
            foot_velocity_std_mps: 0.1,
            glrt_threshold: 36.0,
            on_probability: 0.5,
            off_probability: 0.3,
        }
    }
}

/// Initial standard deviations of the error state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Initial {
    /// Position, m.
    pub position_m: f64,
    /// Velocity, m/s.
    pub velocity_mps: f64,
    /// Attitude, rad.
    pub attitude_rad: f64,
    /// Accelerometer bias, m/s².
    pub acc_bias: f64,
    /// Gyro bias, rad/s.
    pub gyro_bias: f64,
}

impl Default for Initial {
    fn default() -> Self {
        Self { position_m: 0.001, velocity_mps: 0.05, attitude_rad: 0.02, acc_bias: 0.05, gyro_bias: 0.005 }
    }
}

/// When the estimate counts as diverged (the wrapper then fails the robot's tick).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Divergence {
    /// Largest credible base speed, m/s.
    pub max_speed_mps: f64,
    /// Largest credible velocity standard deviation, m/s.
    pub max_velocity_std_mps: f64,
}

impl Default for Divergence {
    fn default() -> Self {
        Self { max_speed_mps: 5.0, max_velocity_std_mps: 2.0 }
    }
}

/// The whole estimator configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct EstimatorConfig {
    pub imu: ImuNoise,
    pub leg: LegOdometry,
    pub attitude: Attitude,
    pub contact: ContactConfig,
    pub initial: Initial,
    pub divergence: Divergence,
}

impl EstimatorConfig {
    /// Reads a TOML file; keys left out keep their defaults.
    pub fn load(path: &std::path::Path) -> Result<Self, super::EstimationError> {
        let text = std::fs::read_to_string(path).map_err(|e| super::EstimationError::Config(format!("{}: {e}", path.display())))?;
        let cfg: Self = toml::from_str(&text).map_err(|e| super::EstimationError::Config(format!("{}: {e}", path.display())))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Checks every noise is positive and the probabilities ordered.
    pub fn validate(&self) -> Result<(), super::EstimationError> {
        let c = &self.contact;
        let positive = [
            ("imu.acc_noise", self.imu.acc_noise),
            ("imu.gyro_noise", self.imu.gyro_noise),
            ("leg.velocity_noise_mps", self.leg.velocity_noise_mps),
            ("attitude.noise_rad", self.attitude.noise_rad),
            ("contact.swing_std_n", c.swing_std_n),
            ("contact.stance_std_n", c.stance_std_n),
            ("contact.foot_velocity_std_mps", c.foot_velocity_std_mps),
            ("contact.glrt_threshold", c.glrt_threshold),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(super::EstimationError::Config(format!("{name} must be a positive number, got {v}")));
            }
        }
        for (name, v) in [("leg.stance_rise_mps", self.leg.stance_rise_mps), ("leg.touchdown_compression_m", self.leg.touchdown_compression_m)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(super::EstimationError::Config(format!("{name} must be a number ≥ 0, got {v}")));
            }
        }
        if c.glrt_window == 0 {
            return Err(super::EstimationError::Config("contact.glrt_window must be at least 1".into()));
        }
        if !(0.0 < c.off_probability && c.off_probability <= c.on_probability && c.on_probability < 1.0 && 0.0 < c.stance_prior && c.stance_prior < 1.0) {
            return Err(super::EstimationError::Config("contact: need 0 < off_probability ≤ on_probability < 1 and 0 < stance_prior < 1".into()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_partial_toml_keeps_the_other_defaults_and_bad_values_are_refused() {
        let cfg: EstimatorConfig = toml::from_str("[contact]\nglrt_threshold = 12.0\n[attitude]\naid = \"tilt\"\n").unwrap();
        assert_eq!(cfg.contact.glrt_threshold, 12.0);
        assert_eq!(cfg.attitude.aid, AttitudeAid::Tilt);
        assert_eq!(cfg.leg, LegOdometry::default());
        cfg.validate().unwrap();
        let mut bad = cfg.clone();
        bad.contact.on_probability = 0.2;
        assert!(bad.validate().is_err());
        assert!(toml::from_str::<EstimatorConfig>("[contact]\nnope = 1\n").is_err());
    }
}
