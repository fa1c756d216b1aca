//! `felis train locomotion|pedipulation|navigation`: trains a policy in the background-friendly way (CSV log,
//! checkpoints, resume, a progress bar) and, with `--ship`, installs it as the shipped policy.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{bail, Context, Result};
use rand::SeedableRng;

use crate::sim::scenario::assets_dir;
use crate::train::config::{load_toml, TrainSection};
use crate::train::env::{Task, VecEnv};
use crate::train::locomotion::{LocomotionConfig, LocomotionTask};
use crate::train::pedipulation::{PedipulationConfig, PedipulationTask};
use crate::train::ppo::PpoConfig;
use crate::train::runner::{train, RunOptions};
use crate::train::terms::WeightedTerms;

/// Which policy to train.
#[derive(clap::Subcommand)]
pub enum TrainTarget {
    /// The 49-D velocity-tracking locomotion policy (paper III-A).
    Locomotion(Args),
    /// The 53-D front-right-foot target-tracking pedipulation policy (paper III-A).
    Pedipulation(Args),
    /// The 10-D pose-reaching navigation policy over the frozen locomotion policy (paper III-A).
    Navigation(Args),
}

/// Options of a training run.
#[derive(clap::Args)]
pub struct Args {
    /// Training config (TOML).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output folder for log.csv, checkpoint.json, policy.onnx.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override `[train] iterations`.
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Override `[train] seed`.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override `[env] num_envs`.
    #[arg(long)]
    pub num_envs: Option<usize>,
    /// Resume from the run's checkpoint.json.
    #[arg(long)]
    pub resume: bool,
    /// Copy the final policy over the shipped one in assets/policies (never done otherwise).
    #[arg(long)]
    pub ship: bool,
    /// No progress bar (logs only).
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `felis train ...`.
pub fn run(target: TrainTarget) -> Result<()> {
    match target {
        TrainTarget::Locomotion(args) => locomotion(args),
        TrainTarget::Pedipulation(args) => pedipulation(args),
        TrainTarget::Navigation(args) => navigation(args),
    }
}

fn locomotion(args: Args) -> Result<()> {
    let config_path = args.config.clone().unwrap_or_else(|| assets_dir().join("train/locomotion.toml"));
    let mut cfg: LocomotionConfig = load_toml(&config_path).map_err(anyhow::Error::msg)?;
    WeightedTerms::new(crate::train::locomotion::TERMS, &cfg.common.rewards).map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    if let Some(n) = args.num_envs {
        cfg.env.rollout.num_envs = n;
    }
    let cfg = Arc::new(cfg);
    let doc = "Felis locomotion policy: obs 49 (paper layout) -> actions 12, Isaac Lab joint order";
    let job = Job { name: "locomotion", config_path, train: cfg.common.train.clone(), ppo: cfg.common.ppo.clone(), steps_per_env: cfg.env.rollout.steps_per_env, doc };
    job.run(&args, |seed| {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        LocomotionTask::make_all(&cfg, cfg.env.rollout.num_envs, &mut rng)
    })
}

fn pedipulation(args: Args) -> Result<()> {
    let config_path = args.config.clone().unwrap_or_else(|| assets_dir().join("train/pedipulation.toml"));
    let mut cfg: PedipulationConfig = load_toml(&config_path).map_err(anyhow::Error::msg)?;
    WeightedTerms::new(crate::train::pedipulation::TERMS, &cfg.common.rewards).map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    cfg.env.validate().map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    if let Some(n) = args.num_envs {
        cfg.env.rollout.num_envs = n;
    }
    let cfg = Arc::new(cfg);
    let doc = "Felis pedipulation policy: obs 53 (paper layout, FR-foot target in the command frame) -> actions 12, Isaac Lab joint order";
    let job = Job { name: "pedipulation", config_path, train: cfg.common.train.clone(), ppo: cfg.common.ppo.clone(), steps_per_env: cfg.env.rollout.steps_per_env, doc };
    job.run(&args, |seed| {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        PedipulationTask::make_all(&cfg, cfg.env.rollout.num_envs, &mut rng)
    })
}

fn navigation(args: Args) -> Result<()> {
    use crate::train::navigation::{NavigationConfig, NavigationTask};
    let config_path = args.config.clone().unwrap_or_else(|| assets_dir().join("train/navigation.toml"));
    let mut cfg: NavigationConfig = load_toml(&config_path).map_err(anyhow::Error::msg)?;
    cfg.validate().map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    if let Some(n) = args.num_envs {
        cfg.env.rollout.num_envs = n;
    }
    let cfg = Arc::new(cfg);
    let doc = "Felis navigation policy: obs 10 (base lin vel, projected gravity, pose command x y z heading) -> actions 3 (velocity command = clip(0.25 a, +-1))";
    let job = Job { name: "navigation", config_path, train: cfg.common.train.clone(), ppo: cfg.common.ppo.clone(), steps_per_env: cfg.env.rollout.steps_per_env, doc };
    job.run(&args, |seed| {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        NavigationTask::make_all(&cfg, cfg.env.rollout.num_envs, &mut rng).map_err(|e| crate::sim::SimError::Model(e.to_string()))
    })
}

/// What every training command shares: the run folder, resume, the config copy, the runner, --ship.
struct Job {
    name: &'static str,
    config_path: PathBuf,
    train: TrainSection,
    ppo: PpoConfig,
    steps_per_env: usize,
    doc: &'static str,
}

impl Job {
    fn run<T: Task>(mut self, args: &Args, make_tasks: impl FnOnce(u64) -> Result<Vec<T>, crate::sim::SimError>) -> Result<()> {
        if let Some(s) = args.seed {
            self.train.seed = s;
        }
        let iterations = args.iterations.unwrap_or(self.train.iterations);
        let out = args.out.clone().unwrap_or_else(|| PathBuf::from(format!("runs/{}", self.name)));
        let resume = out.join("checkpoint.json");
        if args.resume && !resume.exists() {
            bail!("--resume: {} does not exist", resume.display());
        }
        if !args.resume && out.join("log.csv").exists() {
            bail!("{} already holds a run; pass --resume to continue it or --out for a new folder", out.display());
        }
        std::fs::create_dir_all(&out)?;
        std::fs::copy(&self.config_path, out.join("config.toml")).context("copying the config into the run folder")?;
        let seed = self.train.seed;
        let mut env = VecEnv::new(make_tasks(seed)?, seed);
        let opts = RunOptions {
            out_dir: out.clone(),
            iterations,
            steps_per_env: self.steps_per_env,
            seed,
            save_every: self.train.save_every,
            resume: args.resume.then_some(resume),
            progress: !args.quiet,
            doc: format!("{}; seed {seed}", self.doc),
            critic_warmup_iterations: self.train.critic_warmup_iterations,
        };
        let (_, summary) = train(&mut env, self.ppo, &opts)?;
        println!("{}", serde_json::to_string_pretty(&summary)?);
        if args.ship {
            let dest = assets_dir().join(format!("policies/{}.onnx", self.name));
            std::fs::copy(out.join("policy.onnx"), &dest)?;
            println!("installed {}", dest.display());
        }
        Ok(())
    }
}
