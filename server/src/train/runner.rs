//! The training loop shared by every policy (rsl_rl's OnPolicyRunner): rollout → GAE → PPO update →
//! log → checkpoint, with a CSV log per run, an indicatif progress bar, resume, and a NaN guard.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::env::{Task, VecEnv};
use super::export::export_actor;
use super::gae::compute_gae;
use super::ppo::{sample_actions, ActorCritic, Batch, Ppo, PpoConfig};

/// Errors of a training run.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// The networks or losses became NaN.
    #[error("training diverged at iteration {iteration} (non-finite {what}); the last good checkpoint is {checkpoint}")]
    Diverged {
        /// Iteration.
        iteration: usize,
        /// What went non-finite.
        what: &'static str,
        /// Last good checkpoint.
        checkpoint: String,
    },
    /// File I/O.
    #[error("{0}")]
    Io(String),
}

/// A saved run.
#[derive(Serialize, Deserialize)]
pub struct Checkpoint {
    /// Networks.
    pub ac: ActorCritic,
    /// Optimiser.
    pub ppo: Ppo,
    /// Iterations done.
    pub iteration: usize,
    /// Env steps done.
    pub env_steps: u64,
    /// Wall seconds spent so far.
    pub wall_s: f64,
}

/// How to run.
pub struct RunOptions {
    /// Folder for log.csv, checkpoint.json, policy.onnx and snapshots/policy-NNNNN.onnx (one per checkpoint).
    pub out_dir: PathBuf,
    /// Total iterations.
    pub iterations: usize,
    /// Rollout length per env.
    pub steps_per_env: usize,
    /// Seed.
    pub seed: u64,
    /// Checkpoint period, iterations.
    pub save_every: usize,
    /// Resume from this checkpoint.
    pub resume: Option<PathBuf>,
    /// Show a progress bar.
    pub progress: bool,
    /// Doc string for the exported ONNX.
    pub doc: String,
    /// When a resumed checkpoint's critic does not take this env's privileged observations, it is
    /// replaced by a fresh one that alone trains for this many iterations before the actor does.
    pub critic_warmup_iterations: usize,
}

/// What a run achieved.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// Iterations done.
    pub iterations: usize,
    /// Env steps done.
    pub env_steps: u64,
    /// Wall seconds.
    pub wall_s: f64,
    /// Mean episode return over the last iteration's finished episodes.
    pub last_mean_return: f64,
}

fn io(e: impl std::fmt::Display) -> TrainError {
    TrainError::Io(e.to_string())
}

/// The training log's columns: run figures, then per reward term its mean per finished episode
/// (`reward/NAME`, as Isaac Lab's episode sums) and its mean per env step of the iteration
/// (`step/NAME`, every step counted, so it does not swing with which episodes ended).
fn log_header(terms: &[&str]) -> String {
    let mut header = ["iteration", "env_steps", "wall_s", "steps_per_s", "rollout_s", "update_s", "mean_step_reward", "episodes", "mean_return", "mean_episode_length", "termination_rate", "policy_loss", "value_loss", "entropy", "approx_kl", "clipfrac", "learning_rate", "action_std"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    header.extend(terms.iter().map(|t| format!("reward/{t}")));
    header.extend(terms.iter().map(|t| format!("step/{t}")));
    header.join(",")
}

/// Whether a resumed run appends to the log already in its folder: yes when its columns are this
/// run's. Otherwise (an older layout, other reward terms) that log is kept beside as
/// `log-upto-NNNNN.csv` and a new one starts, so no file mixes two layouts.
fn log_continues(log_path: &Path, header: &str, iteration: usize) -> Result<bool, TrainError> {
    let mut first = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(std::fs::File::open(log_path).map_err(io)?), &mut first).map_err(io)?;
    if first.trim_end_matches(['\n', '\r']) == header {
        return Ok(true);
    }
    let kept = log_path.with_file_name(format!("log-upto-{iteration:05}.csv"));
    std::fs::rename(log_path, &kept).map_err(io)?;
    tracing::warn!(kept = %kept.display(), "the folder's log has other columns: kept beside, a new log starts");
    Ok(false)
}

/// Trains `env` with PPO.
pub fn train<T: Task>(env: &mut VecEnv<T>, ppo_cfg: PpoConfig, opts: &RunOptions) -> Result<(ActorCritic, RunSummary), TrainError> {
    std::fs::create_dir_all(&opts.out_dir).map_err(io)?;
    if std::env::var_os("MATMUL_NUM_THREADS").is_none() {
        // matrixmultiply defaults to the physical core count, which VMs under-report; use them all.
        // SAFETY: set before any other thread of this process reads the environment.
        unsafe { std::env::set_var("MATMUL_NUM_THREADS", rayon::current_num_threads().to_string()) };
    }
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let (n, obs_dim, priv_dim, act_dim) = (env.len(), env.obs_dim(), env.privileged_dim(), env.act_dim());
    let mut critic_warmup = 0;
    let (mut ac, mut ppo, mut start, mut env_steps, wall0) = match &opts.resume {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| TrainError::Io(format!("{}: {e}", path.display())))?;
            let ck: Checkpoint = serde_json::from_str(&text).map_err(|e| TrainError::Io(format!("{}: {e}", path.display())))?;
            if ck.ac.priv_dim() == priv_dim {
                (ck.ac, ck.ppo, ck.iteration, ck.env_steps, ck.wall_s)
            } else {
                tracing::info!(from = ck.ac.priv_dim(), to = priv_dim, warmup = opts.critic_warmup_iterations, "the checkpoint's critic takes other privileged observations: a fresh critic, trained alone first");
                critic_warmup = opts.critic_warmup_iterations;
                let ac = ck.ac.with_new_critic(priv_dim, &ck.ppo.cfg, &mut rng);
                let mut ppo = Ppo::new(ck.ppo.cfg.clone(), &ac);
                ppo.learning_rate = ck.ppo.learning_rate;
                (ac, ppo, ck.iteration, ck.env_steps, ck.wall_s)
            }
        }
        None => {
            let ac = ActorCritic::with_privileged(obs_dim, priv_dim, act_dim, &ppo_cfg, &mut rng);
            let ppo = Ppo::new(ppo_cfg.clone(), &ac);
            (ac, ppo, 0, 0, 0.0)
        }
    };
    let log_path = opts.out_dir.join("log.csv");
    let header = log_header(&env.term_names());
    let fresh_log = opts.resume.is_none() || !log_path.exists() || !log_continues(&log_path, &header, start)?;
    let mut log = std::fs::OpenOptions::new().create(true).append(!fresh_log).write(true).truncate(fresh_log).open(&log_path).map_err(io)?;
    if fresh_log {
        writeln!(log, "{header}").map_err(io)?;
    }
    let checkpoint_path = opts.out_dir.join("checkpoint.json");
    let bar = opts.progress.then(|| {
        let bar = indicatif::ProgressBar::new(opts.iterations as u64);
        bar.set_style(indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} it  {msg}").expect("valid template"));
        bar.set_position(start as u64);
        bar
    });
    let started = Instant::now();
    let t = opts.steps_per_env;
    let mut obs = vec![0.0f32; n * obs_dim];
    let mut raw_all = Vec::with_capacity(t * n * obs_dim);
    let mut priv_obs = vec![0.0f32; n * priv_dim];
    let mut raw_priv_all = Vec::with_capacity(t * n * priv_dim);
    let mut last_mean_return = f64::NAN;
    let gamma = ppo.cfg.gamma;
    while start < opts.iterations {
        let it_start = Instant::now();
        let mut batch = Batch { sigma: ac.log_std.iter().map(|l| l.exp()).collect(), ..Default::default() };
        let mut rewards = Vec::with_capacity(t * n);
        let mut dones = Vec::with_capacity(t * n);
        raw_all.clear();
        raw_priv_all.clear();
        for _ in 0..t {
            env.observe(&mut obs);
            env.observe_privileged(&mut priv_obs);
            raw_all.extend_from_slice(&obs);
            raw_priv_all.extend_from_slice(&priv_obs);
            ac.normalize(&mut obs);
            let mu = ac.actor.predict(&obs, n);
            let critic_obs = ac.critic_input(&obs, &priv_obs, n);
            let values = ac.critic.predict(&critic_obs, n);
            let (actions, logp) = sample_actions(&mu, &ac.log_std, &mut rng);
            let (r, terminated, timeouts) = env.step(&actions);
            for e in 0..n {
                // Time-outs are bootstrapped with γ V(s) (rsl_rl).
                rewards.push(r[e] + if timeouts[e] { gamma * values[e] } else { 0.0 });
                dones.push(terminated[e] || timeouts[e]);
            }
            batch.obs.extend_from_slice(&obs);
            if priv_dim > 0 {
                batch.critic_obs.extend_from_slice(&critic_obs);
            }
            batch.actions.extend(actions);
            batch.logp.extend(logp);
            batch.mu.extend(mu);
            batch.values.extend(values);
        }
        env.observe(&mut obs);
        env.observe_privileged(&mut priv_obs);
        ac.normalize(&mut obs);
        let last_values = ac.critic.predict(&ac.critic_input(&obs, &priv_obs, n), n);
        let (adv, ret) = compute_gae(&rewards, &batch.values, &dones, &last_values, n, ppo.cfg.gamma, ppo.cfg.lam);
        batch.advantages = adv;
        batch.returns = ret;
        let rollout_s = it_start.elapsed().as_secs_f64();
        let up_start = Instant::now();
        let stats = ppo.update_with(&mut ac, &batch, &mut rng, critic_warmup == 0);
        critic_warmup = critic_warmup.saturating_sub(1);
        if ac.normalize_obs {
            ac.norm.update(&raw_all, t * n);
            if let Some(norm) = &mut ac.priv_norm {
                norm.update(&raw_priv_all, t * n);
            }
        }
        let update_s = up_start.elapsed().as_secs_f64();
        start += 1;
        env_steps += (t * n) as u64;
        if !ac.is_finite() || !stats.value_loss.is_finite() || !stats.policy_loss.is_finite() {
            return Err(TrainError::Diverged {
                iteration: start,
                what: if ac.is_finite() { "loss" } else { "weights" },
                checkpoint: checkpoint_path.display().to_string(),
            });
        }
        let ep = env.take_stats();
        let episodes = ep.episodes.max(1) as f64;
        last_mean_return = if ep.episodes > 0 { ep.return_sum / episodes } else { last_mean_return };
        let wall = wall0 + started.elapsed().as_secs_f64();
        let mean_step_reward = rewards.iter().map(|&r| r as f64).sum::<f64>() / rewards.len() as f64;
        let mut row = vec![
            start.to_string(),
            env_steps.to_string(),
            format!("{wall:.1}"),
            format!("{:.0}", (t * n) as f64 / it_start.elapsed().as_secs_f64()),
            format!("{rollout_s:.3}"),
            format!("{update_s:.3}"),
            format!("{mean_step_reward:.5}"),
            ep.episodes.to_string(),
            format!("{:.4}", if ep.episodes > 0 { ep.return_sum / episodes } else { f64::NAN }),
            format!("{:.1}", if ep.episodes > 0 { ep.length_sum / episodes } else { f64::NAN }),
            format!("{:.4}", if ep.episodes > 0 { ep.terminated as f64 / episodes } else { f64::NAN }),
            format!("{:.5}", stats.policy_loss),
            format!("{:.5}", stats.value_loss),
            format!("{:.4}", stats.entropy),
            format!("{:.5}", stats.approx_kl),
            format!("{:.4}", stats.clipfrac),
            format!("{:.2e}", stats.learning_rate),
            format!("{:.4}", stats.action_std),
        ];
        row.extend(ep.term_means_per_episode().iter().map(|m| format!("{m:.5}")));
        row.extend(ep.term_means_per_step().iter().map(|m| format!("{m:.7}")));
        writeln!(log, "{}", row.join(",")).map_err(io)?;
        if let Some(bar) = &bar {
            bar.set_position(start as u64);
            bar.set_message(format!("return {last_mean_return:.3}  len {:.0}  {:.0} steps/s", ep.length_sum / episodes, (t * n) as f64 / it_start.elapsed().as_secs_f64()));
        }
        if start % opts.save_every.max(1) == 0 || start == opts.iterations {
            log.flush().map_err(io)?;
            save_checkpoint(&checkpoint_path, &ac, &ppo, start, env_steps, wall)?;
            export_actor(&ac, &opts.out_dir.join("policy.onnx"), &opts.doc).map_err(io)?;
            // Every checkpoint's actor is kept, so that a policy can be chosen on evaluations after the run.
            let snapshots = opts.out_dir.join("snapshots");
            std::fs::create_dir_all(&snapshots).map_err(io)?;
            std::fs::copy(opts.out_dir.join("policy.onnx"), snapshots.join(format!("policy-{start:05}.onnx"))).map_err(io)?;
        }
    }
    if let Some(bar) = bar {
        bar.finish();
    }
    let wall_s = wall0 + started.elapsed().as_secs_f64();
    Ok((ac, RunSummary { iterations: start, env_steps, wall_s, last_mean_return }))
}

fn save_checkpoint(path: &Path, ac: &ActorCritic, ppo: &Ppo, iteration: usize, env_steps: u64, wall_s: f64) -> Result<(), TrainError> {
    let ck = Checkpoint { ac: ac.clone(), ppo: ppo.clone(), iteration, env_steps, wall_s };
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, serde_json::to_vec(&ck).map_err(io)?).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}
