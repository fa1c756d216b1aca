//! Vectorised worlds for training: N `mjData` sharing one `mjModel` (unless a world carries its own
//! randomised copy), stepped in parallel with rayon, reset automatically when they fall or blow up.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use rayon::prelude::*;

use super::scenario::WorldSpec;
use super::world::{build_model, World};
use super::SimError;
use crate::robot::LowCmd;

/// N worlds stepped together.
pub struct VecWorld {
    /// The worlds.
    pub worlds: Vec<World>,
    /// Resets done so far, per world.
    pub resets: Vec<u64>,
}

impl VecWorld {
    /// `n` copies of one world, sharing its compiled model.
    pub fn new(spec: &WorldSpec, n: usize) -> Result<Self, SimError> {
        let model: Arc<MjModel> = Arc::new(build_model(spec)?);
        let worlds = (0..n).map(|_| World::with_model(spec.clone(), model.clone())).collect::<Result<Vec<_>, _>>()?;
        Ok(Self { resets: vec![0; n], worlds })
    }

    /// Number of worlds.
    pub fn len(&self) -> usize {
        self.worlds.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.worlds.is_empty()
    }

    /// Sets each world's command and steps all of them `substeps` physics steps in parallel; a world
    /// that fell or became non-finite is reset. Returns which worlds were reset.
    pub fn step(&mut self, cmds: &[LowCmd], substeps: usize) -> Vec<bool> {
        let done: Vec<bool> = self
            .worlds
            .par_iter_mut()
            .zip(cmds.par_iter())
            .map(|(w, cmd)| {
                if w.set_command(cmd).is_err() {
                    w.reset();
                    return true;
                }
                for _ in 0..substeps {
                    w.step();
                }
                let fallen = !w.is_finite() || w.contact_forces().fallen();
                if fallen {
                    w.reset();
                }
                fallen
            })
            .collect();
        for (r, d) in self.resets.iter_mut().zip(&done) {
            *r += u64::from(*d);
        }
        done
    }
}
