//! The console's native frame time (issue 7, Benchmarks: "the ui's frame time natively"):
//! `felis-ui --bench-frames N URL` redraws without pause, records each frame's interval (the whole
//! frame: building, tessellation, the GPU renderer, presenting) and the time spent building it
//! (`FelisApp::ui`), then prints one JSON line and quits. `scripts/bench-ui.sh` runs it under Xvfb
//! against a live `felis serve`. Plain numbers here, tested without a window.

/// Frames recorded before the measurement starts (shader compilation, first uploads, connection).
pub const WARMUP_FRAMES: usize = 60;

/// Collects frame times.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameBench {
    frames: usize,
    seen: usize,
    last_ms: Option<f64>,
    interval_ms: Vec<f64>,
    build_ms: Vec<f64>,
}

/// What the measurement found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameReport {
    /// Frames measured.
    pub frames: usize,
    /// Frame interval, median, ms.
    pub interval_p50_ms: f64,
    /// Frame interval, 99th percentile, ms.
    pub interval_p99_ms: f64,
    /// Frames per second over the measurement (frames / total time).
    pub fps: f64,
    /// Building a frame (the app's `ui`), median, ms.
    pub build_p50_ms: f64,
    /// Building a frame, 99th percentile, ms.
    pub build_p99_ms: f64,
}

/// The `q`-quantile (0–1) of `v` by the nearest-rank rule; `None` when empty.
pub fn quantile(v: &[f64], q: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let rank = (q.clamp(0.0, 1.0) * s.len() as f64).ceil() as usize;
    Some(s[rank.clamp(1, s.len()) - 1])
}

impl FrameBench {
    /// Measures `frames` frames after [`WARMUP_FRAMES`].
    pub fn new(frames: usize) -> Self {
        Self { frames: frames.max(1), seen: 0, last_ms: None, interval_ms: Vec::new(), build_ms: Vec::new() }
    }

    /// Records a frame that started at `now_ms` and took `build_ms` to build; true once done.
    pub fn record(&mut self, now_ms: f64, build_ms: f64) -> bool {
        self.seen += 1;
        if self.seen > WARMUP_FRAMES
            && let Some(last) = self.last_ms
        {
            self.interval_ms.push(now_ms - last);
            self.build_ms.push(build_ms);
        }
        self.last_ms = Some(now_ms);
        self.done()
    }

    /// True once `frames` intervals are in.
    pub fn done(&self) -> bool {
        self.interval_ms.len() >= self.frames
    }

    /// The figures (`None` before any interval).
    pub fn report(&self) -> Option<FrameReport> {
        let total: f64 = self.interval_ms.iter().sum();
        Some(FrameReport {
            frames: self.interval_ms.len(),
            interval_p50_ms: quantile(&self.interval_ms, 0.5)?,
            interval_p99_ms: quantile(&self.interval_ms, 0.99)?,
            fps: if total > 0.0 { self.interval_ms.len() as f64 / total * 1e3 } else { 0.0 },
            build_p50_ms: quantile(&self.build_ms, 0.5)?,
            build_p99_ms: quantile(&self.build_ms, 0.99)?,
        })
    }
}

impl FrameReport {
    /// One JSON line, with the renderer that drew the view.
    pub fn json(&self, renderer: &str) -> String {
        format!(
            "{{\"frames\":{},\"renderer\":\"{renderer}\",\"frame_interval_p50_ms\":{:.2},\"frame_interval_p99_ms\":{:.2},\"fps\":{:.1},\"frame_build_p50_ms\":{:.2},\"frame_build_p99_ms\":{:.2}}}",
            self.frames, self.interval_p50_ms, self.interval_p99_ms, self.fps, self.build_p50_ms, self.build_p99_ms
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantiles() {
        let v = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert_eq!(quantile(&v, 0.99), Some(5.0));
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        assert_eq!(quantile(&[], 0.5), None);
        // 100 values 1..=100: p99 is the 99th.
        let h: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(quantile(&h, 0.99), Some(99.0));
    }

    #[test]
    fn warmup_is_skipped_and_intervals_are_differences() {
        let mut b = FrameBench::new(4);
        let mut t = 0.0;
        for _ in 0..WARMUP_FRAMES {
            t += 50.0;
            assert!(!b.record(t, 100.0));
        }
        assert_eq!(b.report(), None);
        // Intervals 10, 10, 10, 30 ms; builds 1, 2, 3, 4 ms.
        let mut done = false;
        for (dt, build) in [(10.0, 1.0), (10.0, 2.0), (10.0, 3.0), (30.0, 4.0)] {
            t += dt;
            done = b.record(t, build);
        }
        assert!(done);
        let r = b.report().unwrap();
        assert_eq!(r.frames, 4);
        // The first frame after the warm-up measures its interval from the last warm-up frame.
        assert_eq!((r.interval_p50_ms, r.interval_p99_ms), (10.0, 30.0));
        assert!((r.fps - 4.0 / 60.0 * 1e3).abs() < 1e-9);
        assert_eq!((r.build_p50_ms, r.build_p99_ms), (2.0, 4.0));
        assert!(r.json("wgpu").contains("\"fps\":66.7"));
    }
}
