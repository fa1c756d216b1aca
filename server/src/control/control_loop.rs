//! The 200 Hz control loop over a `Robot`: read `LowState`, run the controller tick, send the
//! `LowCmd`, advance (paper V "Sim-to-Real"; go2-facts.md §1.3: 5 ms timer, nothing sent before the
//! first `LowState`).
//!
//! Two clocks: [`Clock::Simulated`] (controller time = tick × 5 ms, no waiting; tests and
//! training-free evaluation are deterministic) and [`Clock::Wall`] (sleep to each 5 ms deadline,
//! measuring how late each tick wakes: the loop jitter).

use std::time::{Duration, Instant};

use super::actions::ActionSource;
use super::controller::{Controller, TickReport};
use crate::robot::{Robot, RobotError};

/// Sleep this much short of a deadline, then spin: `thread::sleep` overshoots by tens of µs.
const SPIN_BEFORE_DEADLINE: Duration = Duration::from_micros(150);

/// The loop's time base.
#[derive(Debug, Clone)]
pub enum Clock {
    /// Controller time is `tick · dt`; [`Clock::wait_next`] returns at once.
    Simulated {
        /// Ticks elapsed.
        tick: u64,
        /// Tick, s.
        dt: f64,
    },
    /// Controller time is the wall time since the start; [`Clock::wait_next`] sleeps to the next
    /// deadline `start + k·dt`.
    Wall {
        /// Time of tick 0.
        start: Instant,
        /// Index of the next deadline.
        next: u64,
        /// Tick.
        dt: Duration,
    },
}

impl Clock {
    /// A simulated clock with tick `dt_s`.
    pub fn simulated(dt_s: f64) -> Self {
        Clock::Simulated { tick: 0, dt: dt_s }
    }

    /// A wall clock with tick `dt_s`, starting now.
    pub fn wall(dt_s: f64) -> Self {
        Clock::Wall { start: Instant::now(), next: 1, dt: Duration::from_secs_f64(dt_s) }
    }

    /// Controller time, s.
    pub fn now_s(&self) -> f64 {
        match self {
            Clock::Simulated { tick, dt } => *tick as f64 * dt,
            Clock::Wall { start, .. } => start.elapsed().as_secs_f64(),
        }
    }

    /// Waits for the next tick. Wall clock: returns how late it woke after the deadline, s; a tick
    /// that overran a whole period skips the missed deadlines instead of bursting to catch up.
    pub fn wait_next(&mut self) -> Option<f64> {
        match self {
            Clock::Simulated { tick, .. } => {
                *tick += 1;
                None
            }
            Clock::Wall { start, next, dt } => {
                let deadline = *start + Duration::from_nanos((dt.as_nanos() as u64).saturating_mul(*next));
                let now = Instant::now();
                if now > deadline + *dt {
                    // Overran: skip to the next deadline ahead and report the lateness.
                    let late = now - deadline;
                    *next = (now - *start).as_nanos().div_ceil(dt.as_nanos()) as u64;
                    return Some(late.as_secs_f64());
                }
                if let Some(coarse) = deadline.checked_sub(SPIN_BEFORE_DEADLINE).filter(|c| *c > now) {
                    std::thread::sleep(coarse - now);
                }
                while Instant::now() < deadline {
                    std::hint::spin_loop();
                }
                *next += 1;
                Some((Instant::now() - deadline).as_secs_f64())
            }
        }
    }
}

/// Percentiles of tick lateness.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JitterSummary {
    /// Ticks measured.
    pub ticks: usize,
    /// Median lateness, µs.
    pub p50_us: f64,
    /// 99th percentile lateness, µs.
    pub p99_us: f64,
    /// Largest lateness, µs.
    pub max_us: f64,
}

/// Summarises lateness samples (s); `None` when there are none.
pub fn jitter_summary(samples_s: &[f64]) -> Option<JitterSummary> {
    if samples_s.is_empty() {
        return None;
    }
    let mut v: Vec<f64> = samples_s.iter().map(|s| s * 1e6).collect();
    v.sort_by(f64::total_cmp);
    let pct = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    Some(JitterSummary { ticks: v.len(), p50_us: pct(0.5), p99_us: pct(0.99), max_us: v[v.len() - 1] })
}

/// Bins of [`LatenessHistogram`]: log-spaced, each [`HIST_RATIO`] wider than the one before,
/// from 1 µs up to about 20 s (one more bin holds anything longer).
const HIST_BINS: usize = 1024;
/// Width ratio of consecutive bins: percentiles come back within 1 % of the exact value.
const HIST_RATIO: f64 = 1.02;

/// Tick lateness in constant memory (a loop that runs for days keeps 8 KiB, not a growing list):
/// log-spaced bins for the percentiles (within 1 % of the exact value, at the bin's geometric
/// centre clamped to the exact min/max), exact count, min and max (the 0 and 1 quantiles are exact).
#[derive(Debug, Clone)]
pub struct LatenessHistogram {
    bins: Box<[u64; HIST_BINS]>,
    count: u64,
    min_us: f64,
    max_us: f64,
}

impl Default for LatenessHistogram {
    fn default() -> Self {
        Self { bins: Box::new([0; HIST_BINS]), count: 0, min_us: f64::INFINITY, max_us: 0.0 }
    }
}

impl LatenessHistogram {
    fn bin(us: f64) -> usize {
        if us < 1.0 { 0 } else { (1.0 + us.ln() / HIST_RATIO.ln()).floor().min((HIST_BINS - 1) as f64) as usize }
    }

    /// Geometric centre of bin `b`, µs (bin 0 holds [0, 1) µs).
    fn centre(b: usize) -> f64 {
        if b == 0 { 0.5 } else { HIST_RATIO.powf(b as f64 - 0.5) }
    }

    /// Adds one lateness, s (negative and NaN count as 0).
    pub fn push(&mut self, late_s: f64) {
        let us = if late_s.is_finite() && late_s > 0.0 { late_s * 1e6 } else { 0.0 };
        self.bins[Self::bin(us)] += 1;
        self.count += 1;
        self.min_us = self.min_us.min(us);
        self.max_us = self.max_us.max(us);
    }

    /// Samples so far.
    pub fn len(&self) -> u64 {
        self.count
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Forgets every sample.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// The `p` quantile (0–1), µs, with the rank rule of [`jitter_summary`].
    pub fn quantile_us(&self, p: f64) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        let rank = ((self.count - 1) as f64 * p.clamp(0.0, 1.0)).round() as u64;
        if rank == 0 {
            return Some(self.min_us);
        }
        if rank == self.count - 1 {
            return Some(self.max_us);
        }
        let mut seen = 0u64;
        for (b, &n) in self.bins.iter().enumerate() {
            seen += n;
            if seen > rank {
                return Some(Self::centre(b).clamp(self.min_us, self.max_us));
            }
        }
        Some(self.max_us)
    }

    /// The summary [`jitter_summary`] gives for the same samples (percentiles within 1 %).
    pub fn summary(&self) -> Option<JitterSummary> {
        Some(JitterSummary { ticks: self.count as usize, p50_us: self.quantile_us(0.5)?, p99_us: self.quantile_us(0.99)?, max_us: self.max_us })
    }
}

/// A controller on a clock, measuring tick lateness on a wall clock.
#[derive(Debug)]
pub struct ControlLoop {
    /// The controller (submit requests, arm autonomy, read the last fault through it).
    pub controller: Controller,
    clock: Clock,
    lateness: LatenessHistogram,
}

impl ControlLoop {
    /// A loop running `controller` on `clock`.
    pub fn new(controller: Controller, clock: Clock) -> Self {
        Self { controller, clock, lateness: LatenessHistogram::default() }
    }

    /// A fresh controller on a simulated clock with the robot's tick.
    pub fn simulated(robot: &dyn Robot) -> Self {
        Self::new(Controller::new(), Clock::simulated(robot.dt()))
    }

    /// Controller time of the next tick, s.
    pub fn now_s(&self) -> f64 {
        self.clock.now_s()
    }

    /// One tick: read the robot's `LowState`, run the controller, send the command, advance the
    /// robot, wait for the next deadline. A refused command is logged (the robot keeps the previous
    /// one); a failing `advance` ends with the error.
    pub fn tick(
        &mut self,
        robot: &mut dyn Robot,
        walking: &mut dyn ActionSource,
        pedipulation: &mut dyn ActionSource,
    ) -> Result<TickReport, RobotError> {
        let now_s = self.clock.now_s();
        let report = self.controller.step(now_s, robot.low_state(), walking, pedipulation);
        if let Err(e) = robot.send(&report.cmd) {
            tracing::error!(error = %e, mode = ?report.mode, "LowCmd refused by the robot");
        }
        robot.advance()?;
        if let Some(late) = self.clock.wait_next() {
            self.lateness.push(late);
        }
        Ok(report)
    }

    /// Tick lateness so far (wall clock only; constant memory, percentiles within 1 %).
    pub fn jitter(&self) -> Option<JitterSummary> {
        self.lateness.summary()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simulated_clock_is_tick_times_dt() {
        let mut c = Clock::simulated(0.005);
        assert_eq!(c.now_s(), 0.0);
        for _ in 0..200 {
            assert_eq!(c.wait_next(), None);
        }
        assert!((c.now_s() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn wall_clock_waits_for_deadlines() {
        let mut c = Clock::wall(0.002);
        let t0 = Instant::now();
        for _ in 0..10 {
            let late = c.wait_next().expect("wall clock reports lateness");
            assert!(late >= 0.0);
        }
        assert!(t0.elapsed() >= Duration::from_millis(19));
    }

    #[test]
    fn jitter_percentiles() {
        let s: Vec<f64> = (1..=100).map(|i| i as f64 * 1e-6).collect();
        let j = jitter_summary(&s).unwrap();
        assert_eq!(j.ticks, 100);
        assert!((j.p50_us - 51.0).abs() < 1e-9 || (j.p50_us - 50.0).abs() < 1e-9);
        assert!((j.max_us - 100.0).abs() < 1e-9);
        assert!(jitter_summary(&[]).is_none());
    }

    #[test]
    fn the_histogram_matches_the_exact_percentiles_in_constant_memory() {
        // Lateness like a loaded machine's: mostly tens of µs, a tail to tens of ms.
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let mut exact = Vec::new();
        let mut h = LatenessHistogram::default();
        for i in 0..200_000u64 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let late = if i % 97 == 0 { 1e-3 + 30e-3 * u } else { 5e-6 + 80e-6 * u * u };
            exact.push(late);
            h.push(late);
        }
        let want = jitter_summary(&exact).unwrap();
        let got = h.summary().unwrap();
        assert_eq!(got.ticks, want.ticks);
        assert_eq!(got.max_us, want.max_us, "the max is exact");
        for (g, w) in [(got.p50_us, want.p50_us), (got.p99_us, want.p99_us)] {
            assert!((g - w).abs() <= 0.011 * w, "histogram {g:.2} µs vs exact {w:.2} µs");
        }
        assert_eq!(std::mem::size_of_val(&*h.bins), HIST_BINS * 8, "memory does not grow with the ticks");
        h.push(f64::NAN);
        h.push(-1.0);
        h.push(1e9);
        assert_eq!(h.len(), 200_003);
        assert_eq!(h.quantile_us(0.0), Some(0.0));
        h.clear();
        assert!(h.is_empty() && h.summary().is_none());
    }
}
