//! `felis bench train`: the trainer's throughput on this machine — env policy steps/s (with and
//! without resets and randomisation), the PPO update time per iteration and its samples/s, and bare
//! `mj_step` on the same model in the same run as the baseline.

use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use rand::SeedableRng;
use rayon::prelude::*;

use crate::go2;
use crate::sim::scenario::assets_dir;
use crate::sim::World;
use crate::train::config::load_toml;
use crate::train::env::{Task, VecEnv};
use crate::train::locomotion::{LocomotionConfig, LocomotionTask};
use crate::train::ppo::{sample_actions, ActorCritic, Batch, Ppo};

/// Options.
#[derive(clap::Args)]
pub struct Args {
    /// Parallel envs.
    #[arg(long, default_value_t = 1024)]
    pub num_envs: usize,
    /// Rollout steps per env.
    #[arg(long, default_value_t = 24)]
    pub steps: usize,
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<()> {
    let mut cfg: LocomotionConfig = load_toml(&assets_dir().join("train/locomotion.toml")).map_err(anyhow::Error::msg)?;
    cfg.env.rollout.num_envs = args.num_envs;
    let cfg = Arc::new(cfg);
    let n = args.num_envs;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let tasks = LocomotionTask::make_all(&cfg, n, &mut rng)?;
    let mut env = VecEnv::new(tasks, 0);
    let mut ac = ActorCritic::new(env.obs_dim(), env.act_dim(), &cfg.common.ppo, &mut rng);
    let mut ppo = Ppo::new(cfg.common.ppo.clone(), &ac);

    // Bare mj_step on the same (flat) model, all cores: the physics floor.
    let bare_steps = 200;
    let mut worlds: Vec<World> = (0..n).map(|_| World::new(crate::sim::WorldSpec::flat())).collect::<Result<_, _>>()?;
    let t = Instant::now();
    worlds.par_iter_mut().for_each(|w| {
        let data = w.data_mut();
        for _ in 0..bare_steps {
            data.step();
        }
    });
    let bare = (n * bare_steps) as f64 / t.elapsed().as_secs_f64();

    // Rollout: policy forward + sampling + env steps (resets and randomisation as in training).
    let obs_dim = env.obs_dim();
    let mut obs = vec![0.0f32; n * obs_dim];
    let mut batch = Batch { sigma: ac.log_std.iter().map(|l| l.exp()).collect(), ..Default::default() };
    let (mut t_policy, mut t_env) = (0.0, 0.0);
    let t_roll = Instant::now();
    for _ in 0..args.steps {
        let a = Instant::now();
        env.observe(&mut obs);
        ac.normalize(&mut obs);
        let mu = ac.actor.predict(&obs, n);
        let values = ac.critic.predict(&obs, n);
        let (actions, logp) = sample_actions(&mu, &ac.log_std, &mut rng);
        t_policy += a.elapsed().as_secs_f64();
        let b = Instant::now();
        let (r, _, _) = env.step(&actions);
        t_env += b.elapsed().as_secs_f64();
        batch.obs.extend_from_slice(&obs);
        batch.actions.extend(actions);
        batch.logp.extend(logp);
        batch.mu.extend(mu);
        batch.values.extend(values);
        batch.returns.extend(r.iter().copied());
    }
    let rollout_s = t_roll.elapsed().as_secs_f64();
    batch.advantages = batch.returns.iter().zip(&batch.values).map(|(r, v)| r - v).collect();
    let samples = n * args.steps;
    let t_up = Instant::now();
    ppo.update(&mut ac, &batch, &mut rng);
    let update_s = t_up.elapsed().as_secs_f64();

    // Env alone, no resets: one task stepped with zero actions.
    let mut single = LocomotionTask::new(cfg.clone(), 0.0, 0.0)?;
    single.randomize = false;
    let mut terms = vec![0.0f32; single.term_names().len()];
    let mut r1 = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    single.reset(&mut r1);
    let t1 = Instant::now();
    let k = 500;
    for _ in 0..k {
        single.step(&[0.0; 12], &mut r1, &mut terms);
    }
    let one_env = k as f64 / t1.elapsed().as_secs_f64();

    println!("felis bench train — {} envs × {} steps = {} samples, {} threads", n, args.steps, samples, rayon::current_num_threads());
    println!("  bare mj_step, {n} worlds:           {:>9.0} physics steps/s  = {:>7.0} policy steps/s (÷{})", bare, bare / go2::POLICY_DECIMATION as f64, go2::POLICY_DECIMATION);
    println!("  env, 1 world, no resets:           {:>9.0} policy steps/s  (one core)", one_env);
    println!("  rollout, {n} envs (resets, DR):     {:>9.0} policy steps/s  = {:.0}% of bare  ({:.2} s: policy {:.2} s, env {:.2} s)", samples as f64 / rollout_s, 100.0 * (samples as f64 / rollout_s) / (bare / go2::POLICY_DECIMATION as f64), rollout_s, t_policy, t_env);
    println!("  PPO update ({} epochs × {} minibatches): {:.2} s  = {:.0} samples/s (issue's burn figure: ~3.0 s for 24,576)", cfg.common.ppo.num_learning_epochs, cfg.common.ppo.num_mini_batches, update_s, samples as f64 / update_s);
    println!("  iteration: {:.2} s  → {:.0} env steps/s end to end", rollout_s + update_s, samples as f64 / (rollout_s + update_s));
    Ok(())
}
