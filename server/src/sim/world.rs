//! One simulated world: the Go2, the tilted terrain and the rock in MuJoCo, stepped at 200 Hz with
//! Felis' own PD motors, with ground truth kept apart from what the sensors report (paper IV).

use std::sync::Arc;

use mujoco_rs::prelude::*;
use nalgebra::{UnitQuaternion, Vector3};

use super::mjcf::{self, SPAWN_HEIGHT};
use super::motor::motor_torques;
use super::randomization::{BodyRandomization, Push};
use super::rock::{RockShape, RockSpec};
use super::scenario::WorldSpec;
use super::SimError;
use crate::go2::{self, NUM_FEET, NUM_JOINTS};
use crate::robot::LowCmd;

/// Indices into the model, resolved once when a model is built.
#[derive(Debug, Clone)]
pub struct Ids {
    /// qpos address of the robot's free joint (7 numbers: position, quaternion w x y z).
    pub base_qpos: usize,
    /// qvel address of the robot's free joint (6 numbers: world linear, body angular velocity).
    pub base_dof: usize,
    /// qpos address per joint, SDK order.
    pub joint_qpos: [usize; NUM_JOINTS],
    /// qvel address per joint, SDK order.
    pub joint_dof: [usize; NUM_JOINTS],
    /// The trunk body.
    pub base_body: usize,
    /// Foot geoms, SDK leg order.
    pub foot_geoms: [usize; NUM_FEET],
    /// Foot sites (foot sphere centres), SDK leg order.
    pub foot_sites: [usize; NUM_FEET],
    /// Geoms whose contact with the world ends a training episode (trunk, head, hips, thighs): on
    /// the terrain a fall, on the rock a bump.
    pub fall_geoms: Vec<usize>,
    /// The terrain plane.
    pub terrain_geom: usize,
    /// The rock's body, geom and qpos address, when the world has one.
    pub rock: Option<RockIds>,
    /// The IMU site.
    pub imu_site: usize,
    /// The LiDAR site.
    pub lidar_site: usize,
    /// sensordata address of the gyro and of the accelerometer.
    pub gyro_adr: usize,
    /// See `gyro_adr`.
    pub acc_adr: usize,
}

/// Ids of the rock.
#[derive(Debug, Clone, Copy)]
pub struct RockIds {
    /// Body id.
    pub body: usize,
    /// Geom id.
    pub geom: usize,
    /// qpos address of its free joint.
    pub qpos: usize,
    /// qvel address of its free joint.
    pub dof: usize,
}

fn id(model: &MjModel, kind: MjtObjBase, name: &str) -> Result<usize, SimError> {
    model.name_to_id(kind, name).ok_or_else(|| SimError::Model(format!("the model has no {kind:?} named {name}")))
}

impl Ids {
    /// Resolves every name the simulator uses.
    pub fn resolve(model: &MjModel) -> Result<Self, SimError> {
        use mujoco_rs::mujoco_c::_mjtObjBase::*;
        let root = id(model, mjOBJ_JOINT, "root")?;
        let qposadr = model.jnt_qposadr();
        let dofadr = model.jnt_dofadr();
        let mut joint_qpos = [0; NUM_JOINTS];
        let mut joint_dof = [0; NUM_JOINTS];
        for (j, name) in go2::JOINT_NAMES_SDK.iter().enumerate() {
            let jid = id(model, mjOBJ_JOINT, name)?;
            joint_qpos[j] = qposadr[jid] as usize;
            joint_dof[j] = dofadr[jid] as usize;
        }
        let mut foot_geoms = [0; NUM_FEET];
        let mut foot_sites = [0; NUM_FEET];
        for (i, name) in go2::FOOT_NAMES.iter().enumerate() {
            foot_geoms[i] = id(model, mjOBJ_GEOM, name)?;
            foot_sites[i] = id(model, mjOBJ_SITE, &format!("{name}_site"))?;
        }
        let base_body = id(model, mjOBJ_BODY, go2::BASE_BODY)?;
        // Every robot geom that is not a foot or a calf counts as a fall when it touches the world.
        let body_parent = model.body_parentid();
        let is_robot_body = |mut b: usize| {
            while b != 0 {
                if b == base_body {
                    return true;
                }
                b = body_parent[b] as usize;
            }
            false
        };
        let geom_body = model.geom_bodyid();
        let calf_bodies: Vec<usize> = ["FR_calf", "FL_calf", "RR_calf", "RL_calf"]
            .iter()
            .map(|n| id(model, mjOBJ_BODY, n))
            .collect::<Result<_, _>>()?;
        let fall_geoms = (0..model.ffi().ngeom as usize)
            .filter(|&g| {
                let b = geom_body[g] as usize;
                is_robot_body(b) && !calf_bodies.contains(&b)
            })
            .collect();
        let rock = match model.name_to_id(mjOBJ_BODY, "rock") {
            Some(body) => {
                let joint = id(model, mjOBJ_JOINT, "rock_joint")?;
                Some(RockIds { body, geom: id(model, mjOBJ_GEOM, "rock")?, qpos: qposadr[joint] as usize, dof: dofadr[joint] as usize })
            }
            None => None,
        };
        let sensor_adr = model.sensor_adr();
        Ok(Self {
            base_qpos: qposadr[root] as usize,
            base_dof: dofadr[root] as usize,
            joint_qpos,
            joint_dof,
            base_body,
            foot_geoms,
            foot_sites,
            fall_geoms,
            terrain_geom: id(model, mjOBJ_GEOM, "terrain")?,
            rock,
            imu_site: id(model, mjOBJ_SITE, "imu")?,
            lidar_site: id(model, mjOBJ_SITE, "lidar")?,
            gyro_adr: sensor_adr[id(model, mjOBJ_SENSOR, "imu_gyro")?] as usize,
            acc_adr: sensor_adr[id(model, mjOBJ_SENSOR, "imu_acc")?] as usize,
        })
    }
}

/// Longest a rock is left to come to rest in [`settle_rock`], s.
pub const ROCK_SETTLE_S: f64 = 3.0;

/// The world with its rock turned onto the face it comes to rest on, so that a trial starts with
/// the rock still. A drawn rock is dropped in a random attitude; a hull of random points seldom lies
/// stably that way, and it used to tip or roll 2–9 cm (once 0.38 m) in the first two seconds of a
/// trial, while the robot was already perceiving it (`felis mission --trace`, seeds 0–29 of
/// `default`). The rock is simulated in the world (the robot stands 0.8 m or more away) until its
/// speed stays below 5 mm/s and 0.05 rad/s for 0.2 s, or for [`ROCK_SETTLE_S`]; its vertices are
/// then turned into the attitude it came to rest in (yaw 0), so it is dropped onto that face at the
/// scenario's spot. Deterministic: the same spec gives the same rock.
///
/// A rock still moving then is dropped once more, from the attitude it reached; one that does not
/// come to rest that time either (a near-round ellipsoid rolls down its slope in any attitude: seed
/// 2 of `default` rolled 0.80 m in 2 s, and 10 m over its trial while the robot chased it; the only
/// one of seeds 0–199 of `default` and `heavy`) is replaced by a hull rock of the same extents, mass
/// and friction ([`rest_hull`]), settled the same way: rocks in the field lie still.
pub fn settle_rock(spec: WorldSpec) -> Result<WorldSpec, SimError> {
    let mut settled = spec.clone();
    for _ in 0..2 {
        let at_rest;
        (settled, at_rest) = drop_to_rest(settled)?;
        if at_rest {
            return Ok(settled);
        }
    }
    let Some(rolling) = spec.rock.as_ref() else { return Ok(settled) };
    let mut hull = spec.clone();
    hull.rock = Some(rest_hull(rolling, spec.seed));
    let (settled_hull, at_rest) = drop_to_rest(hull)?;
    if at_rest {
        tracing::debug!(seed = spec.seed, "the drawn rock rolls on its slope; a hull rock of its extents in its place");
    } else {
        tracing::warn!(seed = spec.seed, "neither the drawn rock nor a hull of its extents comes to rest on this slope");
    }
    Ok(settled_hull)
}

/// A hull rock with the extents, mass, friction and yaw of `rock`, its points drawn from `seed`.
pub fn rest_hull(rock: &RockSpec, seed: u64) -> RockSpec {
    use rand::SeedableRng;
    let mut e = rock.extent();
    e.sort_by(|a, b| b.total_cmp(a));
    let aspect = if e[0] > 0.0 { [e[1] / e[0], e[2] / e[0]] } else { [1.0, 1.0] };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_4a11);
    RockSpec::generate(RockShape::Hull, e[0], aspect, rock.mass_kg, rock.friction, rock.yaw, &mut rng)
}

/// Drops the rock of `spec` and returns the spec with the rock turned into the attitude it came
/// to rest in, and whether it did come to rest within [`ROCK_SETTLE_S`].
fn drop_to_rest(mut spec: WorldSpec) -> Result<(WorldSpec, bool), SimError> {
    let Some(mut rock) = spec.rock.clone() else { return Ok((spec, true)) };
    let mut world = World::new(spec.clone())?;
    let dt = go2::PHYSICS_DT;
    let (mut last, mut still_s) = (world.truth(), 0.0);
    for _ in 0..(ROCK_SETTLE_S / dt).round() as usize {
        world.step();
        let now = world.truth();
        let (Some(p0), Some(p1), Some(q0), Some(q1)) = (last.p_rock_w, now.p_rock_w, last.q_rock_w, now.q_rock_w) else { break };
        let speed = (0..3).map(|i| (p1[i] - p0[i]).powi(2)).sum::<f64>().sqrt() / dt;
        let turn = quat(&q0).angle_to(&quat(&q1)) / dt;
        still_s = if speed < 0.005 && turn < 0.05 { still_s + dt } else { 0.0 };
        last = now;
        if still_s >= 0.2 {
            break;
        }
    }
    let at_rest = still_s >= 0.2;
    let Some(q) = last.q_rock_w else { return Ok((spec, at_rest)) };
    let rot = quat(&q);
    rock.vertices = rock.vertices.iter().map(|v| (rot * Vector3::from(*v)).into()).collect();
    rock.yaw = 0.0;
    spec.rock = Some(rock);
    Ok((spec, at_rest))
}

fn quat(q_wxyz: &[f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]))
}

/// Compiles the MuJoCo model of a world.
pub fn build_model(spec: &WorldSpec) -> Result<MjModel, SimError> {
    MjModel::from_xml_string(&mjcf::world_mjcf(spec)).map_err(|e| SimError::Model(e.to_string()))
}

/// Ground truth of a world: for evaluation, metrics and privileged training only; the pipeline
/// sees `LowState`, the LiDAR and the estimator instead.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Truth {
    /// Simulation time, s.
    pub time_s: f64,
    /// Base position, world frame, m.
    pub p_base_w: [f64; 3],
    /// Base orientation, world frame, quaternion (w, x, y, z).
    pub q_base_w: [f64; 4],
    /// Base linear velocity, world frame, m/s.
    pub v_base_w: [f64; 3],
    /// Base linear velocity, base frame, m/s.
    pub v_base_b: [f64; 3],
    /// Base angular velocity, base frame, rad/s.
    pub w_base_b: [f64; 3],
    /// Gravity direction in the base frame (unit vector; (0, 0, −1) when level).
    pub g_proj_b: [f64; 3],
    /// Joint positions, SDK order, rad.
    pub q: [f64; NUM_JOINTS],
    /// Joint velocities, SDK order, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// Applied motor torques, SDK order, N·m.
    pub tau: [f64; NUM_JOINTS],
    /// Foot sphere centres, world frame, m.
    pub p_feet_w: [[f64; 3]; NUM_FEET],
    /// Normal contact force on each foot, N.
    pub foot_force: [f64; NUM_FEET],
    /// Contact force on each foot, world frame, N.
    pub foot_force_w: [[f64; 3]; NUM_FEET],
    /// Magnitude of the contact force between the front-right leg (foot or calf) and the rock, N.
    pub fr_rock_force_n: f64,
    /// Force the rock exerts on the front-right lower leg, world frame, N (its norm is `fr_rock_force_n`).
    pub fr_rock_force_w: [f64; 3],
    /// Rock position (vertex centroid), world frame, m.
    pub p_rock_w: Option<[f64; 3]>,
    /// Rock orientation, world frame, quaternion (w, x, y, z).
    pub q_rock_w: Option<[f64; 4]>,
    /// A robot geom other than a lower leg touches the rock: the trunk or a thigh bumping it,
    /// which alone is no fall.
    pub body_on_rock: bool,
    /// A robot geom other than a lower leg touches the terrain: a fall.
    pub body_on_terrain: bool,
}

impl Truth {
    /// A robot geom other than a lower leg touches the terrain or the rock (training's termination).
    pub fn fallen_contact(&self) -> bool {
        self.body_on_rock || self.body_on_terrain
    }
}

/// Contact forces of one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactForces {
    /// Force the world exerts on each foot, world frame, N.
    pub feet_w: [[f64; 3]; NUM_FEET],
    /// Normal component of the force on each foot, N.
    pub feet_normal: [f64; NUM_FEET],
    /// Force the rock exerts on the front-right lower leg (foot or calf), world frame, N.
    pub fr_rock_w: [f64; 3],
    /// Force the rock exerts on the front-right foot geom alone, world frame, N (part of `fr_rock_w`).
    pub fr_foot_rock_w: [f64; 3],
    /// A robot geom other than a lower leg touches the rock (the trunk or a thigh bumping it: no
    /// fall by itself).
    pub body_on_rock: bool,
    /// A robot geom other than a lower leg touches the terrain (the trunk, a hip or a thigh down: a fall).
    pub body_on_terrain: bool,
}

impl ContactForces {
    /// A robot geom other than a lower leg touches the terrain or the rock.
    pub fn fallen(&self) -> bool {
        self.body_on_rock || self.body_on_terrain
    }

    /// Normal force per foot, N: what the Go2's foot pressure sensors report (`foot_force`).
    pub fn foot_force(&self) -> [f64; NUM_FEET] {
        self.feet_normal
    }

    /// Size of the rock's force on the front-right lower leg, N.
    pub fn fr_rock_n(&self) -> f64 {
        norm3(&self.fr_rock_w)
    }

    /// Size of the rock's force on the front-right foot geom alone, N.
    pub fn fr_foot_rock_n(&self) -> f64 {
        norm3(&self.fr_foot_rock_w)
    }

    /// What the front-right foot's force sensor reads, N: the normal contact force on the foot
    /// geom, whatever it touches (ground or rock), as the Go2's `foot_force[FR]` does.
    pub fn fr_foot_sensor_n(&self) -> f64 {
        self.feet_normal[go2::FR_FOOT]
    }
}

fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// One world: model, state, motor command and the physics-side disturbances.
pub struct World {
    /// The world's description.
    pub spec: WorldSpec,
    ids: Ids,
    data: MjData<Arc<MjModel>>,
    /// The model as built, before any per-episode randomisation.
    base_model: Arc<MjModel>,
    cmd: LowCmd,
    tau: [f64; NUM_JOINTS],
    /// Body randomisation in force (mass, CoM).
    body_dr: BodyRandomization,
    push: Option<Push>,
}

impl World {
    /// Builds a world from its description.
    pub fn new(spec: WorldSpec) -> Result<Self, SimError> {
        let model = Arc::new(build_model(&spec)?);
        Self::with_model(spec, model)
    }

    /// Builds a world on an already compiled model (vectorised worlds share one).
    pub fn with_model(spec: WorldSpec, model: Arc<MjModel>) -> Result<Self, SimError> {
        let ids = Ids::resolve(&model)?;
        let data = MjData::try_new(model.clone()).map_err(|e| SimError::Model(e.to_string()))?;
        let mut world = Self {
            spec,
            ids,
            data,
            base_model: model,
            cmd: LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND),
            tau: [0.0; NUM_JOINTS],
            body_dr: BodyRandomization::default(),
            push: None,
        };
        world.reset();
        Ok(world)
    }

    /// Model ids.
    pub fn ids(&self) -> &Ids {
        &self.ids
    }

    /// The MuJoCo model in use.
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The MuJoCo data (for ray casting and inspection).
    pub fn data_mut(&mut self) -> &mut MjData<Arc<MjModel>> {
        &mut self.data
    }

    /// The MuJoCo data.
    pub fn data(&self) -> &MjData<Arc<MjModel>> {
        &self.data
    }

    /// Puts the robot back at its spawn pose in the stand posture, the rock back at rest, clears the
    /// command to a stand hold. Keeps the randomisation in force.
    pub fn reset(&mut self) {
        let (x, y, yaw) = (self.spec.robot_xy[0], self.spec.robot_xy[1], self.spec.robot_yaw);
        let z = self.spec.ground_height(x, y) + SPAWN_HEIGHT;
        self.reset_to(&[x, y, z], yaw, &go2::STAND_POS);
    }

    /// Puts the robot at a given base pose (yaw only) and joint posture with zero velocity.
    pub fn reset_to(&mut self, p_base_w: &[f64; 3], yaw: f64, q_joints: &[f64; NUM_JOINTS]) {
        self.data.reset();
        let ids = self.ids.clone();
        let qpos = self.data.qpos_mut();
        qpos[ids.base_qpos..ids.base_qpos + 3].copy_from_slice(p_base_w);
        let (s, c) = (0.5 * yaw).sin_cos();
        qpos[ids.base_qpos + 3..ids.base_qpos + 7].copy_from_slice(&[c, 0.0, 0.0, s]);
        for j in 0..NUM_JOINTS {
            qpos[ids.joint_qpos[j]] = q_joints[j];
        }
        self.cmd = LowCmd::pd(*q_joints, go2::GAINS_STAND);
        self.tau = [0.0; NUM_JOINTS];
        self.push = None;
        self.data.forward();
    }

    /// Moves the rock (if the world has one) to rest with its centroid at `p_rock_w` and yaw
    /// `yaw` about world z, zero velocity. Returns false when there is no rock.
    pub fn place_rock(&mut self, p_rock_w: &[f64; 3], yaw: f64) -> bool {
        let Some(rock) = self.ids.rock else { return false };
        let (s, c) = (0.5 * yaw).sin_cos();
        let qpos = self.data.qpos_mut();
        qpos[rock.qpos..rock.qpos + 3].copy_from_slice(p_rock_w);
        qpos[rock.qpos + 3..rock.qpos + 7].copy_from_slice(&[c, 0.0, 0.0, s]);
        self.data.qvel_mut()[rock.dof..rock.dof + 6].fill(0.0);
        self.data.forward();
        true
    }

    /// Sets the motor command used from the next step on. A non-finite command is refused.
    pub fn set_command(&mut self, cmd: &LowCmd) -> Result<(), SimError> {
        if !cmd.is_finite() {
            return Err(SimError::BadCommand);
        }
        self.cmd = cmd.clone();
        Ok(())
    }

    /// The motor command in force.
    pub fn command(&self) -> &LowCmd {
        &self.cmd
    }

    /// Applies body randomisation (mass and CoM offset of the trunk) from now on.
    pub fn set_body_randomization(&mut self, dr: BodyRandomization) -> Result<(), SimError> {
        if dr == self.body_dr {
            return Ok(());
        }
        let mut model = MjModel::clone(&self.base_model);
        dr.apply(&mut model, self.ids.base_body);
        let state = self.data.state(MjtState::mjSTATE_INTEGRATION as u32);
        let mut data = MjData::try_new(Arc::new(model)).map_err(|e| SimError::Model(e.to_string()))?;
        data.set_state(&state, MjtState::mjSTATE_INTEGRATION as u32).map_err(|e| SimError::Model(e.to_string()))?;
        data.forward();
        self.data = data;
        self.body_dr = dr;
        Ok(())
    }

    /// Starts an external push on the trunk (force/torque for a duration, or an instant velocity kick).
    pub fn push(&mut self, push: Push) {
        if let Some(kick) = push.velocity_kick_w {
            let dof = self.ids.base_dof;
            let qvel = self.data.qvel_mut();
            for i in 0..3 {
                qvel[dof + i] += kick[i];
            }
        }
        self.push = Some(push);
    }

    /// One physics step (5 ms): PD torques from the command in force, external forces, `mj_step`.
    pub fn step(&mut self) {
        let (q, dq) = self.joint_state();
        self.tau = motor_torques(&self.cmd, &q, &dq);
        self.data.ctrl_mut().copy_from_slice(&self.tau);
        let body = self.ids.base_body;
        let wrench = match &mut self.push {
            Some(p) if p.remaining_s > 0.0 => {
                p.remaining_s -= go2::PHYSICS_DT;
                [p.force_w[0], p.force_w[1], p.force_w[2], p.torque_w[0], p.torque_w[1], p.torque_w[2]]
            }
            _ => [0.0; 6],
        };
        self.data.xfrc_applied_mut()[body] = wrench;
        self.data.step();
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.data.ffi().time
    }

    /// True when every position and velocity is finite.
    pub fn is_finite(&self) -> bool {
        self.data.qpos().iter().chain(self.data.qvel()).all(|v| v.is_finite())
    }

    /// Joint positions and velocities, SDK order.
    pub fn joint_state(&self) -> ([f64; NUM_JOINTS], [f64; NUM_JOINTS]) {
        let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
        (
            std::array::from_fn(|j| qpos[self.ids.joint_qpos[j]]),
            std::array::from_fn(|j| qvel[self.ids.joint_dof[j]]),
        )
    }

    /// Base orientation as a unit quaternion.
    pub fn base_rotation(&self) -> UnitQuaternion<f64> {
        let q = &self.data.qpos()[self.ids.base_qpos + 3..self.ids.base_qpos + 7];
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
    }

    /// Base position, world frame, m.
    pub fn base_position(&self) -> [f64; 3] {
        let p = &self.data.qpos()[self.ids.base_qpos..self.ids.base_qpos + 3];
        [p[0], p[1], p[2]]
    }

    /// Contact forces on each foot and on the front-right lower leg from the rock, world frame, N,
    /// and whether a robot geom other than a lower leg touches the world (a fall).
    pub fn contact_forces(&self) -> ContactForces {
        let mut out = ContactForces::default();
        let rock_geom = self.ids.rock.map(|r| r.geom);
        let geom_body = self.data.model().geom_bodyid();
        let fr_calf_body = geom_body[self.ids.foot_geoms[go2::FR_FOOT]];
        for (i, c) in self.data.contact().iter().enumerate() {
            let (g1, g2) = (c.geom[0] as usize, c.geom[1] as usize);
            let f = self.data.contact_force(i);
            // The contact frame's rows are its axes in world coordinates, the first one the normal
            // from geom1 to geom2; `f` is the force geom1 exerts on geom2 in that frame.
            let on_g2 = Vector3::new(
                c.frame[0] * f[0] + c.frame[3] * f[1] + c.frame[6] * f[2],
                c.frame[1] * f[0] + c.frame[4] * f[1] + c.frame[7] * f[2],
                c.frame[2] * f[0] + c.frame[5] * f[1] + c.frame[8] * f[2],
            );
            let on = |g: usize| if g2 == g { on_g2 } else { -on_g2 };
            for (leg, &fg) in self.ids.foot_geoms.iter().enumerate() {
                if g1 == fg || g2 == fg {
                    let v = on(fg);
                    for k in 0..3 {
                        out.feet_w[leg][k] += v[k];
                    }
                    out.feet_normal[leg] += f[0].abs();
                }
            }
            if let Some(rg) = rock_geom
                && (g1 == rg || g2 == rg)
            {
                let robot = if g1 == rg { g2 } else { g1 };
                if geom_body[robot] == fr_calf_body {
                    let v = on(robot);
                    let on_foot = robot == self.ids.foot_geoms[go2::FR_FOOT];
                    for k in 0..3 {
                        out.fr_rock_w[k] += v[k];
                        if on_foot {
                            out.fr_foot_rock_w[k] += v[k];
                        }
                    }
                }
            }
            let robot_fall = self.ids.fall_geoms.iter().any(|&g| g1 == g || g2 == g);
            if robot_fall {
                let on = |g: Option<usize>| g.is_some_and(|g| g1 == g || g2 == g);
                out.body_on_terrain |= on(Some(self.ids.terrain_geom));
                out.body_on_rock |= on(rock_geom);
            }
        }
        out
    }

    /// The contacts that make `contact_forces().fallen()` true: for each, the robot body that touches
    /// and what it touches (`terrain` or `rock`). Names a fall in a failure report.
    pub fn fall_contacts(&self) -> Vec<(String, &'static str)> {
        let model = self.data.model();
        let geom_body = model.geom_bodyid();
        let rock_geom = self.ids.rock.map(|r| r.geom);
        let mut out = Vec::new();
        for c in self.data.contact() {
            let (g1, g2) = (c.geom[0] as usize, c.geom[1] as usize);
            for (robot, other) in [(g1, g2), (g2, g1)] {
                let what = if other == self.ids.terrain_geom {
                    "terrain"
                } else if Some(other) == rock_geom {
                    "rock"
                } else {
                    continue;
                };
                if self.ids.fall_geoms.contains(&robot) {
                    let body = model.id_to_name(mujoco_rs::mujoco_c::_mjtObjBase::mjOBJ_BODY, geom_body[robot] as usize).unwrap_or("?").to_string();
                    if !out.contains(&(body.clone(), what)) {
                        out.push((body, what));
                    }
                }
            }
        }
        out
    }

    /// Applied torques of the last step, SDK order.
    pub fn applied_torques(&self) -> [f64; NUM_JOINTS] {
        self.tau
    }

    /// Ground truth now.
    pub fn truth(&self) -> Truth {
        let r = self.base_rotation();
        let qvel = self.data.qvel();
        let d = self.ids.base_dof;
        let v_w = Vector3::new(qvel[d], qvel[d + 1], qvel[d + 2]);
        let v_b = r.inverse_transform_vector(&v_w);
        let g_b = r.inverse_transform_vector(&Vector3::new(0.0, 0.0, -1.0));
        let (q, dq) = self.joint_state();
        let contacts = self.contact_forces();
        let site_xpos = self.data.site_xpos();
        let (p_rock_w, q_rock_w) = match self.ids.rock {
            Some(rock) => {
                let qp = &self.data.qpos()[rock.qpos..rock.qpos + 7];
                (Some([qp[0], qp[1], qp[2]]), Some([qp[3], qp[4], qp[5], qp[6]]))
            }
            None => (None, None),
        };
        let quat = r.quaternion();
        Truth {
            time_s: self.time(),
            p_base_w: self.base_position(),
            q_base_w: [quat.w, quat.i, quat.j, quat.k],
            v_base_w: v_w.into(),
            v_base_b: v_b.into(),
            w_base_b: [qvel[d + 3], qvel[d + 4], qvel[d + 5]],
            g_proj_b: g_b.into(),
            q,
            dq,
            tau: self.tau,
            p_feet_w: std::array::from_fn(|i| site_xpos[self.ids.foot_sites[i]]),
            foot_force: contacts.foot_force(),
            foot_force_w: contacts.feet_w,
            fr_rock_force_n: contacts.fr_rock_n(),
            fr_rock_force_w: contacts.fr_rock_w,
            p_rock_w,
            q_rock_w,
            body_on_rock: contacts.body_on_rock,
            body_on_terrain: contacts.body_on_terrain,
        }
    }

    /// Total mass of the robot (every body under the trunk, the trunk included), kg.
    pub fn robot_mass(&self) -> f64 {
        let model = self.data.model();
        let parent = model.body_parentid();
        let mass = model.body_mass();
        (0..mass.len())
            .filter(|&b| {
                let mut b = b;
                while b != 0 && b != self.ids.base_body {
                    b = parent[b] as usize;
                }
                b == self.ids.base_body
            })
            .map(|b| mass[b])
            .sum()
    }

    /// The IMU's raw readings (gyro rad/s and accelerometer m/s², base frame), noise-free.
    pub fn imu_raw(&self) -> ([f64; 3], [f64; 3]) {
        let s = self.data.sensordata();
        let (g, a) = (self.ids.gyro_adr, self.ids.acc_adr);
        ([s[g], s[g + 1], s[g + 2]], [s[a], s[a + 1], s[a + 2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_world_builds_and_resolves_names() {
        let w = World::new(WorldSpec::flat()).unwrap();
        assert_eq!(w.ids().joint_qpos[0], w.ids().base_qpos + 7);
        let total = 6.921 + 4.0 * (0.678 + 1.152 + 0.241352);
        assert!((w.robot_mass() - total).abs() < 1e-6, "{}", w.robot_mass());
    }
}
