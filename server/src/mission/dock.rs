//! The last centimetres of the approach (paper V "Testing": the pedipulation policy starts "once the
//! robot reaches the target base position within a predefined threshold"): a proportional velocity
//! command toward the base-pose goal, fed to the locomotion policy like the navigation policy's.
//!
//! Not in the paper (`--preset felis`; off under `--preset paper`): on slopes the navigation policy
//! stops closing the heading error some degrees short, and at the contact distance every degree moves
//! the rock ~7 mm sideways in the base frame (`docs/tuning.md`). Docking runs only once the base is
//! inside the navigation thresholds, so the navigation policy still does the walking; written here
//! rather than taken from a crate because it is three clamped products.

use serde::{Deserialize, Serialize};

/// Gains and limits of the docking command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DockConfig {
    /// Docking runs (false: navigation ends at the reach thresholds and nothing holds the goal
    /// while Pedipulate is awaited, as in the paper).
    pub enabled: bool,
    /// Velocity per metre of position error, 1/s (4.0: 0.10 m/s at the 2.5 cm fine threshold; the
    /// locomotion policy under-tracks slower commands, `docs/tuning.md`).
    pub k_position: f64,
    /// Yaw rate per radian of heading error, 1/s.
    pub k_yaw: f64,
    /// Largest planar speed commanded, m/s.
    pub max_speed_mps: f64,
    /// Largest yaw rate commanded, rad/s.
    pub max_yaw_rate_radps: f64,
}

impl Default for DockConfig {
    fn default() -> Self {
        Self { enabled: true, k_position: 4.0, k_yaw: 1.5, max_speed_mps: 0.3, max_yaw_rate_radps: 0.5 }
    }
}

/// The velocity command (v_x, v_y in the base frame, m/s; ω_z, rad/s) that drives the base toward a
/// goal at `p_goal_b` (base frame, m) with heading error `yaw_err_rad` (goal yaw − base yaw, wrapped):
/// proportional, the planar speed and the yaw rate clamped to their limits (the direction kept).
pub fn command(p_goal_b: [f64; 2], yaw_err_rad: f64, cfg: &DockConfig) -> [f64; 3] {
    let (vx, vy) = (cfg.k_position * p_goal_b[0], cfg.k_position * p_goal_b[1]);
    let speed = vx.hypot(vy);
    let scale = if speed > cfg.max_speed_mps { cfg.max_speed_mps / speed } else { 1.0 };
    let wz = (cfg.k_yaw * yaw_err_rad).clamp(-cfg.max_yaw_rate_radps, cfg.max_yaw_rate_radps);
    [vx * scale, vy * scale, wz]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_inside_the_limits_and_clamped_outside() {
        let cfg = DockConfig::default();
        // 4 cm ahead, 2 cm left, 5° to turn left: 4 × the position, 1.5 × the heading.
        let c = command([0.04, 0.02], 5f64.to_radians(), &cfg);
        assert!((c[0] - 0.16).abs() < 1e-12 && (c[1] - 0.08).abs() < 1e-12, "{c:?}");
        assert!((c[2] - 1.5 * 5f64.to_radians()).abs() < 1e-12);
        // 0.3 m behind and 0.4 m right: 2 m/s wanted, 0.3 m/s given along the same direction.
        let c = command([-0.3, -0.4], -1.0, &cfg);
        assert!((c[0] - -0.18).abs() < 1e-12 && (c[1] - -0.24).abs() < 1e-12, "{c:?}");
        assert_eq!(c[2], -0.5);
        assert_eq!(command([0.0, 0.0], 0.0, &cfg), [0.0, 0.0, 0.0]);
    }
}
