//! The estimator of paper V "State Estimation" on `LowState` alone: at every 5 ms sample the IMU
//! propagates the error-state EKF, the IMU's orientation aids its attitude, OCELOT's detector
//! (`contact`) decides which legs stand, each standing leg's zero-velocity pseudo-measurement
//! corrects the velocity through the leg's kinematics (`kinematics`), and the ground under the base
//! is the plane through the feet's last stance positions. The result is a [`BaseState`] as the
//! policies and the mission read it, its covariances and NIS beside it.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::config::{AttitudeAid, EstimatorConfig};
use super::contact::{ContactEstimate, LegContact};
use super::ekf::{self, ErrorStateEkf, Update};
use super::kinematics::{self, FOOT_RADIUS_M};
use super::EstimationError;
use crate::go2::{self, NUM_FEET};
use crate::robot::{BaseState, LowState};

/// The filter's health and the detector's view after the last sample.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Diagnostics {
    /// Contact probability per leg (FR, FL, RR, RL).
    pub contact_probability: [f64; NUM_FEET],
    /// Stance decision per leg.
    pub stance: [bool; NUM_FEET],
    /// NIS of each leg's velocity update this sample (NaN: the leg was in swing or gated out).
    pub nis_leg: [f64; NUM_FEET],
    /// NIS of the attitude update this sample.
    pub nis_attitude: f64,
    /// Standard deviations of the position, velocity and attitude errors (largest axis).
    pub position_std_m: f64,
    pub velocity_std_mps: f64,
    pub attitude_std_rad: f64,
    /// Bias estimates, base frame.
    pub acc_bias: [f64; 3],
    pub gyro_bias: [f64; 3],
}

/// The estimator of one robot.
#[derive(Debug, Clone)]
pub struct Estimator {
    cfg: EstimatorConfig,
    ekf: ErrorStateEkf,
    contacts: [LegContact; NUM_FEET],
    /// Each foot's centre at its latest stance, world frame.
    touch_w: [Vector3<f64>; NUM_FEET],
    /// Each stance foot's touchdown compression still to relax, m.
    compression_m: [f64; NUM_FEET],
    last_time_s: f64,
    diag: Diagnostics,
    state: BaseState,
    diverged: Option<String>,
}

fn imu_quaternion(low: &LowState) -> UnitQuaternion<f64> {
    let [w, x, y, z] = low.imu.quat_wxyz;
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z))
}

impl Estimator {
    /// Initialisation from standing: the robot at rest at `p_base_w` (the odometry frame's
    /// anchor), its attitude the IMU's, every foot on the ground.
    pub fn standing(cfg: EstimatorConfig, low: &LowState, p_base_w: [f64; 3]) -> Self {
        let i = &cfg.initial;
        let q = imu_quaternion(low);
        let ekf = ErrorStateEkf::new(Vector3::from(p_base_w), q, [i.position_m, i.velocity_mps, i.attitude_rad, i.acc_bias, i.gyro_bias], cfg.imu.clone());
        let contacts = std::array::from_fn(|_| LegContact::new(&cfg.contact));
        let mut e = Self { cfg, ekf, contacts, touch_w: [Vector3::zeros(); NUM_FEET], compression_m: [0.0; NUM_FEET], last_time_s: low.time_s, diag: Diagnostics::default(), state: BaseState::default(), diverged: None };
        let r = e.ekf.rotation();
        for (l, k) in kinematics::legs(&low.q).iter().enumerate() {
            e.touch_w[l] = e.ekf.p + r * k.p_foot_b;
        }
        e.state = e.base_state_of(low);
        e
    }

    /// Puts the estimate back at rest at `p_base_w` (a sim-only teleport), keeping the biases.
    pub fn reanchor(&mut self, low: &LowState, p_base_w: [f64; 3]) {
        let (ba, bg) = (self.ekf.ba, self.ekf.bg);
        *self = Self::standing(self.cfg.clone(), low, p_base_w);
        self.ekf.ba = ba;
        self.ekf.bg = bg;
    }

    /// The configuration.
    pub fn config(&self) -> &EstimatorConfig {
        &self.cfg
    }

    /// The filter.
    pub fn filter(&self) -> &ErrorStateEkf {
        &self.ekf
    }

    /// The base's state now (the last finite one once diverged).
    pub fn state(&self) -> &BaseState {
        &self.state
    }

    /// The filter's health after the last sample.
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diag
    }

    /// Why the estimate diverged, once it has.
    pub fn diverged(&self) -> Option<&str> {
        self.diverged.as_deref()
    }

    /// One `LowState` sample.
    pub fn update(&mut self, low: &LowState) -> Result<(), EstimationError> {
        if let Some(why) = &self.diverged {
            return Err(EstimationError::Diverged(why.clone()));
        }
        let dt = low.time_s - self.last_time_s;
        let dt = if dt > 0.0 && dt < 0.05 { dt } else { go2::PHYSICS_DT };
        self.last_time_s = low.time_s;
        let acc = Vector3::from(low.imu.acc_b);
        let gyro = Vector3::from(low.imu.gyro_b);
        if !(acc.iter().chain(gyro.iter()).all(|x| x.is_finite()) && low.q.iter().chain(low.dq.iter()).chain(low.foot_force.iter()).all(|x| x.is_finite())) {
            return self.diverge("LowState carried a non-finite IMU, encoder or foot-force value".into());
        }
        self.ekf.propagate(&acc, &gyro, dt);
        let q_meas = imu_quaternion(low);
        let att = self.cfg.attitude.clone();
        let att_update = match att.aid {
            AttitudeAid::Full if q_meas.coords.iter().all(|x| x.is_finite()) => Some(self.ekf.update_attitude(&q_meas, att.noise_rad)),
            AttitudeAid::Tilt if q_meas.coords.iter().all(|x| x.is_finite()) => Some(self.ekf.update_tilt(&q_meas, att.noise_rad)),
            _ => None,
        };
        self.diag.nis_attitude = att_update.map_or(f64::NAN, |u| u.nis);
        self.legs(low, &gyro, dt);
        let d = &mut self.diag;
        let cov = &self.ekf.cov;
        let sd = |b: usize| (0..3).map(|i| cov[(b + i, b + i)]).fold(0.0, f64::max).sqrt();
        d.position_std_m = sd(ekf::P);
        d.velocity_std_mps = sd(ekf::V);
        d.attitude_std_rad = sd(ekf::TH);
        d.acc_bias = self.ekf.ba.into();
        d.gyro_bias = self.ekf.bg.into();
        let div = &self.cfg.divergence;
        if !self.ekf.is_finite() {
            return self.diverge(format!("non-finite state at t = {:.3} s", low.time_s));
        }
        if self.ekf.v.norm() > div.max_speed_mps {
            return self.diverge(format!("base speed {:.1} m/s over {:.1} m/s at t = {:.3} s", self.ekf.v.norm(), div.max_speed_mps, low.time_s));
        }
        let v_std = d.velocity_std_mps;
        if v_std > div.max_velocity_std_mps {
            return self.diverge(format!("velocity uncertainty {v_std:.2} m/s over {:.2} m/s at t = {:.3} s (no leg in stance for too long)", div.max_velocity_std_mps, low.time_s));
        }
        let state = self.base_state_of(low);
        if !state_is_finite(&state) {
            return self.diverge(format!("non-finite base state at t = {:.3} s", low.time_s));
        }
        self.state = state;
        Ok(())
    }

    fn diverge(&mut self, why: String) -> Result<(), EstimationError> {
        self.diverged = Some(why.clone());
        Err(EstimationError::Diverged(why))
    }

    /// Contact detection and the stance legs' velocity updates.
    fn legs(&mut self, low: &LowState, gyro: &Vector3<f64>, dt: f64) {
        let kin = kinematics::legs(&low.q);
        let c = self.cfg.contact.clone();
        let leg = self.cfg.leg.clone();
        let n = self.ground_normal();
        for l in 0..NUM_FEET {
            let k = &kin[l];
            let dq = kinematics::leg_rates(&low.dq, l);
            let r = self.ekf.rotation();
            let w = self.ekf.omega_b(gyro);
            let v_rel = k.foot_velocity_b(&dq);
            // Known motions of the contact point relative to the foot centre: the foot sphere
            // rolls (the calf's world rate × (−r·n)), and its centre rises off the ground along n
            // as the touchdown's compression relaxes.
            let was_stance = self.contacts[l].stance();
            let (rise_mps, _) = relaxation(self.compression_m[l], leg.stance_rise_mps, dt);
            let v_contact_w = self.ekf.v + r * (v_rel + w.cross(&k.p_foot_b)) + contact_point_rate(&(r * (w + k.calf_rate_b(&dq))), &n, FOOT_RADIUS_M, rise_mps);
            let e: ContactEstimate = self.contacts[l].update(&c, low.foot_force[l], &v_contact_w);
            if !e.stance {
                self.compression_m[l] = 0.0;
            } else if !was_stance {
                self.compression_m[l] = leg.touchdown_compression_m;
            }
            let (rise_mps, left_m) = relaxation(self.compression_m[l], leg.stance_rise_mps, dt);
            self.compression_m[l] = left_m;
            let extra_w = contact_point_rate(&(r * (w + k.calf_rate_b(&dq))), &n, FOOT_RADIUS_M, rise_mps);
            self.diag.contact_probability[l] = e.probability;
            self.diag.stance[l] = e.stance;
            self.diag.nis_leg[l] = f64::NAN;
            if e.stance {
                let sigma = leg.velocity_noise_mps / e.probability.max(0.1).sqrt();
                let u: Update = self.ekf.update_leg_velocity(&k.p_foot_b, &v_rel, gyro, &extra_w, sigma, leg.nis_gate);
                self.diag.nis_leg[l] = u.nis;
                self.touch_w[l] = self.ekf.p + self.ekf.rotation() * k.p_foot_b;
            }
        }
    }

    /// The plane through the feet's last stance centres at (x, y), least squares: its height there
    /// and its slopes (∂z/∂x, ∂z/∂y); None when the feet are collinear.
    fn stance_plane(&self, x: f64, y: f64) -> Option<Vector3<f64>> {
        let mut ata = Matrix3::zeros();
        let mut atb = Vector3::zeros();
        for p in &self.touch_w {
            let row = Vector3::new(1.0, p.x - x, p.y - y);
            ata += row * row.transpose();
            atb += row * p.z;
        }
        match ata.try_inverse() {
            Some(inv) if ata.determinant().abs() > 1e-8 => Some(inv * atb),
            _ => None,
        }
    }

    /// The ground height under (x, y): the plane through the feet's last stance centres (their
    /// mean height when they are collinear), lowered by the foot radius.
    pub fn ground_height(&self, x: f64, y: f64) -> f64 {
        match self.stance_plane(x, y) {
            Some(sol) => sol.x - FOOT_RADIUS_M * (1.0 + sol.y * sol.y + sol.z * sol.z).sqrt(),
            None => self.touch_w.iter().map(|p| p.z).sum::<f64>() / NUM_FEET as f64 - FOOT_RADIUS_M,
        }
    }

    /// The ground's upward unit normal, world frame, from the stance plane (up when the feet are
    /// collinear).
    pub fn ground_normal(&self) -> Vector3<f64> {
        self.stance_plane(self.ekf.p.x, self.ekf.p.y).map_or(Vector3::z(), |sol| plane_normal(sol.y, sol.z))
    }

    fn base_state_of(&self, low: &LowState) -> BaseState {
        let f = &self.ekf;
        let r = f.rotation();
        let rt = r.transpose();
        let kin = kinematics::legs(&low.q);
        let p = f.p;
        let w = f.omega_b(&Vector3::from(low.imu.gyro_b));
        BaseState {
            time_s: low.time_s,
            p_base_w: p.into(),
            q_base_w: [f.q.w, f.q.i, f.q.j, f.q.k],
            yaw_rad: f.q.euler_angles().2,
            v_base_b: (rt * f.v).into(),
            w_base_b: w.into(),
            g_proj_b: (rt * -Vector3::z()).into(),
            q: low.q,
            dq: low.dq,
            p_feet_w: std::array::from_fn(|l| (p + r * kin[l].p_foot_b).into()),
            foot_force: low.foot_force,
            ground_z_m: self.ground_height(p.x, p.y),
        }
    }
}

/// The compression left after `dt` relaxing at `rate_mps` from `left_m`, and the mean rise speed
/// over `dt` that takes it there, m/s.
pub fn relaxation(left_m: f64, rate_mps: f64, dt: f64) -> (f64, f64) {
    let step = (rate_mps * dt).min(left_m).max(0.0);
    (if dt > 0.0 { step / dt } else { 0.0 }, left_m - step)
}

/// The upward unit normal of the plane z = a + sx·x + sy·y.
pub fn plane_normal(sx: f64, sy: f64) -> Vector3<f64> {
    Vector3::new(-sx, -sy, 1.0).normalize()
}

/// The world velocity of a stance foot's contact point relative to its centre: the sphere of radius
/// `radius_m` rolls at the calf's world rate `w_calf_w` (the contact point at −r·n from the centre),
/// and the centre rises along the ground normal `n` at `rise_mps`.
pub fn contact_point_rate(w_calf_w: &Vector3<f64>, n: &Vector3<f64>, radius_m: f64, rise_mps: f64) -> Vector3<f64> {
    w_calf_w.cross(&(-radius_m * n)) - rise_mps * n
}

fn state_is_finite(s: &BaseState) -> bool {
    s.p_base_w.iter().chain(&s.q_base_w).chain(&s.v_base_b).chain(&s.w_base_b).chain(&s.g_proj_b).chain(&s.q).chain(&s.dq).all(|x| x.is_finite())
        && s.p_feet_w.iter().flatten().all(|x| x.is_finite())
        && s.yaw_rad.is_finite()
        && s.ground_z_m.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compression_relaxes_at_its_rate_until_spent() {
        // 5 mm at 0.035 m/s over 5 ms ticks: 0.175 mm a tick, 28 of them (4.9 mm), and a 29th that
        // takes the last 0.1 mm at 0.02 m/s.
        let (mut left, mut ticks) = (0.005, 0);
        while left > 1e-12 {
            let (rate, next) = relaxation(left, 0.035, 0.005);
            assert!(rate <= 0.035 + 1e-12 && next < left);
            left = next;
            ticks += 1;
        }
        assert_eq!(ticks, 29);
        let (rate, left) = relaxation(0.0001, 0.035, 0.005);
        assert!((rate - 0.02).abs() < 1e-12 && left == 0.0, "{rate} {left}");
        assert_eq!(relaxation(0.0, 0.035, 0.005), (0.0, 0.0));
    }

    #[test]
    fn the_plane_normal_by_hand() {
        assert!((plane_normal(0.0, 0.0) - Vector3::z()).norm() < 1e-15);
        // Rising 8° along +x: the normal leans back, (−sin 8°, 0, cos 8°) = (−0.139173, 0, 0.990268).
        let n = plane_normal(8f64.to_radians().tan(), 0.0);
        assert!((n - Vector3::new(-0.139173, 0.0, 0.990268)).norm() < 1e-6, "{n}");
    }

    #[test]
    fn the_contact_point_rate_by_hand() {
        // Calf turning at 10 rad/s about +y over flat ground: the contact point 0.022 m below the
        // centre moves at (0, 10, 0) × (0, 0, −0.022) = (−0.22, 0, 0) m/s; the centre rising at
        // 0.035 m/s puts −0.035 m/s on z.
        let w = Vector3::new(0.0, 10.0, 0.0);
        let v = contact_point_rate(&w, &Vector3::z(), 0.022, 0.0);
        assert!((v - Vector3::new(-0.22, 0.0, 0.0)).norm() < 1e-12, "{v}");
        let v = contact_point_rate(&w, &Vector3::z(), 0.022, 0.035);
        assert!((v - Vector3::new(-0.22, 0.0, -0.035)).norm() < 1e-12, "{v}");
        // On the 8° plane the rise is along its normal: (0.035·sin 8°, 0, −0.035·cos 8°).
        let n = plane_normal(8f64.to_radians().tan(), 0.0);
        let v = contact_point_rate(&Vector3::zeros(), &n, 0.022, 0.035);
        assert!((v - Vector3::new(0.004871, 0.0, -0.034659)).norm() < 1e-6, "{v}");
    }
}
