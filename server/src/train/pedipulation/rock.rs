//! The rock and the terrain seen from the command frame of now (`policy::foot_target`; paper III-A
//! "Pedipulation Policy", IV-A's rock envs, and the contact point of Algorithm 1 as the missions take
//! it): where the rock lies, how far its hull reaches toward a point, the points of its surface a
//! push aims at, and the terrain's height under a command. Training (`PedipulationTask`) and the
//! evaluation (`eval::pedipulation`) both take their rock geometry from here.

use nalgebra::Vector3;
use rand::Rng;

use super::config::PedipulationEnvConfig;
use crate::affordance::spline::PushSplineConfig;
use crate::go2;
use crate::policy::foot_target;
use crate::sim::rock::{RockShape, RockSpec};
use crate::sim::{Truth, World};

/// How high a contact point on the rock lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactHeight {
    /// z in the command frame: above the terrain under the base, m.
    Command(f64),
    /// Above the terrain under the point, and at least [`ROCK_TOP_MARGIN_M`] below the rock's top:
    /// a point of the rock's surface, m.
    OnRock(f64),
}

/// How far below the rock's top a contact point on its surface stays, m.
pub const ROCK_TOP_MARGIN_M: f64 = 0.01;

/// The rock's horizontal extent in one direction ([`extent_toward`]).
struct RockExtent {
    /// Rock centre, command frame, m.
    centre_c: [f64; 3],
    /// The rock's highest point, command frame z, m.
    top_c: f64,
    /// Unit direction from the centre (command frame xy).
    u_c: [f64; 2],
    /// Horizontal distance from the centre to the point asked about, m.
    distance_m: f64,
    /// The hull's support distance along `u_c`, m.
    support_m: f64,
}

/// A rock drawn from the config's ranges.
pub fn draw(cfg: &PedipulationEnvConfig, rng: &mut impl Rng) -> RockSpec {
    let shape = if rng.random_bool(0.5) { RockShape::Hull } else { RockShape::Ellipsoid };
    let size = rng.random_range(cfg.rock_size_m[0]..=cfg.rock_size_m[1]);
    let aspect = [rng.random_range(0.6..1.0), rng.random_range(0.5..1.0)];
    let mass = rng.random_range(cfg.rock_mass_kg[0]..=cfg.rock_mass_kg[1]);
    let friction = rng.random_range(cfg.rock_friction[0]..=cfg.rock_friction[1]);
    RockSpec::generate(shape, size, aspect, mass, friction, 0.0, rng)
}

/// Puts the world's rock at `xy` (world) with `yaw`, resting on the terrain; false without a rock.
pub fn rest_at(world: &mut World, xy: [f64; 2], yaw: f64) -> bool {
    let Some(p) = world.spec.rock.as_ref().map(|r| crate::sim::mjcf::rock_rest_pos(&world.spec, r, xy, yaw)) else {
        return false;
    };
    world.place_rock(&p, yaw);
    true
}

/// How far ahead (heading-frame x) a rock centred at `centre_c` with footprint radius `radius_m`
/// must lie so that its footprint circle stays `clearance_m` clear of the foot at `foot_c`: the
/// drawn `centre_c[0]` when it already does, else the nearest x ahead of the foot that does.
pub fn ahead_clear_of_foot(centre_c: [f64; 2], radius_m: f64, foot_c: [f64; 2], clearance_m: f64) -> f64 {
    let reach = radius_m + clearance_m;
    let dy = centre_c[1] - foot_c[1];
    if dy.abs() >= reach {
        return centre_c[0];
    }
    let dx_min = (reach * reach - dy * dy).sqrt();
    centre_c[0].max(foot_c[0] + dx_min)
}

/// The base's yaw, rad: the command frame's heading.
pub fn yaw(world: &World) -> f64 {
    world.base_rotation().euler_angles().2
}

/// A world point in the command frame of `truth`'s base pose, m.
pub fn to_command(world: &World, truth: &Truth, p_w: &[f64; 3]) -> [f64; 3] {
    let ground = world.spec.ground_height(truth.p_base_w[0], truth.p_base_w[1]);
    foot_target::world_to_command(p_w, &truth.p_base_w, yaw(world), ground)
}

/// The front-right foot's centre in the command frame, m.
pub fn foot_c(world: &World, truth: &Truth) -> [f64; 3] {
    to_command(world, truth, &truth.p_feet_w[go2::FR_FOOT])
}

/// The rock's centroid in the command frame, m; `None` without a rock.
pub fn centre_c(world: &World, truth: &Truth) -> Option<[f64; 3]> {
    truth.p_rock_w.map(|p| to_command(world, truth, &p))
}

/// The terrain's height under `p_c` (command frame xy) in the command frame of now: its height above
/// the terrain under the base, m.
pub fn terrain_c(world: &World, p_c: [f64; 2]) -> f64 {
    let t = world.truth();
    let ground = world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
    let p_w = foot_target::command_to_world(&[p_c[0], p_c[1], 0.0], &t.p_base_w, yaw(world), ground);
    world.spec.ground_height(p_w[0], p_w[1]) - ground
}

/// The rock's horizontal extent in the direction from its centre toward `toward_c` (command frame
/// xy); `None` without a rock.
fn extent_toward(world: &World, toward_c: [f64; 2]) -> Option<RockExtent> {
    let t = world.truth();
    let (p_rock_w, q_rock_w) = (t.p_rock_w?, t.q_rock_w?);
    let rock = world.spec.rock.as_ref()?;
    let yaw = yaw(world);
    let c = to_command(world, &t, &p_rock_w);
    let (dx, dy) = (toward_c[0] - c[0], toward_c[1] - c[1]);
    let distance_m = (dx * dx + dy * dy).sqrt();
    let n = distance_m.max(1e-9);
    let u_c = [dx / n, dy / n];
    // The same direction in the world frame, and the hull's support distance along it.
    let (sy, cy) = yaw.sin_cos();
    let u_w = Vector3::new(cy * u_c[0] - sy * u_c[1], sy * u_c[0] + cy * u_c[1], 0.0);
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q_rock_w[0], q_rock_w[1], q_rock_w[2], q_rock_w[3]));
    let support_m = rock.vertices.iter().map(|v| (q * Vector3::from(*v)).dot(&u_w)).fold(f64::MIN, f64::max);
    let top_c = c[2] + rock.vertices.iter().map(|v| (q * Vector3::from(*v)).z).fold(f64::MIN, f64::max);
    Some(RockExtent { centre_c: c, top_c, u_c, distance_m, support_m })
}

/// The rock's surface point in the horizontal direction from its centre toward `toward_c` (command
/// frame xy), at `height`, clamped into the executor's push ranges (`spline`); `None` without a rock.
pub fn surface_toward(world: &World, spline: &PushSplineConfig, toward_c: [f64; 2], height: ContactHeight) -> Option<[f64; 3]> {
    let e = extent_toward(world, toward_c)?;
    let (x, y) = (e.centre_c[0] + e.support_m * e.u_c[0], e.centre_c[1] + e.support_m * e.u_c[1]);
    let z = match height {
        ContactHeight::Command(z) => z,
        ContactHeight::OnRock(h) => {
            let ground_c = terrain_c(world, [x, y]);
            (ground_c + h).min(e.top_c - ROCK_TOP_MARGIN_M).max(ground_c)
        }
    };
    let p = Vector3::new(x, y, z);
    Some(crate::affordance::spline::clamp_push_point(&p, spline).into())
}

/// The point of the rock's surface that faces the foot (the support point of its hull in the
/// horizontal direction from the rock's centre to the foot), in the command frame, at `height`,
/// clamped into the executor's push ranges: the contact point as the mission takes it. `None`
/// without a rock.
pub fn surface_toward_foot(world: &World, spline: &PushSplineConfig, height: ContactHeight) -> Option<[f64; 3]> {
    let foot_c = foot_c(world, &world.truth());
    surface_toward(world, spline, [foot_c[0], foot_c[1]], height)
}

/// The same toward the base's centre (the command frame's origin): the missions' default
/// closest-to-base contact point.
pub fn surface_toward_base(world: &World, spline: &PushSplineConfig, height: ContactHeight) -> Option<[f64; 3]> {
    surface_toward(world, spline, [0.0, 0.0], height)
}

/// Whether `p_c` (command frame) lies horizontally inside the rock's outline: nearer its centre than
/// the hull's support point in that direction. False without a rock.
pub fn covers_xy(world: &World, p_c: &[f64; 3]) -> bool {
    extent_toward(world, [p_c[0], p_c[1]]).is_some_and(|e| e.distance_m < 1e-9 || e.distance_m < e.support_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rock_on_the_standing_foot_is_moved_ahead_until_it_clears_it() {
        // Radius 0.15 + clearance 0.03 = 0.18 from the foot at (0.19, -0.14); the centre 0.06 to its
        // right needs dx = sqrt(0.18^2 - 0.06^2) = 0.16971 ahead of the foot.
        let ahead = ahead_clear_of_foot([0.30, -0.20], 0.15, [0.19, -0.14], 0.03);
        assert!((ahead - (0.19 + 0.169_705)).abs() < 1e-5, "{ahead}");
        // Already clear: the drawn x stays.
        assert_eq!(ahead_clear_of_foot([0.45, -0.20], 0.15, [0.19, -0.14], 0.03), 0.45);
        // Far enough to the side: the drawn x stays, even beside the foot.
        assert_eq!(ahead_clear_of_foot([0.19, -0.40], 0.15, [0.19, -0.14], 0.03), 0.19);
    }

    #[test]
    fn the_footprint_radius_is_the_farthest_vertex_in_the_plane() {
        let rock = RockSpec { shape: RockShape::Hull, vertices: vec![[0.1, 0.0, 0.3], [0.0, -0.2, 0.0], [-0.03, 0.04, -0.3]], mass_kg: 1.0, friction: 0.5, yaw: 0.0 };
        assert!((rock.footprint_radius() - 0.2).abs() < 1e-12);
    }
}
