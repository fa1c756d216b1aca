//! `felis bench sim`: physics steps/s of the Felis env (PD motors, contact forces, resets) for one
//! world and for N worlds on all cores, beside bare `mj_step` on the same model in the same run; and
//! the LiDAR scan time.

use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use mujoco_rs::prelude::*;
use rayon::prelude::*;

use crate::go2;
use crate::robot::LowCmd;
use crate::sim::lidar::Lidar;
use crate::sim::vec_world::VecWorld;
use crate::sim::world::{build_model, World};
use crate::sim::Scenario;

/// Arguments of `felis bench sim`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario whose world is stepped.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Physics steps per world per measurement.
    #[arg(long, default_value_t = 20_000)]
    pub steps: usize,
    /// Worlds for the parallel measurement (default: 32 per core).
    #[arg(long)]
    pub worlds: Option<usize>,
}

fn rate(steps: usize, started: Instant) -> f64 {
    steps as f64 / started.elapsed().as_secs_f64()
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<()> {
    let scenario = Scenario::load(&args.scenario)?;
    let spec = scenario.draw(0);
    let model = Arc::new(build_model(&spec)?);
    let threads = rayon::current_num_threads();
    let n = args.worlds.unwrap_or(32 * threads);
    let steps = args.steps;
    let hold = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);

    // The bare baseline steps the same standing robot: a settled stand state and its holding torques,
    // restored every 100 steps so the robot neither falls nor wanders (the restore is a memcpy).
    let mut settled = World::with_model(spec.clone(), model.clone())?;
    settled.set_command(&hold)?;
    for _ in 0..400 {
        settled.step();
    }
    let spec_state = MjtState::mjSTATE_INTEGRATION as u32;
    let state = settled.data().state(spec_state);
    let ctrl: Vec<f64> = settled.data().ctrl().to_vec();
    let bare = |data: &mut MjData<Arc<MjModel>>, steps: usize| {
        for k in 0..steps {
            if k % 100 == 0 {
                data.set_state(&state, spec_state).ok();
                data.ctrl_mut().copy_from_slice(&ctrl);
            }
            data.step();
        }
    };
    let bare_one = {
        let mut data = MjData::new(model.clone());
        let t = Instant::now();
        bare(&mut data, steps);
        rate(steps, t)
    };
    let env_one = {
        let mut world = World::with_model(spec.clone(), model.clone())?;
        world.data_mut().set_state(&state, spec_state).ok();
        world.set_command(&hold)?;
        let t = Instant::now();
        for _ in 0..steps {
            world.step();
            std::hint::black_box(world.contact_forces());
        }
        rate(steps, t)
    };
    let per_world = (steps / 10).max(100);
    let bare_n = {
        let mut datas: Vec<MjData<Arc<MjModel>>> = (0..n).map(|_| MjData::new(model.clone())).collect();
        let t = Instant::now();
        datas.par_iter_mut().for_each(|d| bare(d, per_world));
        rate(per_world * n, t)
    };
    let env_n = {
        let mut vec = VecWorld::new(&spec, n)?;
        for w in &mut vec.worlds {
            w.data_mut().set_state(&state, spec_state).ok();
        }
        let cmds = vec![hold.clone(); n];
        let t = Instant::now();
        for _ in 0..per_world / go2::POLICY_DECIMATION {
            vec.step(&cmds, go2::POLICY_DECIMATION);
        }
        rate((per_world / go2::POLICY_DECIMATION) * go2::POLICY_DECIMATION * n, t)
    };
    // LiDAR: one scan period and one full accumulation window.
    let mut world = World::with_model(spec.clone(), model.clone())?;
    let mut lidar = Lidar::new(scenario.lidar.clone(), 0);
    let first = lidar.scan(&mut world);
    for _ in 0..20 {
        world.step();
    }
    let mut periodic = Vec::new();
    for _ in 0..20 {
        for _ in 0..20 {
            world.step();
        }
        periodic.push(lidar.scan(&mut world));
    }
    let scan_ms: f64 = periodic.iter().map(|s| s.cast_wall_s).sum::<f64>() / periodic.len() as f64 * 1e3;
    let rays = periodic.iter().map(|s| s.rays_cast).sum::<usize>() / periodic.len();

    println!("felis bench sim — scenario {} (seed 0), {} threads, {} worlds in parallel", args.scenario, threads, n);
    println!("  {:<34} {:>12} {:>12} {:>8}", "", "bare mj_step", "felis env", "env/bare");
    println!("  {:<34} {:>12.0} {:>12.0} {:>7.0}%", "1 world, steps/s", bare_one, env_one, 100.0 * env_one / bare_one);
    println!("  {:<34} {:>12.0} {:>12.0} {:>7.0}%", format!("{n} worlds, total steps/s"), bare_n, env_n, 100.0 * env_n / bare_n);
    println!("  policy steps/s (×1/{}): 1 world {:.0}, {n} worlds {:.0}", go2::POLICY_DECIMATION, env_one / 4.0, env_n / 4.0);
    println!(
        "  LiDAR: first cloud {} rays in {:.2} ms; per 0.1 s scan {} rays in {:.2} ms ({:.2} µs/ray)",
        first.rays_cast,
        first.cast_wall_s * 1e3,
        rays,
        scan_ms,
        scan_ms * 1e3 / rays.max(1) as f64
    );
    Ok(())
}
