//! Reward terms, one named function each (paper III-A, eq. R^l and R^p; Isaac Lab mdp/rewards.py
//! names). Each takes only what it needs and returns the unweighted term; the sign and size live in
//! the weight (`assets/train/*.toml`), and the env multiplies the weighted sum by the policy dt.

/// Locomotion R_t^l, linear part: `exp(−‖v_xy − v*_xy‖² / σ²)`. 1 for perfect tracking.
pub fn track_lin_vel_xy_exp(v_base_b: &[f64; 3], cmd: &[f64; 3], sigma: f64) -> f64 {
    let e = (v_base_b[0] - cmd[0]).powi(2) + (v_base_b[1] - cmd[1]).powi(2);
    (-e / (sigma * sigma)).exp()
}

/// Locomotion R_t^l, yaw part: `exp(−(ω_z − ω*_z)² / σ²)`.
pub fn track_ang_vel_z_exp(w_base_b: &[f64; 3], cmd: &[f64; 3], sigma: f64) -> f64 {
    (-(w_base_b[2] - cmd[2]).powi(2) / (sigma * sigma)).exp()
}

/// Locomotion R_f^l: `Σ_i (s_i − t_h) · first_contact_i` when `‖v*_xy‖ ≥ 0.1`, else 0. `air_time` is
/// each foot's time in the air that ended with this step's touchdown.
pub fn feet_air_time(air_time: &[f64; 4], first_contact: &[bool; 4], cmd: &[f64; 3], threshold: f64) -> f64 {
    if (cmd[0] * cmd[0] + cmd[1] * cmd[1]).sqrt() < 0.1 {
        return 0.0;
    }
    air_time.iter().zip(first_contact).filter(|(_, c)| **c).map(|(s, _)| s - threshold).sum()
}

/// Penalty on vertical base velocity: `v_z²`.
pub fn lin_vel_z_l2(v_base_b: &[f64; 3]) -> f64 {
    v_base_b[2] * v_base_b[2]
}

/// Penalty on roll/pitch rates: `ω_x² + ω_y²`.
pub fn ang_vel_xy_l2(w_base_b: &[f64; 3]) -> f64 {
    w_base_b[0] * w_base_b[0] + w_base_b[1] * w_base_b[1]
}

/// Penalty on base linear velocity (pedipulation R_p^p): `‖v‖²`.
pub fn lin_vel_l2(v_base_b: &[f64; 3]) -> f64 {
    v_base_b.iter().map(|v| v * v).sum()
}

/// Penalty on base angular velocity (pedipulation R_p^p): `‖ω‖²`.
pub fn ang_vel_l2(w_base_b: &[f64; 3]) -> f64 {
    w_base_b.iter().map(|v| v * v).sum()
}

/// Penalty on joint torques: `‖τ‖²`.
pub fn dof_torques_l2(tau: &[f64; 12]) -> f64 {
    tau.iter().map(|t| t * t).sum()
}

/// Penalty on joint accelerations: `‖(dq − dq_prev) / dt‖²`.
pub fn dof_acc_l2(dq: &[f64; 12], dq_prev: &[f64; 12], dt: f64) -> f64 {
    dq.iter().zip(dq_prev).map(|(a, b)| ((a - b) / dt).powi(2)).sum()
}

/// Penalty on action changes: `‖a_t − a_{t−1}‖²`.
pub fn action_rate_l2(action: &[f32; 12], last_action: &[f32; 12]) -> f64 {
    action.iter().zip(last_action).map(|(a, b)| ((a - b) as f64).powi(2)).sum()
}

/// Penalty on a tilted base: `g_x² + g_y²` of the projected gravity.
pub fn flat_orientation_l2(g_proj_b: &[f64; 3]) -> f64 {
    g_proj_b[0] * g_proj_b[0] + g_proj_b[1] * g_proj_b[1]
}

/// Penalty on the base height over the terrain away from a target: `(h − h*)²` (Isaac Lab
/// `mdp.base_height_l2`).
pub fn base_height_l2(height_m: f64, target_m: f64) -> f64 {
    (height_m - target_m).powi(2)
}

/// Penalty on the base's horizontal drift from where it stood when the current foot command began:
/// `‖p_xy − p_xy,anchor‖²`, m² (not in R^p). The base-frame command alone lets a policy that slides
/// its foot forward on the ground back the whole body away instead, so the foot never reaches an
/// object the base was placed in front of.
pub fn base_drift_l2(p_base_w: &[f64; 3], anchor_xy_w: &[f64; 2]) -> f64 {
    (p_base_w[0] - anchor_xy_w[0]).powi(2) + (p_base_w[1] - anchor_xy_w[1]).powi(2)
}

/// Penalty on the base's turn from its heading when the current foot command began:
/// `wrap(ψ − ψ_anchor)²`, rad² (not in R^p). In the missions the push point is held in the world;
/// a base that turns during the push swings it toward the body, where the command box clamps it,
/// and the foot passes beside the rock.
pub fn base_turn_l2(yaw: f64, anchor_yaw: f64) -> f64 {
    crate::sim::scenario::wrap_angle(yaw - anchor_yaw).powi(2)
}

/// Penalty on feet that slide while they stand on the ground (Isaac Lab `mdp.feet_slide`):
/// `Σ_i ‖v_xy,i‖ · c_i`, m/s, with `c_i` whether foot i bears on the terrain (not in R^p). A
/// front-right foot slid forward along the ground instead of lifted backs the whole base away from
/// the rock by its friction.
pub fn feet_slide(v_feet_xy_w: &[[f64; 2]; 4], on_ground: &[bool; 4]) -> f64 {
    v_feet_xy_w.iter().zip(on_ground).filter(|(_, c)| **c).map(|(v, _)| (v[0] * v[0] + v[1] * v[1]).sqrt()).sum()
}

/// Penalty on the foot's height error alone: `|z_foot − z_cmd|`, m, in the command frame (not in
/// R^p). R_ee's kernel of the 3-D distance barely rewards lifting while the horizontal error is
/// several centimetres; this term pays for the height on its own.
pub fn foot_height_l1(foot_z_m: f64, cmd_z_m: f64) -> f64 {
    (foot_z_m - cmd_z_m).abs()
}

/// Penalty on the front-right foot bearing on the terrain while it is farther than `delta_m` from
/// its target: 1 or 0 (not in R^p). R^p pays for a foot near its target however it got there, so a
/// foot slid along the ground to its target scores as one lifted there; this term makes walking the
/// foot there cost. Resting on the ground at a ground-level target (within `delta_m`, R_b's radius)
/// is not penalised.
pub fn foot_grounded(on_ground: bool, d_m: f64, delta_m: f64) -> f64 {
    f64::from(u8::from(on_ground && d_m > delta_m))
}

/// Reward for pushing the rock away from the foot: the horizontal force the front-right leg exerts on
/// the rock along the direction from the foot to the rock's centre, clipped to `[0, cap_n]` and
/// divided by `cap_n` (not in R^p). `f_rock_on_leg_w` is the force the rock exerts on the leg (the
/// leg pushes with its opposite). R^p pays for being near a target behind the rock's face, not for
/// pressing on the face; this term pays for the press.
pub fn rock_push(f_rock_on_leg_w: &[f64; 3], p_foot_w: &[f64; 3], p_rock_w: &[f64; 3], cap_n: f64) -> f64 {
    let (ux, uy) = (p_rock_w[0] - p_foot_w[0], p_rock_w[1] - p_foot_w[1]);
    let n = (ux * ux + uy * uy).sqrt();
    if n < 1e-9 || cap_n <= 0.0 {
        return 0.0;
    }
    let along = -(f_rock_on_leg_w[0] * ux + f_rock_on_leg_w[1] * uy) / n;
    along.clamp(0.0, cap_n) / cap_n
}

/// Reward for paper V's touch: 1 when the largest force between the front-right leg and the rock
/// over the policy step's physics steps (5 ms, as the missions measure it) reaches `threshold_n`
/// (25 N), else 0 (not in R^p). A steady push cannot exceed the rock's slide force (μ m g), only a
/// blow can: this pays for what paper V counts, the missions' touch metric, where `rock_push` pays
/// for the steady push.
pub fn rock_touch(peak_n: f64, threshold_n: f64) -> f64 {
    f64::from(u8::from(peak_n.is_finite() && peak_n >= threshold_n))
}

/// Penalty on joints outside the soft zone of the robot's joint-limit monitor: the sum over joints of
/// how far each lies below `min + margin` or above `max − margin`, rad (Isaac Lab
/// `mdp.joint_pos_limits` with go2_rl_ws' limits and soft margin).
pub fn joint_pos_limits(q: &[f64; 12], min: &[f64; 12], max: &[f64; 12], margin: f64) -> f64 {
    (0..12).map(|j| (min[j] + margin - q[j]).max(0.0) + (q[j] - (max[j] - margin)).max(0.0)).sum()
}

/// 1 on the step that ends the episode by a failure (fall, base contact), else 0 (Isaac Lab
/// `mdp.is_terminated`); with a negative weight, falling early stops paying while the penalties
/// of a young policy outweigh its tracking reward.
pub fn is_terminated(terminated: bool) -> f64 {
    f64::from(u8::from(terminated))
}

/// Pedipulation R_ee^p: `1 / (1 + d) + (1 − tanh(d / σ_ee))`, d the foot–target distance. 2 at d = 0.
pub fn foot_tracking(distance: f64, sigma_ee: f64) -> f64 {
    1.0 / (1.0 + distance) + (1.0 - (distance / sigma_ee).tanh())
}

/// Pedipulation R_b^p: 1 when the foot has been within `delta_ee` of the target for at least `t_min`.
pub fn foot_bonus(distance: f64, time_in_range: f64, delta_ee: f64, t_min: f64) -> f64 {
    if distance < delta_ee && time_in_range >= t_min { 1.0 } else { 0.0 }
}

/// The bonus timer t_r of R_b^p: time accumulated inside `delta_ee`, reset to 0 on leaving it.
pub fn time_in_range(prev_s: f64, distance: f64, delta_ee: f64, dt: f64) -> f64 {
    if distance < delta_ee { prev_s + dt } else { 0.0 }
}

/// Navigation R_t^n: `(1 − tanh(‖p‖/σ₁)) + (1 − tanh(‖p‖/σ₂))`, p the goal position in the base frame.
pub fn position_tracking_tanh(goal_xy_b: &[f64; 2], sigma1: f64, sigma2: f64) -> f64 {
    let d = (goal_xy_b[0] * goal_xy_b[0] + goal_xy_b[1] * goal_xy_b[1]).sqrt();
    (1.0 - (d / sigma1).tanh()) + (1.0 - (d / sigma2).tanh())
}

/// Navigation R_w^n: `|ω*_z|` of the commanded yaw rate (a penalty through its weight).
pub fn yaw_command_l1(cmd: &[f64; 3]) -> f64 {
    cmd[2].abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base_turn_is_the_wrapped_heading_change_squared() {
        assert!((base_turn_l2(0.3, 0.1) - 0.04).abs() < 1e-12);
        // Across ±π: from 179° to −179° is a 2° turn, not 358°.
        let d = 2f64.to_radians();
        assert!((base_turn_l2((-179f64).to_radians(), 179f64.to_radians()) - d * d).abs() < 1e-12);
        assert_eq!(base_turn_l2(1.0, 1.0), 0.0);
    }

    #[test]
    fn tracking_terms() {
        assert_eq!(track_lin_vel_xy_exp(&[0.5, 0.1, 9.0], &[0.5, 0.1, 0.0], 0.5), 1.0);
        // error² = 0.25, σ² = 0.25 → e^−1
        assert!((track_lin_vel_xy_exp(&[0.0, 0.0, 0.0], &[0.5, 0.0, 0.0], 0.5) - (-1.0f64).exp()).abs() < 1e-12);
        assert!((track_ang_vel_z_exp(&[0.0, 0.0, 1.0], &[0.0, 0.0, 0.5], 0.5) - (-1.0f64).exp()).abs() < 1e-12);
    }

    #[test]
    fn air_time_only_when_walking_and_on_touchdown() {
        let air = [0.6, 0.3, 0.0, 0.0];
        let contact = [true, true, false, false];
        assert!((feet_air_time(&air, &contact, &[0.5, 0.0, 0.0], 0.5) - (0.1 - 0.2)).abs() < 1e-12);
        assert_eq!(feet_air_time(&air, &contact, &[0.05, 0.05, 1.0], 0.5), 0.0);
    }

    #[test]
    fn penalties_by_hand() {
        assert_eq!(lin_vel_z_l2(&[1.0, 2.0, 3.0]), 9.0);
        assert_eq!(ang_vel_xy_l2(&[1.0, 2.0, 3.0]), 5.0);
        assert_eq!(flat_orientation_l2(&[0.1, 0.2, -0.97]), 0.1 * 0.1 + 0.2 * 0.2);
        // A trunk sagged to 0.17 m against the 0.25 m target: 0.08² = 0.0064.
        assert!((base_height_l2(0.17, 0.25) - 0.0064).abs() < 1e-15);
        assert_eq!(base_height_l2(0.25, 0.25), 0.0);
        // 0.3 m back and 0.4 m aside: 0.09 + 0.16; the height does not count.
        assert!((base_drift_l2(&[0.7, 2.4, 0.3], &[1.0, 2.0]) - 0.25).abs() < 1e-12);
        assert_eq!(base_drift_l2(&[1.0, 2.0, 5.0], &[1.0, 2.0]), 0.0);
        // Thigh limits [−0.35, 2.0], margin 0.10: q = −0.40 lies 0.15 below −0.25; q = 1.95 lies 0.05 above 1.90.
        let (min, max) = ([-0.35; 12], [2.0; 12]);
        let mut q = [0.8; 12];
        assert_eq!(joint_pos_limits(&q, &min, &max, 0.1), 0.0);
        q[1] = -0.40;
        q[4] = 1.95;
        assert!((joint_pos_limits(&q, &min, &max, 0.1) - 0.20).abs() < 1e-12);
        let mut dq = [0.0; 12];
        dq[3] = 0.02;
        assert!((dof_acc_l2(&dq, &[0.0; 12], 0.02) - 1.0).abs() < 1e-12);
        let mut a = [0.0f32; 12];
        a[0] = 0.5;
        assert_eq!(action_rate_l2(&a, &[0.0; 12]), 0.25);
    }

    #[test]
    fn pedipulation_and_navigation_terms() {
        assert!((foot_tracking(0.0, 0.1) - 2.0).abs() < 1e-12);
        assert!(foot_tracking(0.2, 0.1) < foot_tracking(0.05, 0.1));
        assert_eq!(foot_bonus(0.01, 0.5, 0.03, 0.3), 1.0);
        assert_eq!(foot_bonus(0.01, 0.1, 0.03, 0.3), 0.0);
        assert_eq!(foot_bonus(0.05, 1.0, 0.03, 0.3), 0.0);
        // The timer: 15 steps of 0.02 s inside 3 cm pass t_min = 0.3 s; one step outside resets it.
        let mut t = 0.0;
        for _ in 0..15 {
            t = time_in_range(t, 0.02, 0.03, 0.02);
        }
        assert!((t - 0.3).abs() < 1e-12 && foot_bonus(0.02, t, 0.03, 0.3) == 1.0, "{t}");
        assert_eq!(time_in_range(t, 0.031, 0.03, 0.02), 0.0);
        assert!((position_tracking_tanh(&[0.0, 0.0], 2.0, 0.2) - 2.0).abs() < 1e-12);
        assert_eq!(yaw_command_l1(&[0.0, 0.0, -0.4]), 0.4);
    }

    #[test]
    fn feet_slide_counts_only_feet_on_the_ground() {
        // FR slides at (0.3, 0.4) = 0.5 m/s on the ground, FL at 1 m/s in the air, the hind feet stand still.
        let v = [[1.0, 0.0], [0.3, 0.4], [0.0, 0.0], [0.0, 0.0]];
        assert!((feet_slide(&v, &[false, true, true, true]) - 0.5).abs() < 1e-12);
        assert!((feet_slide(&v, &[true, true, true, true]) - 1.5).abs() < 1e-12);
        assert_eq!(feet_slide(&v, &[false; 4]), 0.0);
        assert!((foot_height_l1(0.022, 0.075) - 0.053).abs() < 1e-12 && foot_height_l1(0.1, 0.1) == 0.0);
    }

    #[test]
    fn rock_push_counts_the_horizontal_push_toward_the_rocks_centre() {
        let (foot, rock) = ([0.0, 0.0, 0.05], [0.3, 0.4, 0.08]);
        // The rock pushes back on the leg with 10 N along -u (u = (0.6, 0.8)) and 50 N up: 10 N along.
        assert!((rock_push(&[-6.0, -8.0, 50.0], &foot, &rock, 40.0) - 0.25).abs() < 1e-12);
        // Clipped at the cap; a pull (the leg dragged toward the rock) pays nothing.
        assert_eq!(rock_push(&[-60.0, -80.0, 0.0], &foot, &rock, 40.0), 1.0);
        assert_eq!(rock_push(&[6.0, 8.0, 0.0], &foot, &rock, 40.0), 0.0);
        // Sideways force pays nothing; no force, nothing.
        assert!(rock_push(&[8.0, -6.0, 0.0], &foot, &rock, 40.0).abs() < 1e-12);
        assert_eq!(rock_push(&[0.0; 3], &foot, &rock, 40.0), 0.0);
    }

    #[test]
    fn rock_touch_pays_only_at_or_above_the_threshold() {
        assert_eq!(rock_touch(25.0, 25.0), 1.0);
        assert_eq!(rock_touch(24.99, 25.0), 0.0);
        assert_eq!(rock_touch(80.0, 25.0), 1.0);
        assert_eq!(rock_touch(0.0, 25.0), 0.0);
        assert_eq!(rock_touch(f64::NAN, 25.0), 0.0);
    }

    #[test]
    fn foot_grounded_counts_only_a_grounded_foot_away_from_its_target() {
        assert_eq!(foot_grounded(true, 0.10, 0.04), 1.0);
        assert_eq!(foot_grounded(true, 0.03, 0.04), 0.0);
        assert_eq!(foot_grounded(false, 0.10, 0.04), 0.0);
    }
}
