//! The Go2 joint motor: the PD law of `LowCmd` (go2-facts.md §4.1) evaluated at 200 Hz, clipped to
//! a DC-motor torque–speed envelope (peak torque at stall, falling linearly to zero at the no-load
//! speed), so neither the effort nor the velocity limit of the real motors is exceeded by command.

use crate::go2::{NUM_JOINTS, TORQUE_LIMIT, VELOCITY_LIMIT};
use crate::robot::LowCmd;

/// Torque of one motor for PD targets, before limits: `τ_ff + kp (q* − q) + kd (dq* − dq)`.
pub fn pd_torque(q_target: f64, dq_target: f64, kp: f64, kd: f64, tau_ff: f64, q: f64, dq: f64) -> f64 {
    tau_ff + kp * (q_target - q) + kd * (dq_target - dq)
}

/// Clips `tau` to the envelope `[−τ_max (1 + dq/v_max), τ_max (1 − dq/v_max)] ∩ [−τ_max, τ_max]`:
/// at the no-load speed a motor can no longer push further in the direction it turns.
pub fn envelope_clip(tau: f64, dq: f64, tau_max: f64, v_max: f64) -> f64 {
    let upper = (tau_max * (1.0 - dq / v_max)).clamp(-tau_max, tau_max);
    let lower = (-tau_max * (1.0 + dq / v_max)).clamp(-tau_max, tau_max);
    if tau.is_nan() {
        return 0.0;
    }
    tau.clamp(lower.min(upper), upper.max(lower))
}

/// Motor torques (SDK order) for a command and measured joint state.
pub fn motor_torques(cmd: &LowCmd, q: &[f64; NUM_JOINTS], dq: &[f64; NUM_JOINTS]) -> [f64; NUM_JOINTS] {
    std::array::from_fn(|j| {
        if !cmd.enabled[j] {
            return 0.0;
        }
        let tau = pd_torque(cmd.q[j], cmd.dq[j], cmd.kp[j], cmd.kd[j], cmd.tau[j], q[j], dq[j]);
        envelope_clip(tau, dq[j], TORQUE_LIMIT[j], VELOCITY_LIMIT[j])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pd_law_by_hand() {
        // 25 * (1.0 - 0.8) + 0.5 * (0 - 2) + 1 = 5 - 1 + 1 = 5
        assert!((pd_torque(1.0, 0.0, 25.0, 0.5, 1.0, 0.8, 2.0) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn envelope_limits_effort_and_speed() {
        // At rest: plain saturation.
        assert_eq!(envelope_clip(100.0, 0.0, 23.7, 30.1), 23.7);
        assert_eq!(envelope_clip(-100.0, 0.0, 23.7, 30.1), -23.7);
        // At half the no-load speed, forward torque is halved, braking torque is full.
        assert!((envelope_clip(100.0, 15.05, 23.7, 30.1) - 11.85).abs() < 1e-9);
        assert_eq!(envelope_clip(-100.0, 15.05, 23.7, 30.1), -23.7);
        // Beyond the no-load speed no torque pushes further.
        assert!(envelope_clip(10.0, 40.0, 23.7, 30.1) <= 0.0);
        assert_eq!(envelope_clip(f64::NAN, 0.0, 23.7, 30.1), 0.0);
    }

    #[test]
    fn disabled_motors_give_no_torque() {
        let cmd = LowCmd::off();
        assert_eq!(motor_torques(&cmd, &[0.3; 12], &[1.0; 12]), [0.0; 12]);
    }
}
