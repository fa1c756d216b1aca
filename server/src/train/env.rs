//! Training environments: a `Task` is one robot's MDP (observe, step with reward terms, reset), and
//! `VecEnv` steps many of them in parallel with rayon, resetting each one when its episode ends.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// What one step of a task returns.
#[derive(Debug, Clone, Default)]
pub struct StepResult {
    /// Weighted, dt-scaled reward.
    pub reward: f32,
    /// The episode ended by failure (no bootstrapping).
    pub terminated: bool,
    /// The episode ran out of time (bootstrapped).
    pub timeout: bool,
}

impl StepResult {
    /// A refused action (NaN, wrong length): no reward, the episode ends as a failure.
    pub const REFUSED: Self = Self { reward: 0.0, terminated: true, timeout: false };
}

/// One environment instance.
pub trait Task: Send {
    /// Observation width.
    fn obs_dim(&self) -> usize;
    /// Action width.
    fn act_dim(&self) -> usize;
    /// Names of the reward terms, in the order `step` writes them.
    fn term_names(&self) -> Vec<&'static str>;
    /// Starts a new episode.
    fn reset(&mut self, rng: &mut ChaCha8Rng);
    /// Writes the observation into `out` (`obs_dim` numbers).
    fn observe(&self, out: &mut [f32]);
    /// Width of the privileged observations only the critic sees (0: none).
    fn privileged_dim(&self) -> usize {
        0
    }
    /// Writes the privileged observations into `out` (`privileged_dim` numbers).
    fn observe_privileged(&self, _out: &mut [f32]) {}
    /// Applies an action for one policy step; writes each term's weighted, dt-scaled value.
    fn step(&mut self, action: &[f32], rng: &mut ChaCha8Rng, terms: &mut [f32]) -> StepResult;
}

/// Episode statistics of finished episodes since the last `take_stats`.
#[derive(Debug, Clone, Default)]
pub struct EpisodeStats {
    /// Finished episodes.
    pub episodes: usize,
    /// Sum of their returns.
    pub return_sum: f64,
    /// Sum of their lengths (steps).
    pub length_sum: f64,
    /// Sum per reward term of those episodes (each term's share of an episode's return).
    pub term_sums: Vec<f64>,
    /// Of them, terminated by failure.
    pub terminated: usize,
    /// Env steps taken since the last `take_stats`, finished episodes or not.
    pub steps: usize,
    /// Sum per reward term over those steps: divided by `steps`, each term's mean per step, which
    /// does not depend on which episodes happened to end (less noisy than `term_sums`).
    pub step_term_sums: Vec<f64>,
}

impl EpisodeStats {
    fn empty(n_terms: usize) -> Self {
        Self { term_sums: vec![0.0; n_terms], step_term_sums: vec![0.0; n_terms], ..Default::default() }
    }

    /// Each term's mean per finished episode (NaN when none finished).
    pub fn term_means_per_episode(&self) -> Vec<f64> {
        self.term_sums.iter().map(|s| if self.episodes > 0 { s / self.episodes as f64 } else { f64::NAN }).collect()
    }

    /// Each term's mean per env step (NaN before any step).
    pub fn term_means_per_step(&self) -> Vec<f64> {
        self.step_term_sums.iter().map(|s| if self.steps > 0 { s / self.steps as f64 } else { f64::NAN }).collect()
    }
}

/// An episode that ended this step: its return, length (steps) and per-term sums.
type Finished = (f64, usize, Vec<f64>);

struct Slot<T> {
    task: T,
    rng: ChaCha8Rng,
    ep_return: f64,
    ep_len: usize,
    ep_terms: Vec<f64>,
}

/// Many tasks stepped together.
pub struct VecEnv<T: Task> {
    slots: Vec<Slot<T>>,
    obs_dim: usize,
    priv_dim: usize,
    act_dim: usize,
    n_terms: usize,
    stats: EpisodeStats,
}

impl<T: Task> VecEnv<T> {
    /// Wraps tasks; env `i` draws from a stream seeded by `seed` and `i`.
    pub fn new(tasks: Vec<T>, seed: u64) -> Self {
        let obs_dim = tasks[0].obs_dim();
        let priv_dim = tasks[0].privileged_dim();
        let act_dim = tasks[0].act_dim();
        let n_terms = tasks[0].term_names().len();
        let mut slots: Vec<Slot<T>> = tasks
            .into_iter()
            .enumerate()
            .map(|(i, task)| Slot {
                task,
                rng: ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(i as u64)),
                ep_return: 0.0,
                ep_len: 0,
                ep_terms: vec![0.0; n_terms],
            })
            .collect();
        slots.par_iter_mut().for_each(|s| s.task.reset(&mut s.rng));
        Self { slots, obs_dim, priv_dim, act_dim, n_terms, stats: EpisodeStats::empty(n_terms) }
    }

    /// Number of envs.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Observation width.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action width.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// Privileged observation width (the critic's extra input).
    pub fn privileged_dim(&self) -> usize {
        self.priv_dim
    }

    /// All privileged observations, `n × privileged_dim` (nothing when 0).
    pub fn observe_privileged(&self, out: &mut [f32]) {
        if self.priv_dim == 0 {
            return;
        }
        for (o, s) in out.chunks_exact_mut(self.priv_dim).zip(&self.slots) {
            s.task.observe_privileged(o);
        }
    }

    /// Reward term names.
    pub fn term_names(&self) -> Vec<&'static str> {
        self.slots[0].task.term_names()
    }

    /// All observations, `n × obs_dim`.
    pub fn observe(&self, out: &mut [f32]) {
        // Tasks keep their observation ready after each step: this is a copy, done serially.
        for (o, s) in out.chunks_exact_mut(self.obs_dim).zip(&self.slots) {
            s.task.observe(o);
        }
    }

    /// Steps every env with its action (`n × act_dim`); ended episodes are reset. Returns rewards,
    /// terminations and time-outs.
    pub fn step(&mut self, actions: &[f32]) -> (Vec<f32>, Vec<bool>, Vec<bool>) {
        let act_dim = self.act_dim;
        let n_terms = self.n_terms;
        let results: Vec<(StepResult, Vec<f32>, Option<Finished>)> = self
            .slots
            .par_iter_mut()
            .zip(actions.par_chunks_exact(act_dim))
            .map(|(s, a)| {
                let mut terms = vec![0.0f32; n_terms];
                let r = s.task.step(a, &mut s.rng, &mut terms);
                s.ep_return += r.reward as f64;
                s.ep_len += 1;
                for (acc, t) in s.ep_terms.iter_mut().zip(&terms) {
                    *acc += *t as f64;
                }
                let finished = if r.terminated || r.timeout {
                    let out = (s.ep_return, s.ep_len, std::mem::replace(&mut s.ep_terms, vec![0.0; n_terms]));
                    s.ep_return = 0.0;
                    s.ep_len = 0;
                    s.task.reset(&mut s.rng);
                    Some(out)
                } else {
                    None
                };
                (r, terms, finished)
            })
            .collect();
        let mut rewards = Vec::with_capacity(results.len());
        let mut terminated = Vec::with_capacity(results.len());
        let mut timeouts = Vec::with_capacity(results.len());
        for (r, step_terms, finished) in results {
            self.stats.steps += 1;
            for (acc, t) in self.stats.step_term_sums.iter_mut().zip(&step_terms) {
                *acc += *t as f64;
            }
            if let Some((ret, len, terms)) = finished {
                self.stats.episodes += 1;
                self.stats.return_sum += ret;
                self.stats.length_sum += len as f64;
                self.stats.terminated += usize::from(r.terminated);
                for (acc, t) in self.stats.term_sums.iter_mut().zip(terms) {
                    *acc += t;
                }
            }
            rewards.push(r.reward);
            terminated.push(r.terminated);
            timeouts.push(r.timeout && !r.terminated);
        }
        (rewards, terminated, timeouts)
    }

    /// Takes the episode statistics gathered so far.
    pub fn take_stats(&mut self) -> EpisodeStats {
        std::mem::replace(&mut self.stats, EpisodeStats::empty(self.n_terms))
    }

    /// The tasks (for evaluation).
    pub fn tasks(&self) -> impl Iterator<Item = &T> {
        self.slots.iter().map(|s| &s.task)
    }
}
