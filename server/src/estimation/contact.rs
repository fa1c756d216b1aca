//! OCELOT's contact detection per leg (paper V, Girgin et al. 2026): a two-mode Gaussian model of
//! the foot's load (swing N(μ₀, σ₀²), stance N(μ₁, σ₁²)) gives P(stance | force); a generalised
//! likelihood-ratio test on the estimated world velocity of the foot over a short window (zero mean
//! in stance, unknown otherwise: T = (1/N)·Σ‖v‖²/σ²) gives P(still). Their product is the contact
//! probability, decided with hysteresis. A foot that presses a rock while it moves (pedipulation)
//! carries load but fails the GLRT, so it is no stance.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::config::ContactConfig;

/// One leg's detector.
#[derive(Debug, Clone)]
pub struct LegContact {
    window: VecDeque<f64>,
    sum: f64,
    stance: bool,
    probability: f64,
}

/// What the detector says about a leg after a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEstimate {
    /// Probability of stance.
    pub probability: f64,
    /// The load model's share: P(stance | force).
    pub p_load: f64,
    /// The GLRT's share: P(still | foot velocities).
    pub p_still: f64,
    /// The GLRT statistic.
    pub glrt: f64,
    /// The decision.
    pub stance: bool,
}

/// P(stance | force) of the two-mode Gaussian load model, computed in the log domain.
pub fn load_probability(cfg: &ContactConfig, force_n: f64) -> f64 {
    let log_n = |x: f64, m: f64, s: f64| -0.5 * ((x - m) / s).powi(2) - s.ln();
    let l1 = log_n(force_n, cfg.stance_mean_n, cfg.stance_std_n) + cfg.stance_prior.ln();
    let l0 = log_n(force_n, cfg.swing_mean_n, cfg.swing_std_n) + (1.0 - cfg.stance_prior).ln();
    // Above the stance mean the stance mode is certain (a hard landing is no swing).
    if force_n >= cfg.stance_mean_n {
        return 1.0;
    }
    1.0 / (1.0 + (l0 - l1).exp())
}

impl LegContact {
    /// A detector that starts in stance (the robot is initialised standing).
    pub fn new(cfg: &ContactConfig) -> Self {
        Self { window: VecDeque::with_capacity(cfg.glrt_window), sum: 0.0, stance: true, probability: 1.0 }
    }

    /// The decision now.
    pub fn stance(&self) -> bool {
        self.stance
    }

    /// The contact probability now.
    pub fn probability(&self) -> f64 {
        self.probability
    }

    /// One sample: the foot's normal force, N, and its estimated world velocity, m/s.
    pub fn update(&mut self, cfg: &ContactConfig, force_n: f64, v_foot_w: &Vector3<f64>) -> ContactEstimate {
        let e = v_foot_w.norm_squared() / cfg.foot_velocity_std_mps.powi(2);
        let e = if e.is_finite() { e } else { f64::MAX / 1e3 };
        self.window.push_back(e);
        self.sum += e;
        while self.window.len() > cfg.glrt_window {
            self.sum -= self.window.pop_front().unwrap_or(0.0);
        }
        let glrt = self.sum.max(0.0) / self.window.len() as f64;
        // A logistic of the statistic around the threshold, a quarter of it wide.
        let width = 0.25 * cfg.glrt_threshold;
        let p_still = 1.0 / (1.0 + ((glrt - cfg.glrt_threshold) / width).exp());
        let p_load = load_probability(cfg, force_n);
        let probability = p_load * p_still;
        self.stance = if self.stance { probability >= cfg.off_probability } else { probability > cfg.on_probability };
        self.probability = probability;
        ContactEstimate { probability, p_load, p_still, glrt, stance: self.stance }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_load_model_is_a_sigmoid_between_its_modes() {
        let cfg = ContactConfig::default();
        assert!(load_probability(&cfg, 0.0) < 0.03);
        assert!(load_probability(&cfg, 2.0) < 0.05);
        assert!(load_probability(&cfg, 15.0) > 0.95);
        assert_eq!(load_probability(&cfg, 200.0), 1.0);
        let mut last = 0.0;
        for f in 0..60 {
            let p = load_probability(&cfg, f as f64);
            assert!(p >= last, "monotone at {f} N");
            last = p;
        }
    }

    /// A synthetic trot: 0.2 s swing (no load, the foot moving at 1 m/s), 0.2 s stance (40 N
    /// after a 10 ms ramp, the foot still): the detector follows within a few samples.
    #[test]
    fn a_synthetic_gait_is_detected_with_a_short_delay() {
        let cfg = ContactConfig::default();
        let mut d = LegContact::new(&cfg);
        let (mut agree, mut total, mut delays) = (0, 0, Vec::new());
        let mut since_touchdown: Option<usize> = None;
        for k in 0..2000usize {
            let phase = k % 80;
            let stance = phase >= 40;
            let force = if stance { (40.0 * (phase - 40 + 1) as f64 / 2.0).min(40.0) } else { 0.0 };
            let v = if stance { Vector3::new(0.01, 0.0, 0.0) } else { Vector3::new(1.0, 0.0, 0.2) };
            let e = d.update(&cfg, force, &v);
            if phase == 40 {
                since_touchdown = Some(0);
            }
            if let Some(n) = since_touchdown.as_mut() {
                if e.stance {
                    delays.push(*n);
                    since_touchdown = None;
                } else {
                    *n += 1;
                }
            }
            if k > 80 {
                total += 1;
                agree += usize::from(e.stance == stance);
            }
        }
        assert!(agree as f64 / total as f64 > 0.97, "{agree} of {total}");
        assert!(delays.iter().all(|&n| n <= 2), "{delays:?}");
    }

    /// Pedipulation: the front-right foot presses a rock with 30–60 N while it drives on at
    /// 0.8 m/s. The load model alone would call it stance; the GLRT does not. (At the default
    /// threshold a loaded foot slower than ~0.6 m/s still counts as stance.)
    #[test]
    fn a_loaded_but_moving_foot_is_no_stance() {
        let cfg = ContactConfig::default();
        let mut d = LegContact::new(&cfg);
        let mut stance_samples = 0;
        for k in 0..200 {
            let force = 45.0 + 15.0 * (k as f64 * 0.1).sin();
            let e = d.update(&cfg, force, &Vector3::new(0.8, -0.2, 0.1));
            assert!(e.p_load > 0.9);
            stance_samples += usize::from(k > 5 && e.stance);
        }
        assert_eq!(stance_samples, 0);
        // Noise on a still, loaded foot keeps it in stance.
        let mut d = LegContact::new(&cfg);
        for k in 0..200 {
            let jitter = 0.05 * ((k * 7919 % 13) as f64 / 13.0 - 0.5);
            assert!(d.update(&cfg, 35.0 + 10.0 * jitter, &Vector3::new(jitter, -jitter, 0.5 * jitter)).stance);
        }
    }
}
