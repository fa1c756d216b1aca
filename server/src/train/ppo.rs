//! PPO as rsl_rl does it (paper IV, Table II): Gaussian actor with a state-independent learned log-std,
//! separate critic, clipped surrogate, clipped value loss, entropy bonus, global gradient-norm clip and
//! the adaptive learning-rate schedule driven by the KL divergence to the rollout policy.
//!
//! Reads like CleanRL's ppo_continuous_action: `PpoConfig` (every hyperparameter, documented), the
//! `ActorCritic`, then `update` = epochs × minibatches of loss → gradient → clip → Adam.
//!
//! The critic may also see privileged observations that the actor does not (an asymmetric
//! actor-critic, as rsl_rl's separate "critic" observation group): simulator truth that the robot
//! cannot sense, such as where the rock is and how hard the foot presses on it. Only the actor is
//! exported, so the deployed contract does not change.

use rand::Rng;
use rand::seq::SliceRandom;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::mlp::{Adam, Grads, Mlp, Tape};
use super::normalizer::RunningNorm;

const LOG_2PI_HALF: f32 = 0.918_938_5; // ½ ln 2π

/// PPO hyperparameters (defaults: the paper's Table II).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PpoConfig {
    /// Initial learning rate.
    pub learning_rate: f32,
    /// "adaptive" (KL-driven, rsl_rl) or "fixed".
    pub schedule: String,
    /// Discount factor γ.
    pub gamma: f32,
    /// GAE parameter λ.
    pub lam: f32,
    /// Surrogate and value clip ε.
    pub clip_param: f32,
    /// Entropy coefficient.
    pub entropy_coef: f32,
    /// Value loss coefficient.
    pub value_loss_coef: f32,
    /// Target KL of the adaptive schedule.
    pub desired_kl: f32,
    /// Passes over each rollout.
    pub num_learning_epochs: usize,
    /// Minibatches per pass.
    pub num_mini_batches: usize,
    /// Global gradient-norm clip.
    pub max_grad_norm: f32,
    /// Hidden layer widths of actor and critic.
    pub hidden: Vec<usize>,
    /// Initial action standard deviation.
    pub init_noise_std: f32,
    /// Normalise observations with running statistics (folded into the exported actor).
    pub normalize_obs: bool,
}

impl Default for PpoConfig {
    fn default() -> Self {
        Self {
            learning_rate: 1e-3,
            schedule: "adaptive".into(),
            gamma: 0.99,
            lam: 0.95,
            clip_param: 0.2,
            entropy_coef: 0.005,
            value_loss_coef: 1.0,
            desired_kl: 0.01,
            num_learning_epochs: 5,
            num_mini_batches: 4,
            max_grad_norm: 1.0,
            hidden: vec![128, 128, 128],
            init_noise_std: 1.0,
            normalize_obs: true,
        }
    }
}

/// Actor, critic, action log-std and the observation statistics.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ActorCritic {
    /// Mean action from normalised observations.
    pub actor: Mlp,
    /// Value from normalised observations, followed by the normalised privileged ones if any.
    pub critic: Mlp,
    /// Log standard deviation per action.
    pub log_std: Vec<f32>,
    /// Observation statistics.
    pub norm: RunningNorm,
    /// Whether `norm` is applied.
    pub normalize_obs: bool,
    /// Statistics of the critic's privileged observations (`None`: a symmetric critic, as in a
    /// checkpoint without the field).
    #[serde(default)]
    pub priv_norm: Option<RunningNorm>,
}

impl ActorCritic {
    /// Fresh networks for `obs_dim` → `act_dim`.
    pub fn new(obs_dim: usize, act_dim: usize, cfg: &PpoConfig, rng: &mut impl Rng) -> Self {
        Self::with_privileged(obs_dim, 0, act_dim, cfg, rng)
    }

    /// Fresh networks whose critic also sees `priv_dim` privileged observations.
    pub fn with_privileged(obs_dim: usize, priv_dim: usize, act_dim: usize, cfg: &PpoConfig, rng: &mut impl Rng) -> Self {
        let actor = Mlp::new(&[vec![obs_dim], cfg.hidden.clone(), vec![act_dim]].concat(), 0.01, rng);
        let (critic, priv_norm) = fresh_critic(obs_dim, priv_dim, cfg, rng);
        Self { actor, critic, log_std: vec![cfg.init_noise_std.ln(); act_dim], norm: RunningNorm::new(obs_dim), normalize_obs: cfg.normalize_obs, priv_norm }
    }

    /// The same actor (weights, log-std, statistics) with a fresh critic for `priv_dim` privileged
    /// observations: how a run resumes a checkpoint whose critic had another input.
    pub fn with_new_critic(self, priv_dim: usize, cfg: &PpoConfig, rng: &mut impl Rng) -> Self {
        let (critic, priv_norm) = fresh_critic(self.obs_dim(), priv_dim, cfg, rng);
        Self { critic, priv_norm, ..self }
    }

    /// Privileged observation width (0: a symmetric critic).
    pub fn priv_dim(&self) -> usize {
        self.critic.n_in() - self.actor.n_in()
    }

    /// The critic's input for `batch` rows: each row of normalised observations followed by its
    /// privileged observations, normalised here (`raw_priv` is `batch × priv_dim`, empty when 0).
    /// A symmetric critic takes `norm_obs` as it is, uncopied.
    pub fn critic_input<'a>(&self, norm_obs: &'a [f32], raw_priv: &[f32], batch: usize) -> std::borrow::Cow<'a, [f32]> {
        let (o, p) = (self.obs_dim(), self.priv_dim());
        if p == 0 {
            return std::borrow::Cow::Borrowed(norm_obs);
        }
        let mut priv_obs = raw_priv.to_vec();
        if let (true, Some(norm)) = (self.normalize_obs, &self.priv_norm) {
            norm.apply(&mut priv_obs);
        }
        let mut out = Vec::with_capacity(batch * (o + p));
        for (row, prow) in norm_obs.chunks_exact(o).zip(priv_obs.chunks_exact(p)).take(batch) {
            out.extend_from_slice(row);
            out.extend_from_slice(prow);
        }
        std::borrow::Cow::Owned(out)
    }

    /// Observation width.
    pub fn obs_dim(&self) -> usize {
        self.actor.n_in()
    }

    /// Action width.
    pub fn act_dim(&self) -> usize {
        self.actor.n_out()
    }

    /// Normalises a batch of raw observations in place.
    pub fn normalize(&self, obs: &mut [f32]) {
        if self.normalize_obs {
            self.norm.apply(obs);
        }
    }

    /// Mean action for raw observations (deterministic inference, as the exported ONNX computes it).
    pub fn act_mean(&self, raw_obs: &[f32], batch: usize) -> Vec<f32> {
        let mut x = raw_obs.to_vec();
        self.normalize(&mut x);
        self.actor.predict(&x, batch)
    }

    /// True when every parameter is finite.
    pub fn is_finite(&self) -> bool {
        self.actor.is_finite() && self.critic.is_finite() && self.log_std.iter().all(|v| v.is_finite())
    }
}

/// A critic for `obs_dim + priv_dim` inputs and the statistics of the privileged ones (none when 0).
fn fresh_critic(obs_dim: usize, priv_dim: usize, cfg: &PpoConfig, rng: &mut impl Rng) -> (Mlp, Option<RunningNorm>) {
    let critic = Mlp::new(&[vec![obs_dim + priv_dim], cfg.hidden.clone(), vec![1]].concat(), 1.0, rng);
    (critic, (priv_dim > 0).then(|| RunningNorm::new(priv_dim)))
}

/// Samples `a = μ + σ ε` and its log-probability, per row.
pub fn sample_actions(mu: &[f32], log_std: &[f32], rng: &mut impl Rng) -> (Vec<f32>, Vec<f32>) {
    let act = log_std.len();
    let mut actions = Vec::with_capacity(mu.len());
    let mut logp = Vec::with_capacity(mu.len() / act);
    for row in mu.chunks_exact(act) {
        let mut lp = 0.0f32;
        for (m, ls) in row.iter().zip(log_std) {
            let e: f32 = StandardNormal.sample(rng);
            actions.push(m + ls.exp() * e);
            lp += -0.5 * e * e - ls - LOG_2PI_HALF;
        }
        logp.push(lp);
    }
    (actions, logp)
}

/// One rollout, time-major, with everything the update needs.
#[derive(Debug, Default, Clone)]
pub struct Batch {
    /// Normalised observations, `n × obs`.
    pub obs: Vec<f32>,
    /// The critic's input, `n × (obs + privileged)` (`ActorCritic::critic_input`); empty: `obs`.
    pub critic_obs: Vec<f32>,
    /// Actions taken, `n × act`.
    pub actions: Vec<f32>,
    /// Log-probability of each action under the rollout policy.
    pub logp: Vec<f32>,
    /// Rollout policy means, `n × act`.
    pub mu: Vec<f32>,
    /// Rollout policy standard deviation per action (state independent).
    pub sigma: Vec<f32>,
    /// Critic values at rollout time.
    pub values: Vec<f32>,
    /// GAE advantages.
    pub advantages: Vec<f32>,
    /// Returns (advantages + values).
    pub returns: Vec<f32>,
}

/// Statistics of one update (CleanRL's `losses/…` keys).
#[derive(Debug, Clone, Default, Serialize)]
pub struct UpdateStats {
    /// Mean clipped-surrogate loss.
    pub policy_loss: f32,
    /// Mean value loss.
    pub value_loss: f32,
    /// Entropy of the Gaussian policy.
    pub entropy: f32,
    /// Mean KL to the rollout policy, last minibatch.
    pub approx_kl: f32,
    /// Fraction of samples where the ratio was clipped.
    pub clipfrac: f32,
    /// Learning rate after the update.
    pub learning_rate: f32,
    /// Mean action standard deviation.
    pub action_std: f32,
}

/// The optimiser state of PPO.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Ppo {
    /// Hyperparameters.
    pub cfg: PpoConfig,
    /// Current learning rate.
    pub learning_rate: f32,
    adam: Adam,
}

impl Ppo {
    /// PPO for a given actor-critic.
    pub fn new(cfg: PpoConfig, ac: &ActorCritic) -> Self {
        let mut sizes: Vec<usize> = ac.actor.layers.iter().flat_map(|l| [l.w.len(), l.b.len()]).collect();
        sizes.extend(ac.critic.layers.iter().flat_map(|l| [l.w.len(), l.b.len()]));
        sizes.push(ac.log_std.len());
        Self { learning_rate: cfg.learning_rate, cfg, adam: Adam::new(&sizes) }
    }

    /// Epochs × minibatches over `batch`.
    pub fn update(&mut self, ac: &mut ActorCritic, batch: &Batch, rng: &mut impl Rng) -> UpdateStats {
        self.update_with(ac, batch, rng, true)
    }

    /// The same, with the actor and its log-std left as they are when `train_actor` is false: a
    /// fresh critic learns the values of a trained actor before its advantages steer it (no policy
    /// gradient, no entropy bonus, no change of the learning rate by the KL, which stays 0).
    pub fn update_with(&mut self, ac: &mut ActorCritic, batch: &Batch, rng: &mut impl Rng, train_actor: bool) -> UpdateStats {
        let cfg = self.cfg.clone();
        let n = batch.values.len();
        let (obs_dim, act) = (ac.obs_dim(), ac.act_dim());
        let critic_dim = ac.critic.n_in();
        let critic_src = if batch.critic_obs.is_empty() { &batch.obs } else { &batch.critic_obs };
        assert_eq!(critic_src.len(), n * critic_dim, "the batch's critic input is not n × the critic's width");
        // Adam's momentum would move the actor even on zero gradients: it is put back at the end.
        let frozen = (!train_actor).then(|| (ac.actor.clone(), ac.log_std.clone()));
        // Advantages normalised over the whole batch (rsl_rl default).
        let mean = batch.advantages.iter().sum::<f32>() / n as f32;
        let std = (batch.advantages.iter().map(|a| (a - mean).powi(2)).sum::<f32>() / n as f32).sqrt() + 1e-8;
        let adv: Vec<f32> = batch.advantages.iter().map(|a| (a - mean) / std).collect();
        let mb_size = n / cfg.num_mini_batches.max(1);
        let mut stats = UpdateStats::default();
        let mut count = 0.0f32;
        let mut indices: Vec<usize> = (0..n).collect();
        let (mut atape, mut ctape) = (Tape::default(), Tape::default());
        let mut agrads = ac.actor.zero_grads();
        let mut cgrads = ac.critic.zero_grads();
        let mut mb_obs = vec![0.0f32; mb_size * obs_dim];
        // A symmetric critic reads the actor's minibatch; only a privileged one needs its own.
        let asymmetric = !batch.critic_obs.is_empty();
        let mut mb_cobs = vec![0.0f32; if asymmetric { mb_size * critic_dim } else { 0 }];
        for _ in 0..cfg.num_learning_epochs {
            indices.shuffle(rng);
            for chunk in indices.chunks_exact(mb_size) {
                for (r, &i) in chunk.iter().enumerate() {
                    mb_obs[r * obs_dim..(r + 1) * obs_dim].copy_from_slice(&batch.obs[i * obs_dim..(i + 1) * obs_dim]);
                    if asymmetric {
                        mb_cobs[r * critic_dim..(r + 1) * critic_dim].copy_from_slice(&critic_src[i * critic_dim..(i + 1) * critic_dim]);
                    }
                }
                ac.actor.forward(&mb_obs, mb_size, &mut atape);
                ac.critic.forward(if asymmetric { &mb_cobs } else { &mb_obs }, mb_size, &mut ctape);
                let sigma: Vec<f32> = ac.log_std.iter().map(|l| l.exp()).collect();

                // KL(old ‖ new) and the adaptive learning rate, before this step (rsl_rl).
                let mut kl = 0.0f32;
                for (r, &i) in chunk.iter().enumerate() {
                    for a in 0..act {
                        let (mu_new, mu_old) = (atape.output[r * act + a], batch.mu[i * act + a]);
                        let s_old = batch.sigma[a];
                        kl += (sigma[a] / s_old).ln() + (s_old * s_old + (mu_old - mu_new).powi(2)) / (2.0 * sigma[a] * sigma[a]) - 0.5;
                    }
                }
                kl /= mb_size as f32;
                if cfg.schedule == "adaptive" && train_actor {
                    if kl > 2.0 * cfg.desired_kl {
                        self.learning_rate = (self.learning_rate / 1.5).max(1e-5);
                    } else if kl < 0.5 * cfg.desired_kl && kl > 0.0 {
                        self.learning_rate = (self.learning_rate * 1.5).min(1e-2);
                    }
                }

                // Loss gradients, per sample, averaged over the minibatch.
                let inv = 1.0 / mb_size as f32;
                let mut d_mu = vec![0.0f32; mb_size * act];
                let mut d_log_std = vec![0.0f32; act];
                let mut d_v = vec![0.0f32; mb_size];
                let (mut pl, mut vl, mut clipped) = (0.0f32, 0.0f32, 0.0f32);
                for (r, &i) in chunk.iter().enumerate() {
                    let mut logp = 0.0f32;
                    for a in 0..act {
                        let z = (batch.actions[i * act + a] - atape.output[r * act + a]) / sigma[a];
                        logp += -0.5 * z * z - ac.log_std[a] - LOG_2PI_HALF;
                    }
                    let ratio = (logp - batch.logp[i]).exp();
                    let a_i = adv[i];
                    let unclipped = ratio * a_i;
                    let clip = ratio.clamp(1.0 - cfg.clip_param, 1.0 + cfg.clip_param) * a_i;
                    pl += -unclipped.min(clip);
                    let active = unclipped <= clip || (ratio - 1.0).abs() <= cfg.clip_param;
                    if (ratio - 1.0).abs() > cfg.clip_param {
                        clipped += 1.0;
                    }
                    if active {
                        // d(−r A)/d logp = −r A
                        let g = -ratio * a_i * inv;
                        for a in 0..act {
                            let z = (batch.actions[i * act + a] - atape.output[r * act + a]) / sigma[a];
                            d_mu[r * act + a] += g * z / sigma[a];
                            d_log_std[a] += g * (z * z - 1.0);
                        }
                    }
                    let v = ctape.output[r];
                    let (v_old, ret) = (batch.values[i], batch.returns[i]);
                    let v_clip = v_old + (v - v_old).clamp(-cfg.clip_param, cfg.clip_param);
                    let (l1, l2) = ((v - ret).powi(2), (v_clip - ret).powi(2));
                    vl += l1.max(l2);
                    let g = if l1 >= l2 {
                        2.0 * (v - ret)
                    } else if (v - v_old).abs() < cfg.clip_param {
                        2.0 * (v_clip - ret)
                    } else {
                        0.0
                    };
                    d_v[r] = cfg.value_loss_coef * g * inv;
                }
                // Entropy bonus: ∂(−c_e Σ log σ)/∂ log σ = −c_e.
                for d in &mut d_log_std {
                    *d -= cfg.entropy_coef;
                }
                if !train_actor {
                    d_mu.iter_mut().for_each(|d| *d = 0.0);
                    d_log_std.iter_mut().for_each(|d| *d = 0.0);
                }
                agrads.zero();
                cgrads.zero();
                ac.actor.backward(&atape, &d_mu, &mut agrads);
                ac.critic.backward(&ctape, &d_v, &mut cgrads);
                let norm = grad_norm(&agrads, &cgrads, &d_log_std);
                let scale = (cfg.max_grad_norm / (norm + 1e-6)).min(1.0);
                let mut params = ac.actor.params_mut();
                params.extend(ac.critic.params_mut());
                params.push(ac.log_std.as_mut_slice());
                let mut grads = agrads.slices();
                grads.extend(cgrads.slices());
                grads.push(&d_log_std);
                self.adam.step(params, &grads, self.learning_rate, scale);
                for l in &mut ac.log_std {
                    *l = l.clamp(-5.0, 1.0);
                }

                stats.policy_loss += pl * inv;
                stats.value_loss += vl * inv;
                stats.clipfrac += clipped * inv;
                stats.approx_kl = kl;
                count += 1.0;
            }
        }
        if let Some((actor, log_std)) = frozen {
            ac.actor = actor;
            ac.log_std = log_std;
        }
        stats.policy_loss /= count.max(1.0);
        stats.value_loss /= count.max(1.0);
        stats.clipfrac /= count.max(1.0);
        stats.entropy = ac.log_std.iter().map(|l| 0.5 + LOG_2PI_HALF + l).sum();
        stats.learning_rate = self.learning_rate;
        stats.action_std = ac.log_std.iter().map(|l| l.exp()).sum::<f32>() / act as f32;
        stats
    }
}

fn grad_norm(a: &Grads, c: &Grads, d_log_std: &[f32]) -> f32 {
    let sq = |s: &[f32]| s.iter().map(|v| v * v).sum::<f32>();
    let total: f32 = a.slices().into_iter().chain(c.slices()).map(sq).sum::<f32>() + sq(d_log_std);
    total.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// A one-step bandit: reward = −‖a − target‖²; PPO must move the mean toward the target.
    #[test]
    fn ppo_learns_a_bandit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let cfg = PpoConfig { hidden: vec![16, 16], normalize_obs: false, init_noise_std: 0.5, ..Default::default() };
        let mut ac = ActorCritic::new(2, 2, &cfg, &mut rng);
        let mut ppo = Ppo::new(cfg, &ac);
        let target = [0.7f32, -0.4];
        let n = 512;
        let obs: Vec<f32> = (0..n).flat_map(|_| [1.0f32, 0.0]).collect();
        let reward_of = |ac: &ActorCritic| {
            let mu = ac.actor.predict(&[1.0, 0.0], 1);
            -((mu[0] - target[0]).powi(2) + (mu[1] - target[1]).powi(2))
        };
        let before = reward_of(&ac);
        for _ in 0..60 {
            let mu = ac.actor.predict(&obs, n);
            let (actions, logp) = sample_actions(&mu, &ac.log_std, &mut rng);
            let values = ac.critic.predict(&obs, n);
            let rewards: Vec<f32> = actions.chunks(2).map(|a| -((a[0] - target[0]).powi(2) + (a[1] - target[1]).powi(2))).collect();
            let advantages: Vec<f32> = rewards.iter().zip(&values).map(|(r, v)| r - v).collect();
            let sigma = ac.log_std.iter().map(|l| l.exp()).collect();
            let batch = Batch { obs: obs.clone(), actions, logp, mu, sigma, values, returns: rewards, advantages, ..Default::default() };
            ppo.update(&mut ac, &batch, &mut rng);
        }
        let after = reward_of(&ac);
        assert!(after > 0.8 * before && after > -0.02, "mean reward {before} → {after}");
    }

    /// The value of a state depends on a bit only the critic is shown: with it the critic learns
    /// each state's value, without it only their mean; a critic-only update leaves the actor.
    #[test]
    fn a_privileged_critic_learns_what_the_actor_cannot_see_and_a_critic_only_update_keeps_the_actor() {
        let cfg = PpoConfig { hidden: vec![16], normalize_obs: false, ..Default::default() };
        let n = 256;
        let obs: Vec<f32> = vec![1.0; n];
        let bits: Vec<f32> = (0..n).map(|i| (i % 2) as f32).collect();
        let returns: Vec<f32> = bits.iter().map(|b| 2.0 * b - 1.0).collect();
        let value_error = |privileged: bool| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
            let mut ac = ActorCritic::with_privileged(1, usize::from(privileged), 1, &cfg, &mut rng);
            let before = serde_json::to_value((&ac.actor, &ac.log_std)).unwrap();
            let mut ppo = Ppo::new(cfg.clone(), &ac);
            let critic_in = |ac: &ActorCritic| ac.critic_input(&obs, if privileged { &bits } else { &[] }, n);
            for _ in 0..150 {
                let values = ac.critic.predict(&critic_in(&ac), n);
                let mu = ac.actor.predict(&obs, n);
                let (actions, logp) = sample_actions(&mu, &ac.log_std, &mut rng);
                let advantages = returns.iter().zip(&values).map(|(r, v)| r - v).collect();
                let sigma = ac.log_std.iter().map(|l| l.exp()).collect();
                let batch = Batch { obs: obs.clone(), critic_obs: critic_in(&ac).into_owned(), actions, logp, mu, sigma, values, returns: returns.clone(), advantages };
                ppo.update_with(&mut ac, &batch, &mut rng, false);
            }
            assert_eq!(serde_json::to_value((&ac.actor, &ac.log_std)).unwrap(), before, "a critic-only update moved the actor");
            let v = ac.critic.predict(&critic_in(&ac), n);
            v.iter().zip(&returns).map(|(v, r)| (v - r).abs()).sum::<f32>() / n as f32
        };
        let (with, without) = (value_error(true), value_error(false));
        assert!(with < 0.15 && without > 0.8, "mean |V − return|: {with} with the bit, {without} without");
    }

    #[test]
    fn the_critic_input_is_each_row_then_its_normalised_privileged_row_and_old_checkpoints_have_none() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut ac = ActorCritic::with_privileged(2, 1, 1, &PpoConfig::default(), &mut rng);
        ac.priv_norm.as_mut().unwrap().mean = vec![10.0];
        ac.priv_norm.as_mut().unwrap().var = vec![4.0];
        let x = ac.critic_input(&[1.0, 2.0, 3.0, 4.0], &[12.0, 8.0], 2);
        let expect = [1.0, 2.0, 1.0, 3.0, 4.0, -1.0];
        assert!(x.iter().zip(expect).all(|(a, b)| (a - b).abs() < 1e-6), "{x:?}");
        // A checkpoint from before privileged observations (no `priv_norm`) is a symmetric critic.
        let sym = ActorCritic::new(2, 1, &PpoConfig::default(), &mut rng);
        let mut json = serde_json::to_value(&sym).unwrap();
        json.as_object_mut().unwrap().remove("priv_norm");
        let old: ActorCritic = serde_json::from_value(json).unwrap();
        assert_eq!((old.priv_dim(), old.critic_input(&[1.0, 2.0], &[], 1).into_owned()), (0, vec![1.0, 2.0]));
        // A fresh critic for it keeps the actor and takes the privileged width.
        let actor = serde_json::to_value(&old.actor).unwrap();
        let new = old.with_new_critic(3, &PpoConfig::default(), &mut rng);
        assert_eq!((new.priv_dim(), new.critic.n_in(), serde_json::to_value(&new.actor).unwrap()), (3, 5, actor));
    }

    #[test]
    fn sampled_log_probability_matches_the_density() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mu = [0.5f32, -1.0];
        let log_std = [0.1f32.ln(), 0.0];
        let (a, lp) = sample_actions(&mu, &log_std, &mut rng);
        let mut expect = 0.0f32;
        for i in 0..2 {
            let s = log_std[i].exp();
            let z = (a[i] - mu[i]) / s;
            expect += -0.5 * z * z - s.ln() - LOG_2PI_HALF;
        }
        assert!((lp[0] - expect).abs() < 1e-4);
    }
}
