//! What the console draws of the simulated world (issue 7: "the robot (boxes/capsules from the
//! model)"): the drawable geoms of the MuJoCo model (robot and rock, not the terrain plane) read
//! once per world, and their world poses read each telemetry frame.

use felis_shared::protocol::{GeomInfo, GeomRole, Pose, Shape, Terrain};
use mujoco_rs::mujoco_c::_mjtGeomBase::*;
use mujoco_rs::mujoco_c::_mjtObjBase::*;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

use crate::go2;
use crate::robot::MissionRobot;
use crate::sim::World;

/// The drawable geoms of a world: their ids and descriptions, in the same order.
#[derive(Debug, Clone, Default)]
pub struct DrawModel {
    /// MuJoCo geom ids.
    pub geom_ids: Vec<usize>,
    /// Descriptions for `Hello`.
    pub geoms: Vec<GeomInfo>,
}

impl DrawModel {
    /// Reads the robot's and the rock's geoms from the world's model.
    pub fn of(world: &World) -> Self {
        let model = world.model();
        let ids = world.ids();
        let ngeom = model.ffi().ngeom as usize;
        let body_parent = model.body_parentid();
        let geom_body = model.geom_bodyid();
        let under_base = |mut b: usize| {
            while b != 0 {
                if b == ids.base_body {
                    return true;
                }
                b = body_parent[b] as usize;
            }
            false
        };
        let rock_geom = ids.rock.map(|r| r.geom);
        let fr_foot = ids.foot_geoms[go2::FR_FOOT];
        let (types, sizes, rgba, dataid) = (model.geom_type(), model.geom_size(), model.geom_rgba(), model.geom_dataid());
        let mut out = Self { geom_ids: Vec::new(), geoms: Vec::new() };
        for g in 0..ngeom {
            let body = geom_body[g] as usize;
            let is_rock = Some(g) == rock_geom;
            if !is_rock && !under_base(body) {
                continue;
            }
            let s = sizes[g].map(|v| v as f32);
            let shape = match types[g] {
                mjGEOM_BOX => Shape::Box { half: s },
                mjGEOM_SPHERE => Shape::Sphere { r: s[0] },
                mjGEOM_CAPSULE => Shape::Capsule { r: s[0], half_len: s[1] },
                mjGEOM_CYLINDER => Shape::Cylinder { r: s[0], half_len: s[1] },
                mjGEOM_ELLIPSOID => Shape::Box { half: s },
                mjGEOM_MESH if dataid[g] >= 0 => mesh_shape(world, dataid[g] as usize),
                _ => continue,
            };
            let name = model.id_to_name(mjOBJ_GEOM, g).unwrap_or("").to_string();
            let body_name = model.id_to_name(mjOBJ_BODY, body).unwrap_or("");
            let role = if is_rock {
                GeomRole::Rock
            } else if g == fr_foot {
                GeomRole::FrFoot
            } else if ids.foot_geoms.contains(&g) || body_name.ends_with("_calf") {
                GeomRole::Leg
            } else {
                GeomRole::Robot
            };
            out.geom_ids.push(g);
            out.geoms.push(GeomInfo { name, shape, rgba: rgba[g], role });
        }
        out
    }

    /// World poses of the drawable geoms now.
    pub fn poses(&self, world: &World) -> Vec<Pose> {
        let data = world.data();
        let (xpos, xmat) = (data.geom_xpos(), data.geom_xmat());
        self.geom_ids
            .iter()
            .map(|&g| {
                let m = Matrix3::from_row_slice(&xmat[g]);
                let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
                Pose { p: xpos[g].map(|v| v as f32), q_wxyz: [q.w as f32, q.i as f32, q.j as f32, q.k as f32] }
            })
            .collect()
    }
}

fn mesh_shape(world: &World, mesh: usize) -> Shape {
    let model = world.model();
    let (va, vn) = (model.mesh_vertadr()[mesh] as usize, model.mesh_vertnum()[mesh] as usize);
    let (fa, fnum) = (model.mesh_faceadr()[mesh] as usize, model.mesh_facenum()[mesh] as usize);
    let vertices: Vec<[f32; 3]> = model.mesh_vert()[va..va + vn].to_vec();
    let triangles = model.mesh_face()[fa..fa + fnum]
        .iter()
        .filter(|f| f.iter().all(|&i| i >= 0 && (i as usize) < vn && i <= u16::MAX as i32))
        .map(|f| f.map(|i| i as u16))
        .collect();
    Shape::Mesh { vertices, triangles }
}

/// Sim-only: the terrain of the simulated world (level without a simulator).
pub fn terrain(robot: &dyn MissionRobot) -> Terrain {
    robot.sim().map_or(Terrain { slope_rad: 0.0, ascent_azimuth_rad: 0.0 }, |s| terrain_of(s.world()))
}

/// The terrain of a world.
pub fn terrain_of(world: &World) -> Terrain {
    Terrain { slope_rad: world.spec.slope_rad as f32, ascent_azimuth_rad: world.spec.slope_dir_rad as f32 }
}

/// Sim-only: the geoms the console draws (none without a simulator).
pub fn draw_model(robot: &dyn MissionRobot) -> DrawModel {
    robot.sim().map_or_else(DrawModel::default, |s| DrawModel::of(s.world()))
}

/// Sim-only: the rock's position, world frame (none without a simulator).
pub fn rock_w(robot: &dyn MissionRobot) -> Option<[f64; 3]> {
    robot.sim().and_then(|s| s.truth().p_rock_w)
}

/// Yaw of a (w, x, y, z) quaternion, rad.
pub fn yaw_of(q: &[f64; 4]) -> f64 {
    let [w, x, y, z] = *q;
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}
