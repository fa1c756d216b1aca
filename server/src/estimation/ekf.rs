//! The error-state extended Kalman filter of paper V "State Estimation": nominal state base position
//! p and velocity v (world), orientation q (base → world), accelerometer and gyro biases; a 15-D
//! error state δx = (δp, δv, δθ, δb_a, δb_g) with R_true = R·Exp(δθ). IMU samples propagate the
//! nominal state and the covariance; 3-D measurements (the legs' zero-velocity pseudo-measurement,
//! the IMU's orientation) correct it, each reporting its normalised innovation squared (NIS).

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};

use super::config::ImuNoise;

/// Gravity, world frame, m/s².
pub const GRAVITY_W: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// Error-state dimension.
pub const N: usize = 15;
/// Error-state covariance.
pub type Cov = SMatrix<f64, N, N>;
/// A 3-D measurement's Jacobian with respect to the error state.
pub type Jac3 = SMatrix<f64, 3, N>;

/// Offsets of the error-state blocks.
pub const P: usize = 0;
pub const V: usize = 3;
pub const TH: usize = 6;
pub const BA: usize = 9;
pub const BG: usize = 12;

/// Skew-symmetric matrix: `skew(a) * b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The filter.
#[derive(Debug, Clone)]
pub struct ErrorStateEkf {
    /// Base position, world, m.
    pub p: Vector3<f64>,
    /// Base velocity, world, m/s.
    pub v: Vector3<f64>,
    /// Base orientation, base → world.
    pub q: UnitQuaternion<f64>,
    /// Accelerometer bias, base frame, m/s².
    pub ba: Vector3<f64>,
    /// Gyro bias, base frame, rad/s.
    pub bg: Vector3<f64>,
    /// Error-state covariance.
    pub cov: Cov,
    noise: ImuNoise,
}

/// What a measurement update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update {
    /// Normalised innovation squared νᵀS⁻¹ν (χ²₃ when the filter is consistent).
    pub nis: f64,
    /// False when the innovation was gated out (or S singular) and nothing changed.
    pub applied: bool,
}

impl ErrorStateEkf {
    /// A filter at rest at `p`, oriented `q`, zero biases, with standard deviations `sd` per block
    /// (position, velocity, attitude, accelerometer bias, gyro bias).
    pub fn new(p: Vector3<f64>, q: UnitQuaternion<f64>, sd: [f64; 5], noise: ImuNoise) -> Self {
        let mut cov = Cov::zeros();
        for (block, s) in [P, V, TH, BA, BG].into_iter().zip(sd) {
            for i in 0..3 {
                cov[(block + i, block + i)] = s * s;
            }
        }
        Self { p, v: Vector3::zeros(), q, ba: Vector3::zeros(), bg: Vector3::zeros(), cov, noise }
    }

    /// Base → world rotation matrix.
    pub fn rotation(&self) -> Matrix3<f64> {
        self.q.to_rotation_matrix().into_inner()
    }

    /// Bias-corrected angular velocity, base frame, for a gyro sample.
    pub fn omega_b(&self, gyro_b: &Vector3<f64>) -> Vector3<f64> {
        gyro_b - self.bg
    }

    /// One IMU sample over `dt`: the specific force `acc_b` and rate `gyro_b` (base frame, the
    /// accelerometer at `noise.lever_arm_b`).
    pub fn propagate(&mut self, acc_b: &Vector3<f64>, gyro_b: &Vector3<f64>, dt: f64) {
        let w = self.omega_b(gyro_b);
        let r_arm = Vector3::from(self.noise.lever_arm_b);
        let f_b = acc_b - self.ba - w.cross(&w.cross(&r_arm));
        let r = self.rotation();
        let a_w = r * f_b + GRAVITY_W;
        self.p += self.v * dt + 0.5 * a_w * dt * dt;
        self.v += a_w * dt;
        self.q *= UnitQuaternion::from_scaled_axis(w * dt);
        // Φ = I + F·dt with the error-state dynamics δṗ = δv, δv̇ = −R[f]×δθ − Rδb_a,
        // δθ̇ = −[ω]×δθ − δb_g.
        let mut phi = Cov::identity();
        phi.fixed_view_mut::<3, 3>(P, V).copy_from(&(Matrix3::identity() * dt));
        phi.fixed_view_mut::<3, 3>(V, TH).copy_from(&(-r * skew(&f_b) * dt));
        phi.fixed_view_mut::<3, 3>(V, BA).copy_from(&(-r * dt));
        phi.fixed_view_mut::<3, 3>(TH, TH).copy_from(&(Matrix3::identity() - skew(&w) * dt));
        phi.fixed_view_mut::<3, 3>(TH, BG).copy_from(&(-Matrix3::identity() * dt));
        let mut cov = phi * self.cov * phi.transpose();
        let n = &self.noise;
        let q_blocks = [(V, (n.acc_noise * dt).powi(2)), (TH, (n.gyro_noise * dt).powi(2)), (BA, n.acc_bias_walk.powi(2) * dt), (BG, n.gyro_bias_walk.powi(2) * dt)];
        for (block, var) in q_blocks {
            for i in 0..3 {
                cov[(block + i, block + i)] += var;
            }
        }
        self.cov = cov;
    }

    /// A 3-D measurement with residual `y − h(x)` = `residual`, Jacobian `h` and noise `r`; gated
    /// at `nis_gate` (∞: never).
    pub fn update(&mut self, residual: &Vector3<f64>, h: &Jac3, r: &Matrix3<f64>, nis_gate: f64) -> Update {
        let pht = self.cov * h.transpose();
        let s = h * pht + r;
        let Some(s_inv) = s.try_inverse() else { return Update { nis: f64::NAN, applied: false } };
        let nis = (residual.transpose() * s_inv * residual)[(0, 0)];
        if nis.is_nan() || nis > nis_gate {
            return Update { nis, applied: false };
        }
        let k = pht * s_inv;
        let dx: SVector<f64, N> = k * residual;
        let cov = self.cov - k * s * k.transpose();
        self.cov = 0.5 * (cov + cov.transpose());
        self.inject(&dx);
        Update { nis, applied: true }
    }

    /// Adds an error-state correction to the nominal state.
    fn inject(&mut self, dx: &SVector<f64, N>) {
        self.p += dx.fixed_rows::<3>(P);
        self.v += dx.fixed_rows::<3>(V);
        self.q *= UnitQuaternion::from_scaled_axis(dx.fixed_rows::<3>(TH).into_owned());
        self.ba += dx.fixed_rows::<3>(BA);
        self.bg += dx.fixed_rows::<3>(BG);
    }

    /// The leg-odometry pseudo-measurement of a stance foot (paper V): h(x) = v + R·v_rel with
    /// v_rel = J·q̇ + ω × p_foot (base frame), y = 0, so ν = −h(x). `extra_w` is a known world
    /// velocity added to h (the contact point's motion relative to the foot centre: rolling, the
    /// compression relaxing). Noise σ per axis, m/s.
    pub fn update_leg_velocity(&mut self, p_foot_b: &Vector3<f64>, v_foot_rel_b: &Vector3<f64>, gyro_b: &Vector3<f64>, extra_w: &Vector3<f64>, sigma: f64, nis_gate: f64) -> Update {
        let r = self.rotation();
        let w = self.omega_b(gyro_b);
        let v_rel = v_foot_rel_b + w.cross(p_foot_b);
        let h_x = self.v + r * v_rel + extra_w;
        let mut h = Jac3::zeros();
        h.fixed_view_mut::<3, 3>(0, V).copy_from(&Matrix3::identity());
        h.fixed_view_mut::<3, 3>(0, TH).copy_from(&(-r * skew(&v_rel)));
        // ω = gyro − b_g: ∂(R (ω × p))/∂b_g = R [p]×.
        h.fixed_view_mut::<3, 3>(0, BG).copy_from(&(r * skew(p_foot_b)));
        self.update(&(-h_x), &h, &(Matrix3::identity() * sigma * sigma), nis_gate)
    }

    /// The IMU's orientation `q_meas` (base → world) as an attitude measurement: the residual is
    /// Log(R̂ᵀ R_meas), noise σ rad.
    pub fn update_attitude(&mut self, q_meas: &UnitQuaternion<f64>, sigma: f64) -> Update {
        let residual = (self.q.inverse() * q_meas).scaled_axis();
        let mut h = Jac3::zeros();
        h.fixed_view_mut::<3, 3>(0, TH).copy_from(&Matrix3::identity());
        self.update(&residual, &h, &(Matrix3::identity() * sigma * sigma), f64::INFINITY)
    }

    /// The gravity direction of the IMU's orientation only (roll and pitch; yaw unobserved):
    /// y = R_measᵀ e_z, h(x) = R̂ᵀ e_z, ∂h/∂δθ = [R̂ᵀ e_z]×.
    pub fn update_tilt(&mut self, q_meas: &UnitQuaternion<f64>, sigma: f64) -> Update {
        let up_meas = q_meas.inverse() * Vector3::z();
        let up = self.q.inverse() * Vector3::z();
        let mut h = Jac3::zeros();
        h.fixed_view_mut::<3, 3>(0, TH).copy_from(&skew(&up));
        self.update(&(up_meas - up), &h, &(Matrix3::identity() * sigma * sigma), f64::INFINITY)
    }

    /// Standard deviation of the velocity error, m/s (the largest axis).
    pub fn velocity_std(&self) -> f64 {
        (0..3).map(|i| self.cov[(V + i, V + i)]).fold(0.0, f64::max).sqrt()
    }

    /// True when every number of the state and covariance is finite.
    pub fn is_finite(&self) -> bool {
        self.p.iter().chain(self.v.iter()).chain(self.ba.iter()).chain(self.bg.iter()).all(|x| x.is_finite())
            && self.q.coords.iter().all(|x| x.is_finite())
            && self.cov.iter().all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise() -> ImuNoise {
        ImuNoise { lever_arm_b: [0.0; 3], ..ImuNoise::default() }
    }

    #[test]
    fn propagation_matches_constant_acceleration_by_hand() {
        // Level base, yawed 90°: a specific force of (1, 0, 9.81) in the base is 1 m/s² along world
        // +y. After 2 s from rest: v = (0, 2, 0), p = ½·1·2² = 2 m along y.
        let q = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let mut f = ErrorStateEkf::new(Vector3::new(1.0, 0.0, 0.3), q, [0.01; 5], noise());
        let dt = 0.005;
        for _ in 0..400 {
            f.propagate(&Vector3::new(1.0, 0.0, 9.81), &Vector3::zeros(), dt);
        }
        assert!((f.v - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-9, "{}", f.v);
        assert!((f.p - Vector3::new(1.0, 2.0, 0.3)).norm() < 1e-9, "{}", f.p);
        // The velocity variance grows by (σ_a dt)² per step: 400 · (0.3 · 0.005)² on top of 0.01².
        let expected = 0.01f64.powi(2) + 400.0 * (0.3f64 * dt).powi(2);
        assert!(f.cov[(V + 2, V + 2)] > expected, "attitude and bias uncertainty add to it");
        // A constant rate turns the base: 0.5 rad/s about z for 2 s is 1 rad more yaw.
        let mut g = ErrorStateEkf::new(Vector3::zeros(), UnitQuaternion::identity(), [0.01; 5], noise());
        for _ in 0..400 {
            g.propagate(&Vector3::new(0.0, 0.0, 9.81), &Vector3::new(0.0, 0.0, 0.5), dt);
        }
        assert!((g.q.euler_angles().2 - 1.0).abs() < 1e-9);
        assert!(g.v.norm() < 1e-9);
    }

    #[test]
    fn zero_velocity_updates_pull_a_wrong_velocity_to_zero_and_shrink_its_covariance() {
        let mut f = ErrorStateEkf::new(Vector3::zeros(), UnitQuaternion::identity(), [0.01, 0.5, 0.01, 0.05, 0.005], noise());
        f.v = Vector3::new(0.4, -0.3, 0.1);
        let p_foot = Vector3::new(0.19, -0.14, -0.3);
        let before = f.velocity_std();
        let mut nis_first = None;
        for _ in 0..200 {
            f.propagate(&Vector3::new(0.0, 0.0, 9.81), &Vector3::zeros(), 0.005);
            let u = f.update_leg_velocity(&p_foot, &Vector3::zeros(), &Vector3::zeros(), &Vector3::zeros(), 0.05, f64::INFINITY);
            assert!(u.applied);
            nis_first.get_or_insert(u.nis);
        }
        assert!(f.v.norm() < 0.01, "{}", f.v);
        assert!(f.velocity_std() < 0.1 * before);
        assert!(nis_first.unwrap() > 1.0, "a 0.5 m/s error is a large innovation");
        assert!(f.is_finite());
    }

    #[test]
    fn the_attitude_update_pulls_the_orientation_to_the_measured_one() {
        let mut f = ErrorStateEkf::new(Vector3::zeros(), UnitQuaternion::identity(), [0.01, 0.01, 0.1, 0.05, 0.005], noise());
        let truth = UnitQuaternion::from_euler_angles(0.05, -0.03, 0.2);
        for _ in 0..50 {
            f.update_attitude(&truth, 0.01);
        }
        assert!(f.q.angle_to(&truth) < 1e-3);
        let mut g = ErrorStateEkf::new(Vector3::zeros(), UnitQuaternion::identity(), [0.01, 0.01, 0.1, 0.05, 0.005], noise());
        for _ in 0..50 {
            g.update_tilt(&truth, 0.01);
        }
        let (r, p, y) = g.q.euler_angles();
        assert!((r - 0.05).abs() < 2e-3 && (p + 0.03).abs() < 2e-3, "{r} {p}");
        assert!(y.abs() < 0.02, "tilt alone leaves yaw (nearly) alone: {y}");
    }
}
