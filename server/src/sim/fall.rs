//! When the simulated robot has fallen (paper IV-A's terminations; the missions' and evaluations'
//! falls): sim truth only, so training, evaluations and the simulated mission share one rule and
//! the real robot's code never sees it.

use super::{Truth, World};

/// Lowest base clearance over the terrain that still counts as up, m.
const MIN_CLEARANCE_M: f64 = 0.12;
/// Largest tilt that still counts as up: g_z of the projected gravity (about 72°).
const MAX_G_Z: f64 = -0.3;

/// A training episode ends by failure: a robot geom other than a lower leg touches the world, the
/// state is not finite, the base is below 0.12 m over the terrain, or it is tilted past about 72°.
pub fn fallen(world: &World, t: &Truth) -> bool {
    t.fallen_contact() || down(world, t)
}

/// A fall as missions and evaluations count it: [`fallen`] without the trunk or a thigh merely
/// touching the rock (a bump, which ends a training episode but leaves the robot standing: the
/// real robot's controller would go on).
pub fn fell(world: &World, t: &Truth) -> bool {
    t.body_on_terrain || down(world, t)
}

/// Why [`fell`] holds, in words (`None` when it does not): the touching bodies, the height or the
/// tilt. Slower than `fell` (it walks the contacts by name): for failure reports.
pub fn fall_reason(world: &World, t: &Truth) -> Option<String> {
    if !fell(world, t) {
        return None;
    }
    let mut why: Vec<String> = world.fall_contacts().into_iter().map(|(body, what)| format!("{body} touched the {what}")).collect();
    if !world.is_finite() {
        why.push("the state is not finite".into());
    }
    let h = clearance(world, t);
    if h < MIN_CLEARANCE_M {
        why.push(format!("base {h:.3} m over the terrain"));
    }
    if t.g_proj_b[2] > MAX_G_Z {
        why.push(format!("tilted {:.0}°", (-t.g_proj_b[2]).clamp(-1.0, 1.0).acos().to_degrees()));
    }
    Some(why.join(", "))
}

/// Base clearance over the terrain under it, m.
fn clearance(world: &World, t: &Truth) -> f64 {
    t.p_base_w[2] - world.spec.ground_height(t.p_base_w[0], t.p_base_w[1])
}

/// The state is not finite, or the base is too low or tilted (both fall rules share this).
fn down(world: &World, t: &Truth) -> bool {
    !world.is_finite() || clearance(world, t) < MIN_CLEARANCE_M || t.g_proj_b[2] > MAX_G_Z
}
