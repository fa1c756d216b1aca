//! Domain randomisation hooks (paper IV-A): base mass ±5 kg, CoM ±5 cm in x/y and ±1 cm in z,
//! ground friction, and external pushes (forces, torques, velocity kicks) on the trunk.

use mujoco_rs::prelude::*;
use rand::Rng;
use serde::Deserialize;

/// Per-episode changes to the model.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct BodyRandomization {
    /// Mass added to the trunk, kg (may be negative).
    pub mass_delta_kg: f64,
    /// Shift of the trunk's centre of mass, base frame, m.
    pub com_offset_b: [f64; 3],
    /// Ground friction override.
    pub ground_friction: Option<f64>,
}

impl BodyRandomization {
    /// Writes the changes into a model whose trunk body is `base_body`. The trunk's inertia scales
    /// with its mass so its radius of gyration stays the same.
    pub fn apply(&self, model: &mut MjModel, base_body: usize) {
        let m0 = model.body_mass()[base_body];
        let m1 = (m0 + self.mass_delta_kg).max(0.5 * m0);
        model.body_mass_mut()[base_body] = m1;
        let inertia = model.body_inertia()[base_body];
        model.body_inertia_mut()[base_body] = inertia.map(|i| i * m1 / m0);
        let ipos = model.body_ipos()[base_body];
        model.body_ipos_mut()[base_body] = std::array::from_fn(|i| ipos[i] + self.com_offset_b[i]);
        if let Some(mu) = self.ground_friction
            && let Some(g) = model.name_to_id(MjtObjBase::mjOBJ_GEOM, "terrain")
        {
            model.geom_friction_mut()[g][0] = mu;
        }
    }
}

/// An external disturbance on the trunk.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Push {
    /// Force, world frame, N.
    pub force_w: [f64; 3],
    /// Torque, world frame, N·m.
    pub torque_w: [f64; 3],
    /// How long force and torque act, s.
    pub remaining_s: f64,
    /// Instant change of the base's linear velocity, world frame, m/s.
    pub velocity_kick_w: Option<[f64; 3]>,
}

/// Ranges the trainers draw from (paper IV-A values by default).
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DomainRandomization {
    /// Trunk mass change range, kg.
    pub mass_delta_kg: [f64; 2],
    /// CoM shift bound in x and y, m.
    pub com_xy_m: f64,
    /// CoM shift bound in z, m.
    pub com_z_m: f64,
    /// Ground friction range.
    pub ground_friction: [f64; 2],
    /// Mean time between pushes, s (0: no pushes).
    pub push_interval_s: f64,
    /// Push force bound per axis (x, y), N.
    pub push_force_n: f64,
    /// Push torque bound per axis, N·m.
    pub push_torque_nm: f64,
    /// Push duration, s.
    pub push_duration_s: f64,
    /// Velocity kick bound per axis (x, y), m/s.
    pub push_velocity_mps: f64,
}

impl Default for DomainRandomization {
    fn default() -> Self {
        Self {
            mass_delta_kg: [-5.0, 5.0],
            com_xy_m: 0.05,
            com_z_m: 0.01,
            ground_friction: [0.5, 1.2],
            push_interval_s: 8.0,
            push_force_n: 40.0,
            push_torque_nm: 5.0,
            push_duration_s: 0.2,
            push_velocity_mps: 0.5,
        }
    }
}

impl DomainRandomization {
    /// No randomisation at all.
    pub fn none() -> Self {
        Self {
            mass_delta_kg: [0.0, 0.0],
            com_xy_m: 0.0,
            com_z_m: 0.0,
            ground_friction: [0.8, 0.8],
            push_interval_s: 0.0,
            push_force_n: 0.0,
            push_torque_nm: 0.0,
            push_duration_s: 0.0,
            push_velocity_mps: 0.0,
        }
    }

    /// Draws the body randomisation of one episode.
    pub fn draw_body(&self, rng: &mut impl Rng) -> BodyRandomization {
        BodyRandomization {
            mass_delta_kg: uniform(rng, self.mass_delta_kg[0], self.mass_delta_kg[1]),
            com_offset_b: [
                uniform(rng, -self.com_xy_m, self.com_xy_m),
                uniform(rng, -self.com_xy_m, self.com_xy_m),
                uniform(rng, -self.com_z_m, self.com_z_m),
            ],
            ground_friction: Some(uniform(rng, self.ground_friction[0], self.ground_friction[1])),
        }
    }

    /// Draws whether a push starts in this policy step of `dt` seconds, and which.
    pub fn maybe_push(&self, rng: &mut impl Rng, dt: f64) -> Option<Push> {
        if self.push_interval_s <= 0.0 || !rng.random_bool((dt / self.push_interval_s).clamp(0.0, 1.0)) {
            return None;
        }
        let f = self.push_force_n;
        let t = self.push_torque_nm;
        let v = self.push_velocity_mps;
        let kick = rng.random_bool(0.5);
        Some(Push {
            force_w: [uniform(rng, -f, f), uniform(rng, -f, f), 0.0],
            torque_w: [uniform(rng, -t, t), uniform(rng, -t, t), uniform(rng, -t, t)],
            remaining_s: self.push_duration_s,
            velocity_kick_w: kick.then(|| [uniform(rng, -v, v), uniform(rng, -v, v), 0.0]),
        })
    }
}

fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    if hi > lo { rng.random_range(lo..hi) } else { lo }
}
