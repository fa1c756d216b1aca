//! Builds the MJCF text of a world: the Felis Go2 model (assets/go2/go2.xml) plus the tilted terrain
//! plane and the rock of a `WorldSpec`, inserted at the model's marker comments.

use std::fmt::Write;

use super::scenario::WorldSpec;

/// The robot model, compiled into the binary so a moved binary still finds it.
pub const GO2_MJCF: &str = include_str!("../../../assets/go2/go2.xml");

/// Height of the base above the terrain at spawn, m (stand pose: feet ≈ 0.333 m below the base).
pub const SPAWN_HEIGHT: f64 = 0.345;
/// Gap left between the rock's lowest vertex and the terrain at spawn, m.
const ROCK_DROP_GAP: f64 = 0.002;

/// Quaternion (w, x, y, z) turning world z into the terrain normal of `spec`.
pub fn terrain_quat(spec: &WorldSpec) -> [f64; 4] {
    let half = 0.5 * spec.slope_rad;
    let (s, c) = half.sin_cos();
    // Rotation axis z × n, with n leaning away from the ascent direction θ: (sin θ, −cos θ, 0).
    [c, s * spec.slope_dir_rad.sin(), -s * spec.slope_dir_rad.cos(), 0.0]
}

/// World position of the rock's frame origin (its vertex centroid) so that it rests on the terrain.
pub fn rock_spawn_pos(spec: &WorldSpec) -> Option<[f64; 3]> {
    let rock = spec.rock.as_ref()?;
    Some(rock_rest_pos(spec, rock, [0.0, 0.0], rock.yaw))
}

/// Where the rock's origin goes so that, turned by `yaw` about world z and centred over world `xy`,
/// its lowest vertex sits just above the terrain plane.
pub fn rock_rest_pos(spec: &WorldSpec, rock: &super::rock::RockSpec, xy: [f64; 2], yaw: f64) -> [f64; 3] {
    let n = spec.ground_normal_w();
    let (s, c) = yaw.sin_cos();
    let lowest = rock
        .vertices
        .iter()
        .map(|v| n[0] * (c * v[0] - s * v[1]) + n[1] * (s * v[0] + c * v[1]) + n[2] * v[2])
        .fold(f64::INFINITY, f64::min);
    // The plane through the origin: n·(x, y, z) + lowest = gap.
    [xy[0], xy[1], (ROCK_DROP_GAP - lowest - n[0] * xy[0] - n[1] * xy[1]) / n[2]]
}

/// The full MJCF of a world.
pub fn world_mjcf(spec: &WorldSpec) -> String {
    let mut assets = String::new();
    let mut world = String::new();
    let q = terrain_quat(spec);
    writeln!(
        world,
        r#"<geom name="terrain" type="plane" size="40 40 0.1" quat="{} {} {} {}" friction="{} 0.02 0.01" contype="1" conaffinity="6" group="0" rgba="0.35 0.4 0.45 1"/>"#,
        q[0], q[1], q[2], q[3], spec.ground_friction
    )
    .ok();
    if let (Some(rock), Some(p)) = (&spec.rock, rock_spawn_pos(spec)) {
        let verts: Vec<String> = rock.vertices.iter().map(|v| format!("{:.6} {:.6} {:.6}", v[0], v[1], v[2])).collect();
        writeln!(assets, r#"<mesh name="rock_mesh" vertex="{}"/>"#, verts.join("  ")).ok();
        let (s, c) = (0.5 * rock.yaw).sin_cos();
        writeln!(
            world,
            r#"<body name="rock" pos="{} {} {}" quat="{c} 0 0 {s}"><freejoint name="rock_joint"/><geom name="rock" type="mesh" mesh="rock_mesh" mass="{}" friction="{} 0.01 0.001" condim="4" contype="1" conaffinity="7" group="0" rgba="0.55 0.45 0.35 1"/></body>"#,
            p[0], p[1], p[2], rock.mass_kg, rock.friction
        )
        .ok();
    }
    GO2_MJCF.replace("<!-- FELIS:ASSETS -->", &assets).replace("<!-- FELIS:WORLD -->", &world)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terrain_quat_turns_z_into_the_normal() {
        let mut spec = WorldSpec::flat();
        spec.slope_rad = 0.2;
        spec.slope_dir_rad = 1.1;
        let q = terrain_quat(&spec);
        let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        let z = r * nalgebra::Vector3::z();
        let n = spec.ground_normal_w();
        for i in 0..3 {
            assert!((z[i] - n[i]).abs() < 1e-12, "{z:?} vs {n:?}");
        }
    }
}
