//! Training the paper's policies in Rust (paper III-A/B, IV-A, Table II): PPO as rsl_rl does it over
//! vectorised MuJoCo worlds, each reward a table of named terms (`terms`) weighed by name from TOML, ONNX
//! export.

pub mod config;
pub mod env;
pub mod export;
pub mod gae;
pub mod legged;
pub mod locomotion;
pub mod mlp;
pub mod navigation;
pub mod normalizer;
pub mod pedipulation;
pub mod ppo;
pub mod rewards;
pub mod runner;
pub mod terms;

#[cfg(test)]
mod tests {
    use super::env::{StepResult, Task, VecEnv};
    use super::ppo::PpoConfig;
    use super::runner::{train, RunOptions};
    use rand::Rng;
    use rand_chacha::ChaCha8Rng;

    /// A point on a line that must move to a target given in its observation.
    struct Reach {
        x: f32,
        target: f32,
        t: usize,
    }

    impl Task for Reach {
        fn obs_dim(&self) -> usize {
            2
        }
        fn act_dim(&self) -> usize {
            1
        }
        fn term_names(&self) -> Vec<&'static str> {
            vec!["distance"]
        }
        fn reset(&mut self, rng: &mut ChaCha8Rng) {
            self.x = 0.0;
            self.target = rng.random_range(-1.0..1.0);
            self.t = 0;
        }
        fn observe(&self, out: &mut [f32]) {
            out.copy_from_slice(&[self.x, self.target]);
        }
        fn step(&mut self, a: &[f32], _rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult {
            self.x += 0.1 * a[0].clamp(-1.0, 1.0);
            self.t += 1;
            let r = -(self.x - self.target).abs();
            terms[0] = r;
            StepResult { reward: r, terminated: false, timeout: self.t >= 20 }
        }
    }

    /// `Reach` whose critic also sees the target's square (a privileged observation).
    struct PrivilegedReach(Reach);

    impl Task for PrivilegedReach {
        fn obs_dim(&self) -> usize {
            self.0.obs_dim()
        }
        fn act_dim(&self) -> usize {
            self.0.act_dim()
        }
        fn term_names(&self) -> Vec<&'static str> {
            self.0.term_names()
        }
        fn reset(&mut self, rng: &mut ChaCha8Rng) {
            self.0.reset(rng)
        }
        fn observe(&self, out: &mut [f32]) {
            self.0.observe(out)
        }
        fn privileged_dim(&self) -> usize {
            1
        }
        fn observe_privileged(&self, out: &mut [f32]) {
            out[0] = self.0.target * self.0.target;
        }
        fn step(&mut self, a: &[f32], rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult {
            self.0.step(a, rng, terms)
        }
    }

    #[test]
    fn a_checkpoint_resumed_with_privileged_observations_gets_a_fresh_critic_that_trains_alone_first() {
        use super::runner::Checkpoint;
        let dir = std::env::temp_dir().join(format!("felis-privileged-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let reach = || Reach { x: 0.0, target: 0.0, t: 0 };
        let opts = |iterations, resume, warmup| RunOptions { out_dir: dir.clone(), iterations, steps_per_env: 5, seed: 3, save_every: 1, resume, progress: false, doc: "privileged".into(), critic_warmup_iterations: warmup };
        let cfg = PpoConfig { hidden: vec![8], ..Default::default() };
        let load = || serde_json::from_str::<Checkpoint>(&std::fs::read_to_string(dir.join("checkpoint.json")).unwrap()).unwrap();
        let actor = |ck: &Checkpoint| serde_json::to_value((&ck.ac.actor, &ck.ac.log_std)).unwrap();
        train(&mut VecEnv::new((0..8).map(|_| reach()).collect(), 3), cfg.clone(), &opts(2, None, 0)).unwrap();
        let symmetric = load();
        assert_eq!((symmetric.ac.priv_dim(), symmetric.ac.critic.n_in()), (0, 2));
        // Two warm-up iterations: the critic now takes obs + 1 and the actor is as it was.
        let mut env = VecEnv::new((0..8).map(|_| PrivilegedReach(reach())).collect(), 3);
        train(&mut env, cfg.clone(), &opts(4, Some(dir.join("checkpoint.json")), 2)).unwrap();
        let warmed = load();
        assert_eq!((warmed.iteration, warmed.ac.priv_dim(), warmed.ac.critic.n_in()), (4, 1, 3));
        assert_eq!(actor(&warmed), actor(&symmetric), "the actor does not move while the fresh critic warms up");
        assert!(warmed.ac.priv_norm.as_ref().is_some_and(|n| n.count > 1.0), "the privileged statistics are gathered");
        // Resumed again with the same privileged width: no new critic, no warm-up, the actor trains.
        train(&mut env, cfg, &opts(5, Some(dir.join("checkpoint.json")), 2)).unwrap();
        let trained = load();
        assert_eq!(trained.ac.critic.n_in(), 3);
        assert_ne!(actor(&trained), actor(&symmetric), "after the warm-up the actor trains");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Earns its step number as its one term (1, 2, 3), then ends: 3 steps an episode.
    struct Count {
        t: usize,
    }

    impl Task for Count {
        fn obs_dim(&self) -> usize {
            1
        }
        fn act_dim(&self) -> usize {
            1
        }
        fn term_names(&self) -> Vec<&'static str> {
            vec!["count"]
        }
        fn reset(&mut self, _rng: &mut ChaCha8Rng) {
            self.t = 0;
        }
        fn observe(&self, out: &mut [f32]) {
            out[0] = self.t as f32;
        }
        fn step(&mut self, _a: &[f32], _rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult {
            self.t += 1;
            terms[0] = self.t as f32;
            StepResult { reward: terms[0], terminated: false, timeout: self.t >= 3 }
        }
    }

    #[test]
    fn term_means_per_episode_count_finished_episodes_and_per_step_count_every_step() {
        let mut env = VecEnv::new(vec![Count { t: 0 }, Count { t: 0 }], 1);
        // 4 steps per env: each env ends one episode (1 + 2 + 3 = 6) and is one step into the next (1).
        for _ in 0..4 {
            env.step(&[0.0, 0.0]);
        }
        let s = env.take_stats();
        assert_eq!((s.episodes, s.steps), (2, 8));
        assert_eq!(s.term_means_per_episode(), vec![6.0]);
        assert_eq!(s.term_means_per_step(), vec![(6.0 + 1.0) / 4.0]);
        // Taken: the next stats start empty.
        let s = env.take_stats();
        assert!(s.term_means_per_episode()[0].is_nan() && s.term_means_per_step()[0].is_nan());
    }

    #[test]
    fn a_resumed_run_keeps_a_log_of_another_layout_beside_and_starts_a_new_one() {
        let dir = std::env::temp_dir().join(format!("felis-log-layout-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let tasks = (0..8).map(|_| Reach { x: 0.0, target: 0.0, t: 0 }).collect();
        let mut env = VecEnv::new(tasks, 3);
        let opts = |iterations, resume| RunOptions { out_dir: dir.clone(), iterations, steps_per_env: 5, seed: 3, save_every: 1, resume, progress: false, doc: "layout".into(), critic_warmup_iterations: 0 };
        let cfg = PpoConfig { hidden: vec![8], ..Default::default() };
        train(&mut env, cfg.clone(), &opts(2, None)).unwrap();
        // Same layout: appended.
        train(&mut env, cfg.clone(), &opts(3, Some(dir.join("checkpoint.json")))).unwrap();
        let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
        assert_eq!(log.lines().count(), 1 + 3, "{log}");
        assert!(log.lines().next().unwrap().ends_with("reward/distance,step/distance"));
        // An older layout (no step/ columns): kept as it was, a new log for the resumed iterations.
        let old = "iteration,env_steps,reward/distance\n1,40,-0.5\n";
        std::fs::write(dir.join("log.csv"), old).unwrap();
        train(&mut env, cfg, &opts(4, Some(dir.join("checkpoint.json")))).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("log-upto-00003.csv")).unwrap(), old);
        let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
        assert_eq!(log.lines().count(), 2, "{log}");
        assert!(log.lines().nth(1).unwrap().starts_with("4,"), "{log}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn smoke_training_improves_the_return_of_a_trivial_task() {
        let tasks = (0..64).map(|_| Reach { x: 0.0, target: 0.0, t: 0 }).collect();
        let mut env = VecEnv::new(tasks, 3);
        let dir = std::env::temp_dir().join(format!("felis-smoke-{}", std::process::id()));
        let opts = |iterations| RunOptions { out_dir: dir.clone(), iterations, steps_per_env: 20, seed: 3, save_every: 1000, resume: None, progress: false, doc: "smoke".into(), critic_warmup_iterations: 0 };
        let cfg = PpoConfig { hidden: vec![32, 32], init_noise_std: 0.5, ..Default::default() };
        let (_, first) = train(&mut env, cfg.clone(), &opts(2)).unwrap();
        let (_, later) = train(&mut env, cfg, &opts(40)).unwrap();
        assert!(later.last_mean_return > first.last_mean_return + 1.0, "return {} → {}", first.last_mean_return, later.last_mean_return);
        let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
        assert!(log.lines().next().unwrap().contains("reward/distance"));
        assert!(dir.join("policy.onnx").exists() && dir.join("checkpoint.json").exists());
        assert!(dir.join("snapshots/policy-00040.onnx").exists(), "the last checkpoint's actor is kept under snapshots/");
    }
}

/// The configs in the assets against the tasks that read them.
#[cfg(test)]
mod config_tests {
    use super::config::{load_toml, RewardWeights};

    /// The shipped configs and the run configs kept beside the policy cards weigh exactly their
    /// task's terms, so each of them still trains as written.
    #[test]
    fn every_config_in_the_assets_weighs_exactly_its_tasks_terms() {
        use crate::train::terms::names;
        let assets = crate::sim::scenario::assets_dir();
        let tasks = [
            ("locomotion", names(crate::train::locomotion::TERMS)),
            ("navigation", names(crate::train::navigation::TERMS)),
            ("pedipulation", names(crate::train::pedipulation::TERMS)),
        ];
        let mut checked = 0;
        for (task, terms) in &tasks {
            let mut files = vec![assets.join(format!("train/{task}.toml"))];
            for entry in std::fs::read_dir(assets.join("policies/training").join(task)).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().is_some_and(|e| e == "toml") {
                    files.push(path);
                }
            }
            for path in files {
                let table: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
                let Some(rewards) = table.get("rewards") else { continue };
                let weights: RewardWeights = rewards.clone().try_into().unwrap();
                weights.resolve(terms).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                checked += 1;
            }
        }
        assert!(checked > 3, "only {checked} configs found");
    }

    #[test]
    fn the_shared_keys_take_each_tasks_defaults_and_unknown_keys_are_still_refused() {
        use crate::train::{locomotion::LocomotionConfig, navigation::NavigationConfig, pedipulation::PedipulationConfig};
        let loco: LocomotionConfig = toml::from_str("[env]\nlin_vel_x = [-0.5, 0.5]\n[rewards]\n").unwrap();
        let r = &loco.env.rollout;
        assert_eq!((r.num_envs, r.episode_s, r.slopes_deg.len(), r.obs_noise, loco.env.lin_vel_x), (1024, 20.0, 6, true, [-0.5, 0.5]));
        let nav: NavigationConfig = toml::from_str("[rewards]\nis_terminated = -1.0\n").unwrap();
        assert_eq!((nav.env.rollout.num_envs, nav.env.rollout.episode_s, nav.common.rewards.0.len()), (256, 10.0, 1));
        let pedi: PedipulationConfig = toml::from_str("[env]\nnum_envs = 7\nobs_noise = false\n[rewards]\n[ppo]\ngamma = 0.9\n").unwrap();
        let r = &pedi.env.rollout;
        assert_eq!((r.num_envs, r.steps_per_env, r.episode_s, r.obs_noise, pedi.common.ppo.gamma), (7, 24, 12.0, false, 0.9));
        assert_eq!(pedi.common.train.iterations, super::config::TrainSection::default().iterations);
        for text in ["[env]\nnum_env = 7\n[rewards]\n", "[rewards]\n[ppo_]\n", "[rewards]\n[ppo]\ngama = 0.9\n"] {
            let err = toml::from_str::<PedipulationConfig>(text).unwrap_err();
            assert!(err.message().contains("unknown field"), "{text}: {err}");
        }
        let err = toml::from_str::<PedipulationConfig>("[env]\n").unwrap_err();
        assert!(err.message().contains("missing field `rewards`"), "{err}");
    }

    #[test]
    fn shipped_locomotion_config_parses() {
        let path = crate::sim::scenario::assets_dir().join("train/locomotion.toml");
        let cfg: super::locomotion::LocomotionConfig = load_toml(&path).unwrap();
        cfg.common.rewards.resolve(&crate::train::terms::names(super::locomotion::TERMS)).unwrap();
        assert_eq!(cfg.common.ppo.num_mini_batches, 4);
    }
}
