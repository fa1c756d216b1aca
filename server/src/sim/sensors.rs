//! What the robot's own sensors report (go2-facts.md §4.2 `LowState_`): IMU orientation, gyro and
//! accelerometer with white noise and a per-world bias, joint encoders with noise, motor torque
//! estimates and foot contact forces. Ground truth stays in `World::truth`.

use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Uniform};

use super::scenario::{EncoderConfig, ImuConfig};
use super::world::World;
use crate::robot::{Imu, LowState};

/// The noise model of the proprioceptive sensors of one world.
pub struct SensorModel {
    imu: ImuConfig,
    encoders: EncoderConfig,
    rng: ChaCha8Rng,
    gyro_bias: [f64; 3],
    acc_bias: [f64; 3],
}

impl SensorModel {
    /// A noise model seeded by `seed`; biases are drawn once here. `Scenario::parse` refuses
    /// non-finite or negative bounds; one that arrives anyway (a config built in code) draws no bias
    /// and no noise rather than panicking in a world (re)build.
    pub fn new(imu: ImuConfig, encoders: EncoderConfig, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let draw = |rng: &mut ChaCha8Rng, b: f64| -> [f64; 3] {
            match Uniform::new(-b, b) {
                Ok(u) if b.is_finite() && b > 0.0 => [u.sample(rng), u.sample(rng), u.sample(rng)],
                _ => [0.0; 3],
            }
        };
        let gyro_bias = draw(&mut rng, imu.gyro_bias);
        let acc_bias = draw(&mut rng, imu.acc_bias);
        Self { imu, encoders, rng, gyro_bias, acc_bias }
    }

    /// A noise-free model (tests, privileged evaluation).
    pub fn ideal() -> Self {
        let imu = ImuConfig { gyro_noise: 0.0, gyro_bias: 0.0, acc_noise: 0.0, acc_bias: 0.0, orientation_noise: 0.0 };
        Self::new(imu, EncoderConfig { q_noise: 0.0, dq_noise: 0.0 }, 0)
    }

    fn gauss(&mut self, sigma: f64) -> f64 {
        if !(sigma.is_finite() && sigma > 0.0) {
            return 0.0;
        }
        Normal::new(0.0, sigma).map(|n| n.sample(&mut self.rng)).unwrap_or(0.0)
    }

    /// Reads the world's sensors.
    pub fn read(&mut self, world: &World) -> LowState {
        let (gyro, acc) = world.imu_raw();
        let (q, dq) = world.joint_state();
        let foot_force = world.contact_forces().foot_force();
        let r = world.base_rotation();
        let on = self.imu.orientation_noise;
        let tilt = Vector3::new(self.gauss(on), self.gauss(on), self.gauss(on));
        let r_meas = r * UnitQuaternion::from_scaled_axis(tilt);
        let quat = r_meas.quaternion();
        let (gn, an, bg, ba) = (self.imu.gyro_noise, self.imu.acc_noise, self.gyro_bias, self.acc_bias);
        let gyro_b = std::array::from_fn(|i| gyro[i] + bg[i] + self.gauss(gn));
        let acc_b = std::array::from_fn(|i| acc[i] + ba[i] + self.gauss(an));
        let (qn, dqn) = (self.encoders.q_noise, self.encoders.dq_noise);
        let q = std::array::from_fn(|j| q[j] + self.gauss(qn));
        let dq = std::array::from_fn(|j| dq[j] + self.gauss(dqn));
        LowState {
            time_s: world.time(),
            imu: Imu { quat_wxyz: [quat.w, quat.i, quat.j, quat.k], gyro_b, acc_b },
            q,
            dq,
            tau_est: world.applied_torques(),
            foot_force,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::WorldSpec;

    #[test]
    fn non_finite_bounds_give_finite_readings_instead_of_a_panic() {
        let world = World::new(WorldSpec::flat()).expect("flat world builds");
        for v in [f64::NAN, f64::INFINITY, -1.0] {
            let imu = ImuConfig { gyro_noise: v, gyro_bias: v, acc_noise: v, acc_bias: v, orientation_noise: v };
            let mut m = SensorModel::new(imu, EncoderConfig { q_noise: v, dq_noise: v }, 3);
            let s = m.read(&world);
            let all = s.imu.quat_wxyz.iter().chain(&s.imu.gyro_b).chain(&s.imu.acc_b).chain(&s.q).chain(&s.dq);
            assert!(all.copied().all(f64::is_finite), "{v}: {s:?}");
        }
    }
}
