//! Algorithm 2 (paper III-C, "Pedipulation Spline Creation and Sampling"): a clamped cubic spline
//! (zero velocity at both ends) through home → push → offset → home at knots [0, T/3, 2T/3, T],
//! sampled at clamp(t_now − t_start, 0, T), its z capped at δ_h. x, y are in the base frame, z in
//! the world frame (height above the ground), as the paper notes.
//!
//! Defaults follow the robot's push executor (go2-facts.md §1.7): home (0.20, −0.30, 0.0), offset
//! (+0.15, −0.15, 0), δ_h = 0.075 m, and the contact point clamped into x ∈ [0.20, 0.50],
//! y ∈ [−0.30, −0.15], z ∈ [0, 0.30] before the spline is built; all but T, which is
//! [`DEFAULT_DURATION_S`] (1.0 s) rather than the executor's [`EXECUTOR_DURATION_S`] (4 s; the
//! pedipulation training and evaluation keep that one, [`PushSplineConfig::executor`]). The knots
//! are exact thirds as in the paper (the executor rounds them to 0.33 T and 0.66 T).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Why a spline could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SplineError {
    /// Knots must be finite, strictly increasing, at least two, one value per knot.
    #[error("spline knots must be ≥ 2 finite, strictly increasing times with one value each")]
    BadKnots,
    /// A waypoint, slope or duration is NaN or infinite.
    #[error("spline input is not finite")]
    NonFinite,
}

/// A 1-D cubic spline with prescribed first derivatives at both ends ("clamped"), from the
/// second-derivative (moment) form solved as a tridiagonal system.
#[derive(Debug, Clone, PartialEq)]
pub struct ClampedCubicSpline {
    knots: Vec<f64>,
    values: Vec<f64>,
    /// Second derivative at each knot.
    moments: Vec<f64>,
}

impl ClampedCubicSpline {
    /// Interpolates `values` at `knots` with end slopes `v_start`, `v_end`.
    pub fn new(knots: &[f64], values: &[f64], v_start: f64, v_end: f64) -> Result<Self, SplineError> {
        let n = knots.len();
        if n < 2 || values.len() != n || knots.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)) {
            return Err(SplineError::BadKnots);
        }
        if !knots.iter().chain(values).chain([&v_start, &v_end]).all(|v| v.is_finite()) {
            return Err(SplineError::NonFinite);
        }
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let slope: Vec<f64> = (0..n - 1).map(|i| (values[i + 1] - values[i]) / h[i]).collect();
        // Rows: sub[i]·M[i−1] + diag[i]·M[i] + sup[i]·M[i+1] = rhs[i].
        let (mut sub, mut diag, mut sup, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        diag[0] = 2.0 * h[0];
        sup[0] = h[0];
        rhs[0] = 6.0 * (slope[0] - v_start);
        for i in 1..n - 1 {
            sub[i] = h[i - 1];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            sup[i] = h[i];
            rhs[i] = 6.0 * (slope[i] - slope[i - 1]);
        }
        sub[n - 1] = h[n - 2];
        diag[n - 1] = 2.0 * h[n - 2];
        rhs[n - 1] = 6.0 * (v_end - slope[n - 2]);
        // Thomas algorithm (the system is strictly diagonally dominant).
        for i in 1..n {
            let w = sub[i] / diag[i - 1];
            diag[i] -= w * sup[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut moments = vec![0.0; n];
        moments[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            moments[i] = (rhs[i] - sup[i] * moments[i + 1]) / diag[i];
        }
        Ok(Self { knots: knots.to_vec(), values: values.to_vec(), moments })
    }

    /// Segment index and offsets for time `t` (clamped into the knot range).
    fn segment(&self, t: f64) -> (usize, f64, f64, f64) {
        let n = self.knots.len();
        let t = t.clamp(self.knots[0], self.knots[n - 1]);
        let i = self.knots[1..n - 1].partition_point(|&k| k <= t);
        let h = self.knots[i + 1] - self.knots[i];
        (i, h, t - self.knots[i], self.knots[i + 1] - t)
    }

    /// S(t), t clamped into the knot range.
    pub fn eval(&self, t: f64) -> f64 {
        let (i, h, a, b) = self.segment(t);
        let (m0, m1, y0, y1) = (self.moments[i], self.moments[i + 1], self.values[i], self.values[i + 1]);
        m0 * b.powi(3) / (6.0 * h) + m1 * a.powi(3) / (6.0 * h) + (y0 - m0 * h * h / 6.0) * b / h + (y1 - m1 * h * h / 6.0) * a / h
    }

    /// S′(t), t clamped into the knot range.
    pub fn derivative(&self, t: f64) -> f64 {
        let (i, h, a, b) = self.segment(t);
        let (m0, m1, y0, y1) = (self.moments[i], self.moments[i + 1], self.values[i], self.values[i + 1]);
        -m0 * b * b / (2.0 * h) + m1 * a * a / (2.0 * h) + (y1 - y0) / h - (m1 - m0) * h / 6.0
    }
}

/// T of the robot's push executor, s (go2_rl_ws `push_duration_sec`; go2-facts.md §1.7).
pub const EXECUTOR_DURATION_S: f64 = 4.0;

/// T of a push by default (missions, the console; `--preset felis`), s: a faster push meets a light
/// rock hard enough for paper V's 25 N touch before it slides, a slower one lets the foot rise to the
/// push point first. How it was chosen: `docs/tuning.md`; `felis experiment spline-duration`
/// compares T = 1.0–4 s.
pub const DEFAULT_DURATION_S: f64 = 1.0;

/// Push-trajectory settings (go2-facts.md §1.7, paper δ_h).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PushSplineConfig {
    /// p_home: x, y base frame, z above ground, m.
    pub home: [f64; 3],
    /// p_offset − p_push, m (paper: (0.15, −0.15, 0)).
    pub offset: [f64; 3],
    /// T, s ([`DEFAULT_DURATION_S`] unless set).
    pub duration_s: f64,
    /// δ_h: cap on the commanded z, m.
    pub z_cap_m: f64,
    /// The contact point is clamped into [push_min, push_max] first (executor), m.
    pub push_min: [f64; 3],
    pub push_max: [f64; 3],
}

impl Default for PushSplineConfig {
    fn default() -> Self {
        Self {
            home: [0.20, -0.30, 0.0],
            offset: [0.15, -0.15, 0.0],
            duration_s: DEFAULT_DURATION_S,
            z_cap_m: 0.075,
            push_min: [0.20, -0.30, 0.0],
            push_max: [0.50, -0.15, 0.30],
        }
    }
}

impl PushSplineConfig {
    /// The robot executor's settings, T = 4 s included: what the pedipulation policy is trained and
    /// evaluated on (issue: `felis eval pedipulation` follows 4 s splines).
    pub fn executor() -> Self {
        Self { duration_s: EXECUTOR_DURATION_S, ..Self::default() }
    }
}

/// Clamps a contact point into the executor's command ranges.
pub fn clamp_push_point(p: &Vector3<f64>, cfg: &PushSplineConfig) -> Vector3<f64> {
    Vector3::from_fn(|i, _| p[i].clamp(cfg.push_min[i], cfg.push_max[i]))
}

/// Algorithm 2 for a push point in the command frame of the base pose at the push (x, y in the
/// base's heading frame, z above the ground): the point clamped into the executor's ranges and the
/// spline through it. The mission re-anchors the plan's contact point at the base pose reached.
pub fn anchored(p_push_c: &Vector3<f64>, cfg: &PushSplineConfig) -> Result<(Vector3<f64>, PushSpline), SplineError> {
    let p = clamp_push_point(p_push_c, cfg);
    PushSpline::from_config(&p, cfg).map(|s| (p, s))
}

/// The pedipulation trajectory of Algorithm 2.
#[derive(Debug, Clone, PartialEq)]
pub struct PushSpline {
    axes: [ClampedCubicSpline; 3],
    duration_s: f64,
    z_cap_m: f64,
}

impl PushSpline {
    /// Lines 1–4: offset point, knots, waypoint matrix, clamped spline.
    pub fn new(p_home: &Vector3<f64>, p_push: &Vector3<f64>, offset: &Vector3<f64>, duration_s: f64, z_cap_m: f64) -> Result<Self, SplineError> {
        if !(duration_s.is_finite() && z_cap_m.is_finite()) {
            return Err(SplineError::NonFinite);
        }
        let p_offset = p_push + offset; // 1
        let t = [0.0, duration_s / 3.0, 2.0 * duration_s / 3.0, duration_s]; // 2
        let w = [p_home, p_push, &p_offset, p_home]; // 3
        let axis = |k: usize| ClampedCubicSpline::new(&t, &w.map(|p| p[k]), 0.0, 0.0); // 4
        Ok(Self { axes: [axis(0)?, axis(1)?, axis(2)?], duration_s, z_cap_m })
    }

    /// Builds the spline for contact point `p_push` (clamped first) with the configured constants.
    pub fn from_config(p_push: &Vector3<f64>, cfg: &PushSplineConfig) -> Result<Self, SplineError> {
        let p = clamp_push_point(p_push, cfg);
        Self::new(&Vector3::from(cfg.home), &p, &Vector3::from(cfg.offset), cfg.duration_s, cfg.z_cap_m)
    }

    /// T, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// Lines 6–8 at motion time `t`: S(clamp(t, 0, T)) with z capped at δ_h (NaN counts as 0).
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, self.duration_s) };
        let mut p = Vector3::from_fn(|k, _| self.axes[k].eval(t));
        p.z = p.z.min(self.z_cap_m);
        p
    }

    /// Lines 5–8: the command at wall time `t_now` for a push started at `t_start`.
    pub fn sample(&self, t_now: f64, t_start: f64) -> Vector3<f64> {
        self.at(t_now - t_start)
    }

    /// WP0..WP3: four points equally spaced in time along the trajectory, start and end included
    /// (t = 0, T/3, 2T/3, T: home, push, offset, home, z capped), as paper Table III measures them.
    pub fn waypoints(&self) -> [Vector3<f64>; 4] {
        std::array::from_fn(|k| self.at(self.duration_s * k as f64 / 3.0))
    }

    /// `n` samples evenly spaced over [0, T], both ends included (n ≥ 2; fewer gives the start).
    pub fn samples(&self, n: usize) -> Vec<Vector3<f64>> {
        if n < 2 {
            return vec![self.at(0.0); n];
        }
        (0..n).map(|k| self.at(self.duration_s * k as f64 / (n - 1) as f64)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    /// Knots 0, 1, 2, 3 and values 0, 1, 1, 0 with zero end slopes: moments (4, −2, −2, 4) by hand,
    /// so S(0.5) = 0.375, S(1.5) = 1.25, S(2.5) = 0.375.
    #[test]
    fn symmetric_spline_by_hand() {
        let s = ClampedCubicSpline::new(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 1.0, 0.0], 0.0, 0.0).unwrap();
        assert_eq!(s.moments.iter().map(|m| (m * 1e9).round() / 1e9).collect::<Vec<_>>(), vec![4.0, -2.0, -2.0, 4.0]);
        assert!(close(s.eval(0.5), 0.375) && close(s.eval(1.5), 1.25) && close(s.eval(2.5), 0.375));
        assert!(close(s.derivative(0.0), 0.0) && close(s.derivative(3.0), 0.0));
        for k in [0.0, 1.0, 2.0, 3.0] {
            assert!(close(s.eval(k), [0.0, 1.0, 1.0, 0.0][k as usize]));
        }
        assert!(close(s.eval(-1.0), 0.0) && close(s.eval(9.0), 0.0), "clamped in time");
    }

    /// Values 0.20, 0.35, 0.50, 0.20 (x of home → push → offset → home): moments (0.36, 0.18,
    /// −1.08, 1.44) by hand, S(0.5) = 0.24125, S(2.5) = 0.3275.
    #[test]
    fn asymmetric_spline_by_hand() {
        let s = ClampedCubicSpline::new(&[0.0, 1.0, 2.0, 3.0], &[0.20, 0.35, 0.50, 0.20], 0.0, 0.0).unwrap();
        for (m, e) in s.moments.iter().zip([0.36, 0.18, -1.08, 1.44]) {
            assert!(close(*m, e), "{:?}", s.moments);
        }
        assert!(close(s.eval(0.5), 0.24125) && close(s.eval(2.5), 0.3275));
        // Continuity of the first derivative at the inner knots.
        for k in [1.0, 2.0] {
            assert!((s.derivative(k - 1e-9) - s.derivative(k + 1e-9)).abs() < 1e-6);
        }
    }

    #[test]
    fn bad_knots_and_values() {
        assert_eq!(ClampedCubicSpline::new(&[0.0], &[1.0], 0.0, 0.0), Err(SplineError::BadKnots));
        assert_eq!(ClampedCubicSpline::new(&[0.0, 0.0], &[1.0, 2.0], 0.0, 0.0), Err(SplineError::BadKnots));
        assert_eq!(ClampedCubicSpline::new(&[0.0, 1.0], &[1.0, f64::NAN], 0.0, 0.0), Err(SplineError::NonFinite));
        let home = Vector3::new(0.2, -0.3, 0.0);
        assert!(PushSpline::new(&home, &home, &Vector3::zeros(), 0.0, 0.075).is_err());
        assert!(PushSpline::new(&home, &home, &Vector3::zeros(), f64::NAN, 0.075).is_err());
    }

    /// T = 3 s so the knots are 0, 1, 2, 3; push (0.35, −0.20, 0.10) → offset (0.50, −0.35, 0.10).
    /// x follows the hand numbers above; z (0, 0.1, 0.1, 0) peaks at 0.125 at t = 1.5 and is capped.
    #[test]
    fn push_spline_by_hand_with_z_cap() {
        let cfg = PushSplineConfig { duration_s: 3.0, ..PushSplineConfig::default() };
        let s = PushSpline::from_config(&Vector3::new(0.35, -0.20, 0.10), &cfg).unwrap();
        let wp = s.waypoints();
        assert!((wp[0] - Vector3::new(0.20, -0.30, 0.0)).norm() < 1e-12);
        assert!((wp[1] - Vector3::new(0.35, -0.20, 0.075)).norm() < 1e-12, "push z 0.10 capped");
        assert!((wp[2] - Vector3::new(0.50, -0.35, 0.075)).norm() < 1e-12);
        assert!((wp[3] - wp[0]).norm() < 1e-12);
        assert!(close(s.at(0.5).x, 0.24125) && close(s.at(2.5).x, 0.3275));
        assert!(close(s.at(0.5).z, 0.0375), "below the cap: 0.1 × 0.375");
        assert!(close(s.at(1.5).z, 0.075), "0.125 capped");
        assert_eq!(s.sample(10.0, 9.5), s.at(0.5));
        assert_eq!(s.sample(0.0, 5.0), wp[0], "before the start: home");
        assert_eq!(s.sample(99.0, 0.0), wp[3], "after the end: home");
        assert_eq!(s.at(f64::NAN), wp[0]);
        let xs = s.samples(31);
        assert_eq!(xs.len(), 31);
        assert_eq!((xs[0], xs[30]), (wp[0], wp[3]));
        assert!(xs.iter().all(|p| p.z <= 0.075 + 1e-15));
    }

    /// With the executor's T = 4 s the shape only stretches in time: z still peaks at 0.125·(push z /
    /// 0.1). The default differs from it in T alone, and the same curve runs at 1.5 / 4 of the time.
    #[test]
    fn executor_and_default_duration_and_clamping() {
        let p_push = Vector3::new(0.9, 0.4, 0.04);
        let s = PushSpline::from_config(&p_push, &PushSplineConfig::executor()).unwrap();
        let wp = s.waypoints();
        assert!((wp[1] - Vector3::new(0.50, -0.15, 0.04)).norm() < 1e-12, "clamped into the command box");
        assert!((wp[2] - Vector3::new(0.65, -0.30, 0.04)).norm() < 1e-12, "offset from the clamped point");
        assert!(close(s.at(2.0).z, 0.05), "0.04 × 1.25 at T/2");
        assert!(close(s.duration_s(), 4.0));
        assert_eq!(PushSplineConfig { duration_s: 4.0, ..PushSplineConfig::default() }, PushSplineConfig::executor());
        let fast = PushSpline::from_config(&p_push, &PushSplineConfig::default()).unwrap();
        assert!(close(fast.duration_s(), 1.0) && close(DEFAULT_DURATION_S, 1.0));
        assert!((0..=8).all(|k| (fast.at(1.0 * k as f64 / 8.0) - s.at(4.0 * k as f64 / 8.0)).norm() < 1e-12), "the same path, faster");
    }
}
