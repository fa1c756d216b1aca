//! Forward kinematics of the Go2's four legs (paper V: the leg's kinematic chain behind the
//! leg-odometry measurement), from assets/go2/go2.xml: hip joint (about x) at (±0.1934, ±0.0465, 0)
//! in the base, thigh joint (about y) 0.0955 m outward of it, knee (about y) 0.213 m below the thigh
//! joint, foot centre at (−0.002, 0, −0.213) in the calf. The foot position, its Jacobian, the foot
//! velocity relative to the base and the calf's angular velocity (for the rolling foot sphere).

use nalgebra::{Matrix3, Vector3};

use crate::go2::{NUM_FEET, NUM_JOINTS};

/// Hip joint offsets from the base centre, m (x forward, y left): |x|, |y|.
pub const HIP_X_M: f64 = 0.1934;
pub const HIP_Y_M: f64 = 0.0465;
/// Thigh joint outward of the hip joint, m.
pub const THIGH_OFFSET_M: f64 = 0.0955;
/// Thigh length, m.
pub const THIGH_M: f64 = 0.213;
/// Foot centre in the calf frame, m.
pub const FOOT_CALF: [f64; 3] = [-0.002, 0.0, -0.213];
/// Foot sphere radius, m.
pub const FOOT_RADIUS_M: f64 = 0.022;

/// (x sign, y sign) of each leg in SDK order FR, FL, RR, RL.
const SIDES: [(f64, f64); NUM_FEET] = [(1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)];

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// One leg's kinematics at its joint angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegKinematics {
    /// Foot centre in the base frame, m.
    pub p_foot_b: Vector3<f64>,
    /// ∂p_foot_b / ∂(hip, thigh, calf).
    pub jacobian: Matrix3<f64>,
    /// Calf axis (the thigh and knee joints' y axis after the hip's rotation), base frame.
    pub knee_axis_b: Vector3<f64>,
}

impl LegKinematics {
    /// Foot velocity relative to the base, base frame, for joint rates `dq` (hip, thigh, calf).
    pub fn foot_velocity_b(&self, dq: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian * dq
    }

    /// The calf's angular velocity relative to the base, base frame.
    pub fn calf_rate_b(&self, dq: &Vector3<f64>) -> Vector3<f64> {
        Vector3::x() * dq.x + self.knee_axis_b * (dq.y + dq.z)
    }
}

/// Kinematics of leg `leg` (SDK order) at angles `q` (hip, thigh, calf), rad.
pub fn leg(leg: usize, q: [f64; 3]) -> LegKinematics {
    let (sx, sy) = SIDES[leg];
    let hip = Vector3::new(sx * HIP_X_M, sy * HIP_Y_M, 0.0);
    let thigh_off = Vector3::new(0.0, sy * THIGH_OFFSET_M, 0.0);
    let (r0, r1, r2) = (rx(q[0]), ry(q[1]), ry(q[2]));
    let foot_c = Vector3::from(FOOT_CALF);
    let a = r2 * foot_c;
    let b = Vector3::new(0.0, 0.0, -THIGH_M) + a;
    let c = thigh_off + r1 * b;
    let p_foot_b = hip + r0 * c;
    let (ex, ey) = (Vector3::x(), Vector3::y());
    let jacobian = Matrix3::from_columns(&[r0 * ex.cross(&c), r0 * r1 * ey.cross(&b), r0 * r1 * ey.cross(&a)]);
    LegKinematics { p_foot_b, jacobian, knee_axis_b: r0 * ey }
}

/// Kinematics of the four legs for a 12-vector of joint angles in SDK order.
pub fn legs(q: &[f64; NUM_JOINTS]) -> [LegKinematics; NUM_FEET] {
    std::array::from_fn(|l| leg(l, [q[3 * l], q[3 * l + 1], q[3 * l + 2]]))
}

/// Leg `l`'s three joint rates out of a 12-vector in SDK order.
pub fn leg_rates(dq: &[f64; NUM_JOINTS], l: usize) -> Vector3<f64> {
    Vector3::new(dq[3 * l], dq[3 * l + 1], dq[3 * l + 2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{World, WorldSpec};

    #[test]
    fn the_front_right_leg_matches_the_reach_module_and_the_jacobian_its_finite_differences() {
        for q in [[0.0, 0.8, -1.5], [-0.3, 1.2, -2.0], [0.5, -0.2, -1.0]] {
            let k = leg(0, q);
            let r = crate::go2::reach::fr_foot_b(q[0], q[1], q[2]);
            assert!((k.p_foot_b - r).norm() < 1e-12, "{q:?}");
            for j in 0..3 {
                let mut qh = q;
                qh[j] += 1e-7;
                let fd = (leg(0, qh).p_foot_b - k.p_foot_b) / 1e-7;
                assert!((fd - k.jacobian.column(j)).norm() < 1e-5, "{q:?} column {j}");
            }
        }
        // Hand-checked: all joints at zero, the foot hangs 0.426 m below the thigh joint, 2 mm back.
        let k = leg(0, [0.0; 3]);
        assert!((k.p_foot_b - Vector3::new(0.1934 - 0.002, -0.0465 - 0.0955, -0.426)).norm() < 1e-12);
        let k = leg(3, [0.0; 3]);
        assert!((k.p_foot_b - Vector3::new(-0.1934 - 0.002, 0.0465 + 0.0955, -0.426)).norm() < 1e-12);
    }

    #[test]
    fn every_foot_matches_mujoco_in_a_tilted_world() {
        let mut spec = WorldSpec::flat();
        spec.slope_rad = 8f64.to_radians();
        spec.robot_yaw = 0.7;
        let mut world = World::new(spec).unwrap();
        let q: [f64; NUM_JOINTS] = std::array::from_fn(|j| crate::go2::STAND_POS[j] + 0.15 * ((j as f64) * 1.3).sin());
        world.reset_to(&[0.3, -0.2, 0.6], 0.7, &q);
        // A rolled and pitched base, so the test covers the base rotation too.
        let tilt = nalgebra::UnitQuaternion::from_euler_angles(0.2, -0.15, 0.7);
        let ids = world.ids().clone();
        let data = world.data_mut();
        data.qpos_mut()[ids.base_qpos + 3..ids.base_qpos + 7].copy_from_slice(&[tilt.w, tilt.i, tilt.j, tilt.k]);
        data.forward();
        let t = world.truth();
        let (p, r) = (Vector3::from(t.p_base_w), world.base_rotation());
        for (l, k) in legs(&t.q).iter().enumerate() {
            let p_w = p + r * k.p_foot_b;
            let d = (p_w - Vector3::from(t.p_feet_w[l])).norm();
            assert!(d < 1e-9, "leg {l}: {d} m off MuJoCo's foot");
        }
    }
}
