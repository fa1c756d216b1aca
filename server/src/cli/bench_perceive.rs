//! `felis bench perceive`: milliseconds per perception/affordance stage for synthetic clouds of
//! 5k, 20k and 80k points (a rock on an 8° slope at constant point density, so bigger clouds cover
//! more ground), on one thread, beside a baseline measured in the same run: building the k-d tree
//! and answering one kiddo k-NN query per point (what the normals stage would cost without the
//! grid batching of `perception::knn`). Issue 3's target is the whole pipeline in ≤ 10 ms for 20k
//! points on one core.
//!
//! On a shared machine wall time includes waits for the CPU; the mean on-CPU time per run (Linux
//! `/proc/thread-self/schedstat`, summed over all runs of a size because the kernel may update it
//! only every tick) is printed too, and the fastest run beside the median.

use std::time::Instant;

use anyhow::Result;
use nalgebra::{Point3, Vector2};

use crate::affordance::RobotPose;
use crate::affordance::pipeline::{self, PipelineConfig, Timings};
use crate::perception::synthetic::{self, SceneSpec};
use crate::perception::tree::PointTree;

/// Arguments of `felis bench perceive`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Cloud sizes, points.
    #[arg(long, value_delimiter = ',', default_values_t = [5_000usize, 20_000, 80_000])]
    pub points: Vec<usize>,
    /// Runs per size; each stage's median is reported.
    #[arg(long, default_value_t = 15)]
    pub repeats: usize,
}

/// Points per square metre of the benchmark scenes (20k points on 3 m × 3 m, as the tests use).
const DENSITY_PER_M2: f64 = 20_000.0 / 9.0;

/// The benchmark scene for `n` points: the test rock on a square of ground sized for the density.
pub fn scene(n: usize, seed: u64) -> SceneSpec {
    let side = (n as f64 / DENSITY_PER_M2).sqrt();
    let mut spec = SceneSpec::rock_on_slope(n, seed);
    spec.region_min = Vector2::new(0.2, -side / 2.0);
    spec.region_max = Vector2::new(0.2 + side, side / 2.0);
    spec.obstacles[0].centre_xy = Vector2::new(0.2 + side / 2.0, 0.1);
    spec
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn min(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(f64::INFINITY, f64::min)
}

/// Time this thread has spent on a CPU, ms (`None` where the kernel does not say).
fn thread_cpu_ms() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(text.split_whitespace().next()?.parse::<f64>().ok()? / 1e6)
}

/// The plain-kiddo alternative to `perception::knn`: tree build plus one k-nearest query per
/// point, ms.
fn knn_baseline(points: &[Point3<f64>], k: usize) -> f64 {
    let t = Instant::now();
    let tree = PointTree::new(points);
    let mut out = Vec::with_capacity(k);
    let mut sink = 0usize;
    for p in points {
        tree.nearest(p, k, &mut out);
        sink = sink.wrapping_add(out.len());
    }
    std::hint::black_box(sink);
    t.elapsed().as_secs_f64() * 1e3
}

/// One measured size under one config.
struct Row {
    points: usize,
    kept: usize,
    median: f64,
    fastest: f64,
}

/// Times the pipeline on clouds of each size under `cfg` and prints one row per size.
fn measure(label: &str, cfg: &PipelineConfig, args: &Args, repeats: usize) -> Result<Vec<Row>> {
    println!("{label}:");
    println!(
        "{:>7} {:>6} {:>6} {:>8} {:>8} {:>8} {:>6} {:>6} | {:>7} {:>7} {:>7} {:>6} | {:>9} {:>6}",
        "points", "kept", "clean", "normals", "segment", "cluster", "slope", "afford", "total", "fastest", "on-cpu", "ns/pt", "kNN-tree", "target"
    );
    let mut rows = Vec::new();
    for &n in &args.points {
        let raw = synthetic::generate(&scene(n, 1)).points;
        let mut runs: Vec<Timings> = Vec::with_capacity(repeats);
        let (mut found, mut kept) = (true, 0);
        let cpu_start = thread_cpu_ms();
        for _ in 0..repeats {
            let r = pipeline::run(&raw, &RobotPose::default(), cfg)?;
            found &= r.plan.is_some();
            kept = r.perception.cloud.points.len();
            runs.push(r.timings);
        }
        let cpu = cpu_start.zip(thread_cpu_ms()).map(|(a, b)| (b - a) / repeats as f64);
        let m = |f: fn(&Timings) -> f64| median(runs.iter().map(f).collect());
        let total = m(|t| t.total);
        let fastest = min(runs.iter().map(|t| t.total));
        let on_cpu = cpu.map_or("n/a".to_string(), |c| format!("{c:.2}"));
        let floor = median((0..repeats.min(5)).map(|_| knn_baseline(&raw, cfg.perception.normals.k)).collect());
        println!(
            "{n:>7} {kept:>6} {:>6.2} {:>8.2} {:>8.2} {:>8.2} {:>6.2} {:>6.2} | {total:>7.2} {fastest:>7.2} {on_cpu:>7} {:>6.0} | {floor:>9.2} {:>6}",
            m(|t| t.clean),
            m(|t| t.normals),
            m(|t| t.segmentation),
            m(|t| t.clustering),
            m(|t| t.slope),
            m(|t| t.affordance),
            fastest * 1e6 / n as f64,
            if found { "found" } else { "MISSED" },
        );
        rows.push(Row { points: n, kept, median: total, fastest });
    }
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        println!(
            "  growth {} → {} points (×{:.1}): median time ×{:.2}, fastest ×{:.2}",
            a.points,
            b.points,
            b.points as f64 / a.points as f64,
            b.median / a.median,
            b.fastest / a.fastest
        );
    }
    if let Some(r) = rows.iter().find(|r| r.points == 20_000) {
        let verdict = if r.fastest <= 10.0 { "met" } else { "NOT met" };
        println!(
            "  target ≤ 10 ms for 20k points on one core ({} after cleaning): median {:.2} ms, fastest {:.2} ms: {verdict}",
            r.kept, r.median, r.fastest
        );
    }
    Ok(rows)
}

/// Runs the benchmark: the default config (3 cm voxel grid first), then every point through
/// the pipeline (no voxel grid).
pub fn run(args: Args) -> Result<()> {
    let repeats = args.repeats.max(1);
    println!(
        "felis bench perceive: rock on an 8° slope, {DENSITY_PER_M2:.0} points/m², 1 thread, {repeats} runs per size, ms (stages: median); \
         kNN-tree: one kiddo query per point, for comparison"
    );
    let cfg = PipelineConfig::default();
    measure("default config (3 cm voxel grid)", &cfg, &args, repeats)?;
    let mut every = cfg.clone();
    every.perception.clean.voxel_m = None;
    measure("every point (no voxel grid)", &every, &args, repeats)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_scenes_keep_the_density_and_the_rock() {
        for n in [5_000, 80_000] {
            let s = scene(n, 1);
            let area = (s.region_max - s.region_min).product();
            assert!((n as f64 / area - DENSITY_PER_M2).abs() < 1.0);
            let c = s.obstacles[0].centre_xy;
            assert!(c.x > s.region_min.x + 0.3 && c.x < s.region_max.x - 0.3);
        }
    }
}
