//! Training the paper's policies in Rust (paper III-A/B, IV-A, Table II): PPO as rsl_rl does it over
//! vectorised MuJoCo worlds, reward terms as named functions with weights in TOML, ONNX export.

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

    #[test]
    fn smoke_training_improves_the_return_of_a_trivial_task() {
        let tasks = (0..64).map(|_| Reach { x: 0.0, target: 0.0, t: 0 }).collect();
        let mut env = VecEnv::new(tasks, 3);
        let dir = std::env::temp_dir().join(format!("felis-smoke-{}", std::process::id()));
        let opts = |iterations| RunOptions { out_dir: dir.clone(), iterations, steps_per_env: 20, seed: 3, save_every: 1000, resume: None, progress: false, doc: "smoke".into() };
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
