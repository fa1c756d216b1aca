//! The deployed navigation policy's contract (paper III-A "Navigation Policy"; go2-facts.md §1.7,
//! go2_rl_ws `rl_nav_commands.py`): the 10-D observation from the base state and a goal pose, and the
//! 3-D velocity command from its action. Training (`train::navigation`) and the missions read these
//! same numbers, so a policy is driven as it was trained.

use crate::go2;
use crate::policy::observation;
use crate::sim::scenario::wrap_angle;

/// Locomotion steps per navigation step (50 Hz / 4 = 12.5 Hz; the deployed node runs at 12 Hz).
pub const DECIMATION: usize = 4;
/// Navigation step, s.
pub const DT: f64 = go2::POLICY_DT * DECIMATION as f64;
/// Width of the action: (v_x, v_y, ω_z).
pub const ACT_DIM: usize = 3;
/// The action's scale to a velocity command (go2_rl_ws `nav_output_scale`).
pub const OUTPUT_SCALE: f64 = 0.25;
/// The goal's z: this far above the terrain at the goal, m (Isaac Lab: the default root height).
pub const NOMINAL_HEIGHT_M: f64 = 0.30;
/// The locomotion policy, in `assets/policies/`, that the shipped navigation policy was trained
/// over (frozen inside its env): missions drive that pair.
pub const LOCOMOTION_ONNX: &str = "locomotion.onnx";

/// The 4-D pose command: the goal in the base's heading frame (x forward, y left, z up; roll and
/// pitch removed, as Isaac Lab's `UniformPose2dCommand` does) and the heading error ψ_g in
/// [−π, π). `p_goal_w` is the goal's world position with z at [`NOMINAL_HEIGHT_M`] above the
/// terrain there.
pub fn pose_command_b(p_base_w: &[f64; 3], yaw: f64, p_goal_w: &[f64; 3], heading_goal_w: f64) -> [f64; 4] {
    let (s, c) = yaw.sin_cos();
    let (dx, dy, dz) = (p_goal_w[0] - p_base_w[0], p_goal_w[1] - p_base_w[1], p_goal_w[2] - p_base_w[2]);
    [c * dx + s * dy, -s * dx + c * dy, dz, wrap_angle(heading_goal_w - yaw)]
}

/// The 10-D observation: base linear velocity and projected gravity (base frame) and the pose command.
pub fn observe(v_base_b: &[f64; 3], g_proj_b: &[f64; 3], p_base_w: &[f64; 3], yaw: f64, p_goal_w: &[f64; 3], heading_goal_w: f64) -> Vec<f32> {
    observation::navigation(v_base_b, g_proj_b, &pose_command_b(p_base_w, yaw, p_goal_w, heading_goal_w))
}

/// The velocity command from a raw navigation action: `clip(scale · a, ±clip)` per component
/// (go2_rl_ws `rl_nav_commands.py`). A non-finite component becomes 0 (stand still).
pub fn velocity_command(raw: &[f32], scale: f64, clip: f64) -> [f64; 3] {
    std::array::from_fn(|i| {
        let a = raw.get(i).copied().unwrap_or(0.0) as f64;
        if a.is_finite() { (scale * a).clamp(-clip, clip) } else { 0.0 }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_command_scales_clips_and_zeroes_nan() {
        assert_eq!(velocity_command(&[2.0, -8.0, f32::NAN], 0.25, 1.0), [0.5, -1.0, 0.0]);
        assert_eq!(velocity_command(&[1.0], 0.25, 1.0), [0.25, 0.0, 0.0]);
    }

    #[test]
    fn pose_command_by_hand() {
        // Base at (1, 1, 0.3) facing +y; goal at (1, 3, 0.3) facing −x: 2 m straight ahead, turn left 90°.
        let c = pose_command_b(&[1.0, 1.0, 0.3], std::f64::consts::FRAC_PI_2, &[1.0, 3.0, 0.3], std::f64::consts::PI);
        assert!((c[0] - 2.0).abs() < 1e-12 && c[1].abs() < 1e-12 && c[2].abs() < 1e-12, "{c:?}");
        assert!((c[3] - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "{c:?}");
        // A goal to the right of a base facing +x.
        let c = pose_command_b(&[0.0; 3], 0.0, &[0.0, -1.0, 0.1], -3.0);
        assert!((c[1] + 1.0).abs() < 1e-12 && (c[2] - 0.1).abs() < 1e-12 && (c[3] + 3.0).abs() < 1e-12);
        // The observation: velocity, gravity, then that command.
        let o = observe(&[0.1, 0.2, 0.3], &[0.0, 0.0, -1.0], &[0.0; 3], 0.0, &[0.0, -1.0, 0.1], -3.0);
        assert_eq!(o.len(), observation::NAVIGATION_DIM);
        assert_eq!(&o[6..], &c.map(|v| v as f32));
    }
}
