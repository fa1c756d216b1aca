//! The frame operations Algorithm 1 (paper III-C) is written in, under the paper's names:
//! `quat(ψ, z)`, `ComposeTransform`, `QuatApplyInverse`, `YawFromQuat`, and the wrap of an angle
//! into [−π, π). A pose (p, q) maps a point x of its child frame to p + q·x in its parent frame.

use std::f64::consts::{PI, TAU};

use nalgebra::{UnitQuaternion, UnitVector3, Vector3};

/// `quat(ψ, axis)`: rotation by `angle_rad` about `axis`.
pub fn quat_about_axis(angle_rad: f64, axis: &UnitVector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(axis, angle_rad)
}

/// `ComposeTransform`: the pose of frame 2 in frame 0 from frame 1 in 0 and frame 2 in 1,
/// (p₀₂, q₀₂) = (p₀₁ + q₀₁·p₁₂, q₀₁·q₁₂) (Isaac Lab's `combine_frame_transforms`).
pub fn compose_transform(
    p01: &Vector3<f64>,
    q01: &UnitQuaternion<f64>,
    p12: &Vector3<f64>,
    q12: &UnitQuaternion<f64>,
) -> (Vector3<f64>, UnitQuaternion<f64>) {
    (p01 + q01 * p12, q01 * q12)
}

/// The inverse pose: frame 0 seen from frame 1, (−q⁻¹·p, q⁻¹).
pub fn invert_transform(p: &Vector3<f64>, q: &UnitQuaternion<f64>) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let q_inv = q.inverse();
    (-(q_inv * p), q_inv)
}

/// `QuatApplyInverse`: rotates `v` by q⁻¹ (a world vector into the frame whose orientation is q).
pub fn quat_apply_inverse(q: &UnitQuaternion<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    q.inverse_transform_vector(v)
}

/// `YawFromQuat`: heading of the frame's x axis about world z (ZYX Euler yaw), rad in (−π, π].
pub fn yaw_from_quat(q: &UnitQuaternion<f64>) -> f64 {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

/// (a + π) mod 2π − π with a floored modulo: the angle wrapped into [−π, π) (π maps to −π).
pub fn wrap_to_pi(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    // rem_euclid may round a tiny negative input up to 2π; keep the half-open interval.
    if w >= PI { w - TAU } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn wrap_is_half_open_at_minus_pi() {
        assert_eq!(wrap_to_pi(PI), -PI);
        assert_eq!(wrap_to_pi(-PI), -PI);
        assert!((wrap_to_pi(3.0 * FRAC_PI_2) + FRAC_PI_2).abs() < 1e-12);
        assert!((wrap_to_pi(-3.0 * FRAC_PI_2) - FRAC_PI_2).abs() < 1e-12);
        assert!((wrap_to_pi(0.25 + 4.0 * TAU) - 0.25).abs() < 1e-9);
        assert_eq!(wrap_to_pi(0.0), 0.0);
        let w = wrap_to_pi(-1e-17);
        assert!((-PI..PI).contains(&w), "{w}");
    }

    #[test]
    fn yaw_of_axis_rotations() {
        let z = Vector3::z_axis();
        assert!((yaw_from_quat(&quat_about_axis(0.7, &z)) - 0.7).abs() < 1e-12);
        assert!((yaw_from_quat(&quat_about_axis(-2.5, &z)) + 2.5).abs() < 1e-12);
        // Pitch and roll leave the yaw alone.
        let q = quat_about_axis(1.0, &z) * UnitQuaternion::from_euler_angles(0.1, -0.2, 0.0);
        assert!((yaw_from_quat(&q) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn compose_and_invert_by_hand() {
        // Frame 1 at (1, 2, 0) turned 90°; a point 1 m along its x is at (1, 3, 0).
        let q01 = quat_about_axis(FRAC_PI_2, &Vector3::z_axis());
        let (p02, q02) = compose_transform(&Vector3::new(1.0, 2.0, 0.0), &q01, &Vector3::x(), &UnitQuaternion::identity());
        assert!((p02 - Vector3::new(1.0, 3.0, 0.0)).norm() < 1e-12);
        assert!(q02.angle_to(&q01) < 1e-12);
        let (pi, qi) = invert_transform(&Vector3::new(1.0, 2.0, 0.0), &q01);
        let (p_id, q_id) = compose_transform(&Vector3::new(1.0, 2.0, 0.0), &q01, &pi, &qi);
        assert!(p_id.norm() < 1e-12 && q_id.angle() < 1e-12);
        assert!((quat_apply_inverse(&q01, &Vector3::y()) - Vector3::x()).norm() < 1e-12);
    }
}
