//! Observation builders, one named function per layout (paper III-A/B, go2-facts.md §1.7, §2.2), in
//! Isaac Lab joint order (all hips FL, FR, RL, RR, then thighs, then calves). No scaling: Isaac Lab
//! and go2_rl_ws feed raw SI values.
//!
//! Locomotion (paper, 49-D): the pedipulation layout with the 7-D pose command replaced by the 3-D
//! velocity command (53 − 7 + 3 = 49), in the same order. The legacy layouts are those of the
//! reference exports in `../shared/reference/onnx/` (45-D `flat_policy_v5`, 49-D-with-contacts
//! `flat_policy_v7` / `rough_policy_v1`).

use crate::go2::{self, NUM_JOINTS};

/// What every proprioceptive layout is made of. Joint arrays are in SDK order here; the builders
/// reorder them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Proprio {
    /// Base linear velocity, base frame, m/s.
    pub v_base_b: [f64; 3],
    /// Base angular velocity, base frame, rad/s.
    pub w_base_b: [f64; 3],
    /// Base height above the terrain, m.
    pub base_height: f64,
    /// Gravity direction in the base frame (unit).
    pub g_proj_b: [f64; 3],
    /// Joint positions, SDK order, rad.
    pub q: [f64; NUM_JOINTS],
    /// Joint velocities, SDK order, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// The policy's previous raw action, Isaac order.
    pub last_action: [f32; NUM_JOINTS],
}

/// Width of the locomotion observation.
pub const LOCOMOTION_DIM: usize = 49;
/// Width of the pedipulation observation.
pub const PEDIPULATION_DIM: usize = 53;
/// Width of the navigation observation.
pub const NAVIGATION_DIM: usize = 10;
/// Width of the legacy 45-D locomotion observation.
pub const LEGACY45_DIM: usize = 45;
/// Width of the legacy 49-D locomotion observation with foot contacts.
pub const LEGACY49_CONTACTS_DIM: usize = 49;

/// One piece of a layout: name, width, frame / unit.
pub type Piece = (&'static str, usize, &'static str);

/// The locomotion layout, in order.
pub const LOCOMOTION_LAYOUT: [Piece; 8] = [
    ("base_lin_vel", 3, "base frame, m/s"),
    ("base_ang_vel", 3, "base frame, rad/s"),
    ("base_height", 1, "above terrain, m"),
    ("projected_gravity", 3, "base frame, unit"),
    ("velocity_command", 3, "vx, vy (m/s), wz (rad/s), base frame"),
    ("joint_pos_rel", 12, "q − q0, Isaac order, rad"),
    ("joint_vel", 12, "Isaac order, rad/s"),
    ("last_action", 12, "raw, Isaac order"),
];

/// The pedipulation layout, in order (go2_rl_ws rl_reach_actions.py).
pub const PEDIPULATION_LAYOUT: [Piece; 8] = [
    ("base_lin_vel", 3, "base frame, m/s"),
    ("base_ang_vel", 3, "base frame, rad/s"),
    ("base_height", 1, "above terrain, m"),
    ("projected_gravity", 3, "base frame, unit"),
    ("pose_command", 7, "FR foot target xyz (base frame, m) + quaternion w, x, y, z"),
    ("joint_pos_rel", 12, "q − q0, Isaac order, rad"),
    ("joint_vel", 12, "Isaac order, rad/s"),
    ("last_action", 12, "raw, Isaac order"),
];

/// The navigation layout, in order (paper III-B, go2_rl_ws rl_nav_commands.py).
pub const NAVIGATION_LAYOUT: [Piece; 3] = [
    ("base_lin_vel", 3, "base frame, m/s"),
    ("projected_gravity", 3, "base frame, unit"),
    ("pose_command", 4, "goal x, y, z (base frame, m), heading (rad)"),
];

/// The legacy 45-D layout of `flat_policy_v5` (go2_rl_ws @146a64d).
pub const LEGACY45_LAYOUT: [Piece; 6] = [
    ("base_ang_vel", 3, "base frame, rad/s"),
    ("projected_gravity", 3, "base frame, unit"),
    ("velocity_command", 3, "vx, vy, wz"),
    ("joint_pos_rel", 12, "q − q0, Isaac order, rad"),
    ("joint_vel", 12, "Isaac order, rad/s"),
    ("last_action", 12, "raw, Isaac order"),
];

/// The legacy 49-D layout with binary foot contacts of `flat_policy_v7` / `rough_policy_v1`.
pub const LEGACY49_CONTACTS_LAYOUT: [Piece; 7] = [
    ("base_ang_vel", 3, "base frame, rad/s"),
    ("projected_gravity", 3, "base frame, unit"),
    ("velocity_command", 3, "vx, vy, wz"),
    ("joint_pos_rel", 12, "q − q0, Isaac order, rad"),
    ("joint_vel", 12, "Isaac order, rad/s"),
    ("foot_contacts", 4, "FL, FR, RL, RR: 1 if foot force > 40 N"),
    ("last_action", 12, "raw, Isaac order"),
];

/// Total width of a layout.
pub const fn layout_width(layout: &[Piece]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < layout.len() {
        n += layout[i].1;
        i += 1;
    }
    n
}

fn push3(out: &mut Vec<f32>, v: &[f64; 3]) {
    out.extend(v.iter().map(|&x| x as f32));
}

fn push_joints(out: &mut Vec<f32>, p: &Proprio, default_sdk: &[f64; NUM_JOINTS]) {
    let rel: [f64; NUM_JOINTS] = std::array::from_fn(|j| p.q[j] - default_sdk[j]);
    out.extend(go2::sdk_to_isaac(&rel).iter().map(|&x| x as f32)); // 12
    out.extend(go2::sdk_to_isaac(&p.dq).iter().map(|&x| x as f32)); // 12
}

/// Locomotion observation (49): v_b 3 · ω_b 3 · h 1 · g_b 3 · cmd 3 · q−q0 12 · dq 12 · a_prev 12.
pub fn locomotion(p: &Proprio, velocity_cmd: &[f64; 3]) -> Vec<f32> {
    let mut o = Vec::with_capacity(LOCOMOTION_DIM);
    push3(&mut o, &p.v_base_b); // 3
    push3(&mut o, &p.w_base_b); // 3
    o.push(p.base_height as f32); // 1
    push3(&mut o, &p.g_proj_b); // 3
    push3(&mut o, velocity_cmd); // 3
    push_joints(&mut o, p, &go2::LOCOMOTION_DEFAULT_POS); // 24
    o.extend_from_slice(&p.last_action); // 12
    o
}

/// Pedipulation observation (53): v_b 3 · ω_b 3 · h 1 · g_b 3 · FR foot target xyz (base frame) 3 +
/// quaternion (w, x, y, z) 4 · q−q0 12 · dq 12 · a_prev 12. Defaults: hip 0, thigh 0.8, calf −1.5.
pub fn pedipulation(p: &Proprio, p_foot_target_b: &[f64; 3], q_foot_target: &[f64; 4]) -> Vec<f32> {
    let mut o = Vec::with_capacity(PEDIPULATION_DIM);
    push3(&mut o, &p.v_base_b); // 3
    push3(&mut o, &p.w_base_b); // 3
    o.push(p.base_height as f32); // 1
    push3(&mut o, &p.g_proj_b); // 3
    push3(&mut o, p_foot_target_b); // 3
    o.extend(q_foot_target.iter().map(|&x| x as f32)); // 4
    push_joints(&mut o, p, &go2::PEDIPULATION_DEFAULT_POS); // 24
    o.extend_from_slice(&p.last_action); // 12
    o
}

/// Navigation observation (10): v_b 3 · g_b 3 · goal (x, y, z in the base frame, heading) 4.
pub fn navigation(v_base_b: &[f64; 3], g_proj_b: &[f64; 3], goal_b: &[f64; 4]) -> Vec<f32> {
    let mut o = Vec::with_capacity(NAVIGATION_DIM);
    push3(&mut o, v_base_b); // 3
    push3(&mut o, g_proj_b); // 3
    o.extend(goal_b.iter().map(|&x| x as f32)); // 4
    o
}

/// go2_rl_ws zeroes the whole velocity command when every component is below 0.1.
fn deadband(cmd: &[f64; 3]) -> [f64; 3] {
    if cmd.iter().all(|c| c.abs() < 0.1) { [0.0; 3] } else { *cmd }
}

/// Legacy 45-D observation (`flat_policy_v5`): ω_b 3 · g_b 3 · cmd 3 · q−q0 12 · dq 12 · a_prev 12.
/// Defaults hip 0, thigh 1.1, calf −1.8 (go2-facts.md §1.7).
pub fn legacy45(p: &Proprio, velocity_cmd: &[f64; 3]) -> Vec<f32> {
    let mut o = Vec::with_capacity(LEGACY45_DIM);
    push3(&mut o, &p.w_base_b); // 3
    push3(&mut o, &p.g_proj_b); // 3
    push3(&mut o, &deadband(velocity_cmd)); // 3
    push_joints(&mut o, p, &LEGACY_DEFAULT_POS); // 24
    o.extend_from_slice(&p.last_action); // 12
    o
}

/// Legacy 49-D observation with contacts (`flat_policy_v7`, `rough_policy_v1`): the 45-D layout with
/// four binary foot contacts (FL, FR, RL, RR; force > 40 N) before the last action.
pub fn legacy49_contacts(p: &Proprio, velocity_cmd: &[f64; 3], foot_force_sdk: &[f64; 4]) -> Vec<f32> {
    let mut o = legacy45(p, velocity_cmd);
    let actions = o.split_off(33);
    // SDK feet are FR, FL, RR, RL; the policy wants FL, FR, RL, RR.
    for leg in [1, 0, 3, 2] {
        o.push(if foot_force_sdk[leg] > 40.0 { 1.0 } else { 0.0 }); // 4
    }
    o.extend(actions);
    o
}

/// Default joint pose of the legacy reference policies, SDK order (hips 0, thighs 1.1, calves −1.8).
pub const LEGACY_DEFAULT_POS: [f64; NUM_JOINTS] = [0.0, 1.1, -1.8, 0.0, 1.1, -1.8, 0.0, 1.1, -1.8, 0.0, 1.1, -1.8];

#[cfg(test)]
mod tests {
    use super::*;

    fn proprio() -> Proprio {
        Proprio {
            v_base_b: [0.1, 0.2, 0.3],
            w_base_b: [0.4, 0.5, 0.6],
            base_height: 0.3,
            g_proj_b: [0.0, 0.0, -1.0],
            q: std::array::from_fn(|j| go2::LOCOMOTION_DEFAULT_POS[j] + 0.01 * j as f64),
            dq: std::array::from_fn(|j| j as f64),
            last_action: std::array::from_fn(|i| -(i as f32)),
        }
    }

    #[test]
    fn widths_match_layouts() {
        assert_eq!(layout_width(&LOCOMOTION_LAYOUT), LOCOMOTION_DIM);
        assert_eq!(layout_width(&PEDIPULATION_LAYOUT), PEDIPULATION_DIM);
        assert_eq!(layout_width(&NAVIGATION_LAYOUT), NAVIGATION_DIM);
        assert_eq!(layout_width(&LEGACY45_LAYOUT), LEGACY45_DIM);
        assert_eq!(layout_width(&LEGACY49_CONTACTS_LAYOUT), LEGACY49_CONTACTS_DIM);
        let p = proprio();
        assert_eq!(locomotion(&p, &[0.5, 0.0, 0.1]).len(), LOCOMOTION_DIM);
        assert_eq!(pedipulation(&p, &[0.45, -0.2, 0.1], &[1.0, 0.0, 0.0, 0.0]).len(), PEDIPULATION_DIM);
        assert_eq!(navigation(&p.v_base_b, &p.g_proj_b, &[1.0, 2.0, 0.0, 0.5]).len(), NAVIGATION_DIM);
        assert_eq!(legacy45(&p, &[0.5, 0.0, 0.0]).len(), LEGACY45_DIM);
        assert_eq!(legacy49_contacts(&p, &[0.5, 0.0, 0.0], &[50.0, 0.0, 50.0, 0.0]).len(), LEGACY49_CONTACTS_DIM);
    }

    #[test]
    fn locomotion_order_and_isaac_joint_order() {
        let p = proprio();
        let o = locomotion(&p, &[0.5, -0.5, 0.25]);
        assert_eq!(&o[0..3], &[0.1, 0.2, 0.3]);
        assert_eq!(o[6], 0.3);
        assert_eq!(&o[10..13], &[0.5, -0.5, 0.25]);
        // joint_pos_rel[0] is FL_hip = SDK motor 3 → 0.03; [1] is FR_hip = motor 0 → 0.0.
        assert!((o[13] - 0.03).abs() < 1e-6 && o[14].abs() < 1e-6);
        // joint_vel[9] is FR_calf = motor 2.
        assert_eq!(o[25 + 9], 2.0);
        assert_eq!(o[37 + 5], -5.0);
    }

    #[test]
    fn pedipulation_command_slot_and_defaults() {
        let mut p = proprio();
        p.q = go2::PEDIPULATION_DEFAULT_POS;
        let o = pedipulation(&p, &[0.45, -0.2, 0.1], &[1.0, 0.0, 0.0, 0.0]);
        assert_eq!(&o[10..17], &[0.45, -0.2, 0.1, 1.0, 0.0, 0.0, 0.0]);
        assert!(o[17..29].iter().all(|v| v.abs() < 1e-9));
    }

    #[test]
    fn legacy_contacts_are_reordered_and_inserted_before_actions() {
        let p = proprio();
        let o = legacy49_contacts(&p, &[0.5, 0.0, 0.0], &[50.0, 0.0, 0.0, 60.0]);
        // SDK FR=50, FL=0, RR=0, RL=60 → FL 0, FR 1, RL 1, RR 0.
        assert_eq!(&o[33..37], &[0.0, 1.0, 1.0, 0.0]);
        assert_eq!(o[37], 0.0);
        assert_eq!(legacy45(&p, &[0.05, 0.0, 0.0])[6..9], [0.0, 0.0, 0.0]);
    }
}
