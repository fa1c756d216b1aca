//! `felis experiment trials|approach|contact-point|spline-duration|preset-ablation|presets` (paper IV
//! "Testing", V Table III): many missions, deterministic per seed, in parallel (`--jobs`), written as
//! a CSV of every trial, a Markdown table of the means with the paper's numbers beside them
//! (computed the paper's way, `mission::metrics`), a JSON summary and a PNG bar chart.
//!
//! * `trials`: Table III in simulation — random slopes 4–10° and rocks (scenario `default`).
//! * `approach`: Table I — "terrain slope 225°", the pushing heading forced into 45° buckets,
//!   closest-to-base contact, efficiency per bucket. The paper's slope vector is read as the
//!   horizontal part of the ground normal, which points downhill: the plane rises toward 45°, and
//!   Algorithm 1's downhill push (`PushSense::Downhill`) heads 225°, where the paper's best bucket
//!   225–270 begins and its second best 180–225 ends.
//! * `contact-point`: Figure 5 — flat ground, each contact strategy on the same worlds.
//!
//! Failed trials are counted and their reasons tallied; their columns stay empty, they are never
//! averaged in as zeros. `--record DIR` records every trial (issue 9): one MCAP file each,
//! `DIR/<experiment>_<group>_seed<seed>_<n>.mcap`, and one `DIR/trials.csv` row each, appended as
//! the trials finish (in completion order: the `file` column says which trial a row is).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::prelude::*;
use rayon::prelude::*;

use crate::affordance::Strategy;
use super::record::MissionRecordTo;
use crate::mission::{metrics, MissionConfig, MissionReport, NavigationMode, Phase, Policies, Preset};
use crate::sim::scenario::assets_dir;
use crate::sim::Scenario;

/// Which experiment.
#[derive(clap::Subcommand)]
pub enum ExperimentTarget {
    /// Table III in simulation: random slopes 4–10° and rocks, full pipeline.
    Trials(Common),
    /// Table I: efficiency by pushing heading in 45° buckets, slope vector 225° (rising toward 45°).
    Approach(Common),
    /// Figure 5: efficiency per contact-point strategy on flat ground.
    ContactPoint(Common),
    /// Not in the paper: touches and efficiency against Algorithm 2's duration T, the same worlds
    /// for each T (default 100 per T; `--config` sets the rest of the mission).
    SplineDuration(Common),
    /// Not in the paper: `felis experiment trials` under `--preset paper` with one of `--preset
    /// felis`'s settings swapped in at a time, and under each preset whole, on the same worlds
    /// (default 100 per group): what each of our settings changes.
    PresetAblation(Common),
    /// One table of the paper's figures beside `--preset paper`'s and `--preset felis`'s, for
    /// Table III, Table I and Figure 5, from the summaries the three experiments wrote under DIR
    /// (DIR/NAME and DIR/NAME-paper); written to DIR/presets.md.
    Presets {
        /// The experiments' folder.
        #[arg(long, default_value = "experiments")]
        dir: PathBuf,
    },
}

/// The spline durations T the `spline-duration` experiment compares, s: the authors' launch value
/// (4 s, go2_rl_ws `push_duration_sec`) and faster pushes.
const SPLINE_DURATIONS_S: [f64; 7] = [1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 4.0];

/// The group name of a spline duration (sorts in T's order for T < 10 s).
fn duration_group(t_s: f64) -> String {
    format!("T{t_s:.2}s")
}

/// Options every experiment has.
#[derive(clap::Args, Clone)]
pub struct Common {
    /// Trials (default: trials 100; contact-point 50 per strategy; approach 224 in all, spread over
    /// the 8 buckets; spline-duration 100 per T).
    #[arg(long)]
    pub trials: Option<usize>,
    /// First world seed; trial i uses seed + i.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Parallel trials (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder for the CSV, Markdown and PNG (default experiments/NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The missions' settings: preset, config file, policy files, navigation mode (teleport: push
    /// experiments without navigation).
    #[command(flatten)]
    pub settings: super::mission::Settings,
    /// Contact-point strategy (trials: default closest-to-base, the paper's real-robot choice;
    /// approach: closest-to-base as Table I; contact-point runs all three and refuses it).
    #[arg(long, value_parser = super::mission::strategy_parser())]
    pub strategy: Option<Strategy>,
    /// World scenario, a name in assets/scenarios or a .toml path (default: trials `default`,
    /// contact-point `flat`; approach builds its own from `default` and refuses it).
    #[arg(long)]
    pub scenario: Option<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Record every trial into this folder: one MCAP file each and a row each in DIR/trials.csv
    /// (docs/recording.md).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
}

/// One trial to run.
#[derive(Clone)]
struct Spec {
    group: String,
    scenario: String,
    seed: u64,
    cfg: MissionConfig,
}

/// One trial's row.
struct Row {
    group: String,
    report: MissionReport,
}

fn base_config(c: &Common) -> Result<MissionConfig> {
    let mut cfg = c.settings.mission_config()?;
    cfg.auto_confirm = true;
    Ok(cfg)
}

/// Table I's slope vector (the ground normal's horizontal part, pointing downhill), degrees.
const APPROACH_SLOPE_VECTOR_DEG: f64 = 225.0;

/// The approach experiment's world: the default scenario with the slope vector at 225°, so the
/// plane rises toward 45° (the scenario's `slope_dir_deg` is the ascent's azimuth).
fn approach_scenario() -> Result<Scenario> {
    let text = std::fs::read_to_string(assets_dir().join("scenarios/default.toml"))?;
    let ascent_deg = (APPROACH_SLOPE_VECTOR_DEG + 180.0) % 360.0;
    let fixed = text.replace("slope_dir_deg = [0.0, 360.0]", &format!("slope_dir_deg = {ascent_deg:.1}"));
    anyhow::ensure!(fixed != text, "scenarios/default.toml no longer has slope_dir_deg = [0.0, 360.0]");
    Ok(Scenario::parse(&fixed)?)
}

const BUCKETS: usize = 8;

fn bucket_name(b: usize) -> String {
    format!("{:03}-{:03}", 45 * b, 45 * (b + 1))
}

/// The paper's numbers per group, (max force N, displacement m, efficiency), where it gives them.
fn paper(name: &str, group: &str) -> Option<(f64, f64, f64)> {
    match name {
        // Table I (slope 225°, inward).
        "approach" => {
            let t = [
                (63.46, 0.0991, 0.1561),
                (57.49, 0.1035, 0.1802),
                (53.15, 0.0968, 0.1822),
                (61.44, 0.1998, 0.3251),
                (56.73, 0.2035, 0.3587),
                (41.23, 0.2020, 0.4894),
                (56.88, 0.1557, 0.2738),
                (68.56, 0.1442, 0.2103),
            ];
            (0..BUCKETS).find(|&b| bucket_name(b) == group).map(|b| t[b])
        }
        // Table III means over the 14 real trials (the 12 touches for displacement and efficiency).
        "trials" => Some((33.0, 0.17, 0.51)),
        _ => None,
    }
}

/// The groups of `preset-ablation`: a name and how a `paper` config takes that one setting from
/// `felis`'s.
type Swap = fn(&mut MissionConfig, &MissionConfig);
const ABLATION: [(&str, Swap); 9] = [
    ("0-paper", |_, _| {}),
    ("1-T1.0s", |p, f| p.pipeline.affordance.spline.duration_s = f.pipeline.affordance.spline.duration_s),
    ("2-route+docking", |p, f| {
        p.approach = f.approach;
        p.dock = f.dock;
        p.converge_s = f.converge_s;
    }),
    ("3-replan", |p, f| p.replan_shift_m = f.replan_shift_m),
    ("4-plane-fit", |p, f| p.pipeline.perception.slope.method = f.pipeline.perception.slope.method),
    ("5-world-frame", |p, f| p.push_frame = f.push_frame),
    ("6-home-ramp", |p, f| p.home_ramp_s = f.home_ramp_s),
    ("7-clip0.6", |p, f| p.navigation_clip = f.navigation_clip),
    ("8-felis", |p, f| *p = f.clone()),
];

fn specs(name: &str, c: &Common) -> Result<(Vec<Spec>, Option<Scenario>)> {
    if name == "preset-ablation" {
        anyhow::ensure!(c.settings.preset.is_none() && c.settings.config.is_none(), "experiment preset-ablation runs both presets itself; --preset and --config are for the others");
        let with = |preset| Common { settings: super::mission::Settings { preset: Some(preset), ..c.settings.clone() }, ..c.clone() };
        let paper = base_config(&with(Preset::Paper))?;
        let felis = base_config(&with(Preset::Felis))?;
        let strategy = c.strategy;
        let n = c.trials.unwrap_or(100);
        let mut v = Vec::new();
        for (group, swap) in ABLATION {
            let mut cfg = paper.clone();
            swap(&mut cfg, &felis);
            if let Some(s) = strategy {
                cfg.pipeline.affordance.contact.strategy = s;
            }
            for i in 0..n {
                v.push(Spec { group: group.into(), scenario: c.scenario.clone().unwrap_or_else(|| "default".into()), seed: c.seed + i as u64, cfg: cfg.clone() });
            }
        }
        return Ok((v, None));
    }
    let mut base = base_config(c)?;
    let strategy = c.strategy;
    anyhow::ensure!(
        !(name == "contact-point" && strategy.is_some()),
        "experiment contact-point compares all three strategies on the same worlds; --strategy is for trials and approach"
    );
    if let Some(s) = strategy {
        base.pipeline.affordance.contact.strategy = s;
    }
    anyhow::ensure!(
        !(name == "approach" && c.scenario.is_some()),
        "experiment approach builds its world from scenario default (slope vector 225°); --scenario is for trials and contact-point"
    );
    let scenario = |default: &str| c.scenario.clone().unwrap_or_else(|| default.to_string());
    Ok(match name {
        "trials" => {
            let n = c.trials.unwrap_or(100);
            ((0..n).map(|i| Spec { group: "all".into(), scenario: scenario("default"), seed: c.seed + i as u64, cfg: base.clone() }).collect(), None)
        }
        "contact-point" => {
            let n = c.trials.unwrap_or(50);
            let mut v = Vec::new();
            for s in [Strategy::ClosestToFoot, Strategy::ClosestToBase, Strategy::Centre] {
                for i in 0..n {
                    let mut cfg = base.clone();
                    cfg.pipeline.affordance.contact.strategy = s;
                    v.push(Spec { group: s.name().into(), scenario: scenario("flat"), seed: c.seed + i as u64, cfg });
                }
            }
            (v, None)
        }
        "spline-duration" => {
            let n = c.trials.unwrap_or(100);
            let mut v = Vec::new();
            for t_s in SPLINE_DURATIONS_S {
                for i in 0..n {
                    let mut cfg = base.clone();
                    cfg.pipeline.affordance.spline.duration_s = t_s;
                    v.push(Spec { group: duration_group(t_s), scenario: scenario("default"), seed: c.seed + i as u64, cfg });
                }
            }
            (v, None)
        }
        "approach" => {
            let n = c.trials.unwrap_or(8 * 28);
            let mut v = Vec::new();
            for i in 0..n {
                let b = i % BUCKETS;
                // Spread inside the bucket deterministically by the trial index.
                let frac = ((i / BUCKETS) as f64 * 0.618_034).fract();
                let mut cfg = base.clone();
                cfg.push_heading_deg = Some(45.0 * b as f64 + 45.0 * frac);
                v.push(Spec { group: bucket_name(b), scenario: "default-225".into(), seed: c.seed + i as u64, cfg });
            }
            (v, Some(approach_scenario()?))
        }
        other => anyhow::bail!("unknown experiment {other}"),
    })
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn std(v: &[f64]) -> Option<f64> {
    let m = mean(v)?;
    Some((v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt())
}

/// Standard error of the mean (sample standard deviation / √n); `None` under two values.
fn std_err(v: &[f64]) -> Option<f64> {
    let m = mean(v)?;
    let n = v.len() as f64;
    (v.len() >= 2).then(|| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() / n.sqrt())
}

fn fmt(v: Option<f64>, d: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.d$}"))
}

/// Means of one group.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Summary {
    group: String,
    n: usize,
    done: usize,
    /// Trials that reached the push (a foot-sensor peak was read).
    pushed: usize,
    touch: usize,
    /// Pushed trials whose FR foot met the rock with at least 25 N (sim truth, `foot_rock_force_max_n`).
    foot_rock_touch: usize,
    /// Touches whose foot/rock peak stayed under 25 N: the sensor's rise came from the ground (the
    /// foot stamping on its way), which the paper's sensor-based touch cannot tell apart.
    touch_off_rock: usize,
    /// Trials that got to the switch to pedipulation (their pose error is `pos`, `yaw`).
    arrived: usize,
    pos: Option<f64>,
    yaw: Option<f64>,
    /// Trials for which navigation reported arrival (their pose error then is `pos_nav`, `yaw_nav`).
    arrived_nav: usize,
    pos_nav: Option<f64>,
    yaw_nav: Option<f64>,
    /// Mean foot-sensor peak over the pushed trials, N.
    force: Option<f64>,
    /// Mean displacement over the pushed trials, a trial without a touch counting 0 (the paper's), m.
    disp: Option<f64>,
    /// Mean leg/rock peak (foot or calf) over the pushed trials, N.
    leg_force: Option<f64>,
    /// The paper's efficiency: 100 · `disp` / `force` (`metrics::efficiency_paper`), and its se.
    #[serde(rename = "efficiency_paper")]
    eff_paper: Option<f64>,
    #[serde(rename = "efficiency_paper_se")]
    eff_paper_se: Option<f64>,
    /// The mean of the touches' per-trial efficiencies (`metrics::efficiency_per_trial_mean`).
    #[serde(rename = "efficiency_per_trial_mean")]
    eff: Option<f64>,
    #[serde(rename = "efficiency_per_trial_sd")]
    eff_std: Option<f64>,
    /// Standard error of `eff`.
    #[serde(rename = "efficiency_per_trial_se")]
    eff_se: Option<f64>,
    wp: [Option<f64>; 4],
    /// The same, horizontal distance only.
    wp_xy: [Option<f64>; 4],
    bumped: usize,
    /// Trials whose push moved the rock at least [`MOVED_M`], touch or not.
    moved: usize,
    /// Trials in which the trunk, a hip or a thigh touched the rock (no fall).
    body_on_rock: usize,
    failures: BTreeMap<String, usize>,
}

/// Which efficiency an ordering ranks by.
#[derive(Clone, Copy)]
enum Efficiency {
    /// `metrics::efficiency_paper`, with its delta-method se.
    Paper,
    /// The per-trial mean over the touches, with the se of that mean.
    PerTrialMean,
}

impl Efficiency {
    fn of(self, m: &Summary) -> (Option<f64>, Option<f64>) {
        match self {
            Efficiency::Paper => (m.eff_paper, m.eff_paper_se),
            Efficiency::PerTrialMean => (m.eff, m.eff_se),
        }
    }
}

/// The groups by mean efficiency, best first, each gap to the next with the standard error of the
/// difference: a gap under two of them is written as "≈", not as an ordering (Table I and Figure 5
/// are orderings of means).
fn efficiency_ordering(sums: &[Summary], by: Efficiency) -> String {
    let mut ranked: Vec<(&Summary, f64, Option<f64>)> = sums.iter().filter_map(|m| match by.of(m) {
        (Some(e), se) => Some((m, e, se)),
        _ => None,
    }).collect();
    ranked.sort_by(|a, b| b.1.partial_cmp(&a.1).unwrap_or(std::cmp::Ordering::Equal));
    // The gap between two groups, whether it decides their order, and how many standard errors it is.
    let compare = |a: &(&Summary, f64, Option<f64>), b: &(&Summary, f64, Option<f64>)| {
        let gap = a.1 - b.1;
        let se = a.2.zip(b.2).map(|(x, y)| (x * x + y * y).sqrt());
        let decided = se.is_some_and(|se| gap > 2.0 * se);
        let sigmas = se.filter(|se| *se > 0.0).map_or("-".into(), |se| format!("{:.1}", gap / se));
        (if decided { ">" } else { "≈" }, format!("gap {gap:.3}, {sigmas} se"))
    };
    let mut s = ranked.first().map_or(String::new(), |m| m.0.group.clone());
    for w in ranked.windows(2) {
        let (sign, gap) = compare(&w[0], &w[1]);
        s.push_str(&format!(" {sign} {} ({gap})", w[1].0.group));
    }
    if let [first, _, .., last] = ranked.as_slice() {
        let (sign, gap) = compare(first, last);
        s.push_str(&format!("; first against last: {} {sign} {} ({gap})", first.0.group, last.0.group));
    }
    s
}

/// The rock moved more than this before the push began: the approach, or the foot going home, bumped it.
const BUMPED_M: f64 = 0.02;
/// The push moved the rock at least this far (from the push's start to the trial's end).
const MOVED_M: f64 = 0.02;

fn summarise(group: &str, rows: &[&Row]) -> Summary {
    let col = |f: &dyn Fn(&MissionReport) -> Option<f64>| rows.iter().filter_map(|r| f(&r.report)).collect::<Vec<f64>>();
    let pushes: Vec<metrics::PushOutcome> = rows.iter().filter_map(|r| metrics::PushOutcome::of(&r.report.table)).collect();
    let effs = metrics::efficiencies_per_trial(&pushes);
    // The arrival errors of the trials that arrived (a fall on the way is counted as a failure,
    // not averaged in as a pose error; `arrived` says how many there are).
    let arrived: Vec<&&Row> = rows.iter().filter(|r| r.report.failure.as_ref().is_none_or(|f| !matches!(f.phase, Phase::Perceive | Phase::PlanBase | Phase::Navigate))).collect();
    let at_switch = |f: &dyn Fn(&MissionReport) -> Option<f64>| arrived.iter().filter_map(|r| f(&r.report)).collect::<Vec<f64>>();
    let pos = at_switch(&|r| r.table.position_error_m);
    let pos_nav = col(&|r| r.table.position_error_nav_m);
    let mut failures = BTreeMap::new();
    for r in rows {
        if let Some(f) = &r.report.failure {
            let kind = serde_json::to_value(&f.detail).ok().and_then(|v| v["kind"].as_str().map(String::from)).unwrap_or_default();
            *failures.entry(format!("{kind} in {:?}", f.phase)).or_insert(0) += 1;
        }
    }
    Summary {
        group: group.to_string(),
        n: rows.len(),
        done: rows.iter().filter(|r| r.report.failure.is_none()).count(),
        pushed: pushes.len(),
        touch: rows.iter().filter(|r| r.report.table.touch).count(),
        foot_rock_touch: rows.iter().filter(|r| r.report.table.foot_rock_force_max_n.is_some_and(|f| f >= metrics::TOUCH_FORCE_N)).count(),
        touch_off_rock: rows.iter().filter(|r| r.report.table.touch && r.report.table.foot_rock_force_max_n.is_none_or(|f| f < metrics::TOUCH_FORCE_N)).count(),
        arrived: pos.len(),
        pos: mean(&pos),
        yaw: mean(&at_switch(&|r| r.table.yaw_error_deg)),
        arrived_nav: pos_nav.len(),
        pos_nav: mean(&pos_nav),
        yaw_nav: mean(&col(&|r| r.table.yaw_error_nav_deg)),
        force: mean(&pushes.iter().map(|p| p.max_force_n).collect::<Vec<_>>()),
        disp: mean(&pushes.iter().map(metrics::PushOutcome::displacement_paper_m).collect::<Vec<_>>()),
        leg_force: mean(&col(&|r| r.table.leg_rock_force_max_n)),
        eff_paper: metrics::efficiency_paper(&pushes),
        eff_paper_se: metrics::efficiency_paper_se(&pushes),
        eff: mean(&effs),
        eff_std: std(&effs),
        eff_se: std_err(&effs),
        wp: std::array::from_fn(|k| mean(&col(&|r| r.table.waypoint_errors_m.map(|w| w[k])))),
        wp_xy: std::array::from_fn(|k| mean(&col(&|r| r.table.waypoint_errors_xy_m.map(|w| w[k])))),
        bumped: rows.iter().filter(|r| r.report.table.rock_moved_before_push_m.is_some_and(|d| d > BUMPED_M)).count(),
        body_on_rock: rows.iter().filter(|r| r.report.body_on_rock_in.is_some()).count(),
        moved: rows.iter().filter(|r| r.report.table.displacement_m.is_some_and(|d| d >= MOVED_M)).count(),
        failures,
    }
}

/// The pushed trials whose rock needs a steady push in `[lo_n, hi_n)` N to slide
/// (`metrics::RockFacts::slide_force_n`), and how many of them touched (peak ≥ 25 N) and moved it.
#[derive(Debug, Clone, PartialEq)]
struct SlideBucket {
    lo_n: f64,
    hi_n: f64,
    pushed: usize,
    touch: usize,
    moved: usize,
    force: Option<f64>,
}

/// Edges of [`SlideBucket`]s, N: the touch threshold (25 N) is one of them.
const SLIDE_EDGES_N: [f64; 4] = [0.0, 12.5, 25.0, f64::INFINITY];

/// Touches by how hard the rock is to slide, over the trials that pushed.
fn by_slide_force(rows: &[&Row]) -> Vec<SlideBucket> {
    SLIDE_EDGES_N
        .windows(2)
        .map(|e| {
            let in_bucket: Vec<&MissionReport> = rows
                .iter()
                .map(|r| &r.report)
                .filter(|m| m.table.max_force_n.is_some() && m.rock.is_some_and(|k| k.slide_force_n >= e[0] && k.slide_force_n < e[1]))
                .collect();
            SlideBucket {
                lo_n: e[0],
                hi_n: e[1],
                pushed: in_bucket.len(),
                touch: in_bucket.iter().filter(|m| m.table.touch).count(),
                moved: in_bucket.iter().filter(|m| m.table.displacement_m.is_some_and(|d| d >= MOVED_M)).count(),
                force: mean(&in_bucket.iter().filter_map(|m| m.table.max_force_n).collect::<Vec<_>>()),
            }
        })
        .collect()
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?);
    writeln!(f, "group,scenario,seed,strategy,preset,navigation,slope_deg,slope_true_deg,position_error_m,yaw_error_deg,position_error_nav_m,yaw_error_nav_deg,touch,wp0_m,wp1_m,wp2_m,wp3_m,wp0_xy_m,wp1_xy_m,wp2_xy_m,wp3_xy_m,max_force_n,foot_idle_n,leg_rock_force_max_n,foot_rock_force_max_n,displacement_m,efficiency,rock_moved_before_push_m,body_on_rock_in,rock_mass_kg,rock_size_m,rock_height_m,rock_friction,slide_force_n,sim_s,failure_phase,failure")?;
    for r in rows {
        let m = &r.report;
        let t = &m.table;
        let four = |w: Option<[f64; 4]>| w.map_or(["".to_string(), "".into(), "".into(), "".into()], |w| w.map(|v| format!("{v:.4}"))).join(",");
        let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.4}"));
        let rock = m.rock.map_or(vec![String::new(); 5], |k| [k.mass_kg, k.size_m, k.height_m, k.friction, k.slide_force_n].iter().map(|v| format!("{v:.3}")).collect());
        let (fp, fr) = m.failure.as_ref().map_or((String::new(), String::new()), |f| (format!("{:?}", f.phase), format!("\"{}\"", f.reason.replace('"', "'"))));
        let forces = [t.max_force_n, t.foot_idle_n, t.leg_rock_force_max_n, t.foot_rock_force_max_n].map(o).join(",");
        writeln!(
            f,
            "{},{},{},{},{},{:?},{},{:.3},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.2},{},{}",
            r.group, m.scenario, m.seed, m.strategy, m.preset.name(), m.navigation, o(m.slope_deg), m.slope_true_deg, o(t.position_error_m), o(t.yaw_error_deg), o(t.position_error_nav_m), o(t.yaw_error_nav_deg), t.touch, four(t.waypoint_errors_m), four(t.waypoint_errors_xy_m), forces, o(t.displacement_m), o(t.efficiency), o(t.rock_moved_before_push_m),
            m.body_on_rock_in.map_or(String::new(), |p| format!("{p:?}")), rock.join(","), m.sim_s, fp, fr
        )?;
    }
    Ok(())
}

/// What a preset's figures rest on, for the Markdown beside the paper's numbers.
fn preset_note(preset: Preset) -> &'static str {
    match preset {
        Preset::Felis => "Preset `felis` (our settings, not the paper's): Algorithm 2's T = 1.0 s (the pedipulation policy trained on 1.5–4 s), a route in from behind the goal with docking to 2.5 cm / 2°, the goal re-planned when the object seems to move, the slope from a plane fit, the spline held in the world at the trigger, a 0.5 s home ramp, navigation clipped at ±0.6. The shipped pedipulation policy was trained with a `rock_touch` reward term that pays for the 25 N touch this table counts (`assets/policies/pedipulation.md`). `--preset paper` gives the paper's settings (`mission::preset`).",
        Preset::Paper => "Preset `paper` (`mission::preset`): T = 4 s, the base-pose goal sent directly and computed once, navigation ending at the reach thresholds (0.10 m, 10°) under go2_rl_ws' ±1.0 bound, the slope as the mean of the footprint's ground normals, the contact point closest to the base, the spline body-fixed, the foot's command jumping to home. Ours still: p_ee,d x 0.35 m, the simulated world and the policies trained here; the shipped pedipulation policy was trained with a `rock_touch` reward term that pays for the 25 N touch this table counts (`assets/policies/pedipulation.md`).",
    }
}

/// Metric definitions printed under every experiment's table.
const DEFINITIONS: &str = "\n*touch*: the FR foot's force sensor (the normal contact force on the foot geom, ground or rock, as the Go2's `foot_force` reads it) rose at least 25 N above its idle reading (its mean over the last 0.25 s of Pedipulate, the foot at home) between the push trigger and the end of the spline (paper V; Table III counts 25 N as a touch). *max force*: that rise's peak over every 5 ms tick, the mean over the trials that pushed (negative in a trial whose foot, loaded at idle, never pressed harder than that during the push). *disp*: the rock's planar travel from the push's start to the trial's end, the mean over the trials that pushed, a trial without a touch counting 0 (as the paper's 0.17 m does). *eff (paper)*: 100 · mean disp / mean max force over the trials that pushed (`metrics::efficiency_paper`: Table III's 0.51, Table I's rows), ± its delta-method standard error. *eff (per-trial mean)*: the mean of 100 · disp / max force over the touches alone, ± its standard deviation (`metrics::efficiency_per_trial_mean`: Table III's rows give 0.57 so). *leg/rock*: the rock's peak force on the FR foot or calf over Push and ReturnHome (sim truth, CSV `leg_rock_force_max_n`; `foot_rock_force_max_n` is the foot's share). *(off rock)*: touches whose foot/rock peak stayed under 25 N, so the sensor's rise came from the foot meeting the ground. *foot/rock ≥ 25 N*: pushed trials whose foot met the rock with 25 N or more (sim truth; a touch the sensor misses when the foot, loaded at idle, lifts off the ground before it meets the rock).\n";

/// What an experiment's Markdown opens with.
struct Header<'a> {
    /// The experiment.
    name: &'a str,
    /// The command that reruns it.
    command: String,
    navigation: NavigationMode,
    /// The preset whose settings the table rests on (`None`: the groups mix them).
    preset: Option<Preset>,
    /// The worlds and the groups, in a sentence or two.
    note: String,
}

fn write_markdown(path: &Path, header: &Header, sums: &[Summary], slide: &[SlideBucket]) -> Result<()> {
    let Header { name, command, navigation, preset, note } = header;
    let name = *name;
    let mut s = format!("# felis experiment {name}\n\n`{command}`\n\nNavigation: {navigation:?}. {note}\n\n");
    if let Some(p) = *preset {
        s.push_str(&format!("{}\n\n", preset_note(p)));
    }
    s.push_str("| group | trials | done | pushed | touch (off rock) | foot/rock ≥ 25 N | moved | bumped | pos / yaw at arrival (m, °; n) | pos / yaw at switch (m, °; n) | WP0–3 (m) | max force (N) | disp (m) | eff (paper) ± se | eff (per-trial mean) ± sd | leg/rock (N) | paper force / disp / eff |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for m in sums {
        let wp = m.wp.iter().map(|v| fmt(*v, 3)).collect::<Vec<_>>().join(" / ");
        let p = paper(name, &m.group).map_or("-".to_string(), |(f, d, e)| format!("{f:.2} / {d:.4} / {e:.4}"));
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} / {} ({}) | {} / {} ({}) | {} | {} | {} | {} ± {} | {} ± {} | {} | {} |\n",
            m.group, m.n, m.done, m.pushed, m.touch, m.touch_off_rock, m.foot_rock_touch, m.moved, m.bumped, fmt(m.pos_nav, 3), fmt(m.yaw_nav, 2), m.arrived_nav, fmt(m.pos, 3), fmt(m.yaw, 2), m.arrived, wp, fmt(m.force, 1), fmt(m.disp, 3),
            fmt(m.eff_paper, 3), fmt(m.eff_paper_se, 3), fmt(m.eff, 3), fmt(m.eff_std, 3), fmt(m.leg_force, 1), p
        ));
    }
    if sums.iter().filter(|m| m.eff_paper.is_some()).count() >= 2 {
        s.push_str(&format!(
            "\nEfficiency ordering, the paper's efficiency (\">\" where the gap exceeds two standard errors of the difference, else \"≈\"): {}.\n",
            efficiency_ordering(sums, Efficiency::Paper)
        ));
        s.push_str(&format!("\nThe same by the per-trial mean over the touches: {}.\n", efficiency_ordering(sums, Efficiency::PerTrialMean)));
    }
    s.push_str("\nPosition and yaw errors: *at arrival* when navigation first reported the goal reached (inside 0.10 m and 10°, the route behind it), before any docking; *at switch* at the switch to pedipulation. Each over the trials that got there (n); the others failed on the way and are counted under Failures, never averaged in.\n");
    s.push_str(DEFINITIONS);
    let wp_xy: Vec<String> = sums.iter().map(|m| format!("{} {}", m.group, m.wp_xy.iter().map(|v| fmt(*v, 3)).collect::<Vec<_>>().join(" / "))).collect();
    s.push_str(&format!(
        "\nWP0–3 horizontally (the foot's x, y against the waypoint's; CSV columns `wp*_xy_m`), m: {}. Where a waypoint's error above is much larger than this, the foot came under (or over) the point but not to its height.\n",
        wp_xy.join("; ")
    ));
    s.push_str(&format!("\n*moved*: trials whose push moved the rock at least {:.0} cm, touch or not (a light rock slides before the force reaches 25 N).\n", 100.0 * MOVED_M));
    s.push_str(&format!("\n*bumped*: trials whose rock moved more than {:.0} cm before the push began: the approach, or the foot on its way to the home waypoint, hit it.\n", 100.0 * BUMPED_M));
    let leaned: Vec<String> = sums.iter().filter(|m| m.body_on_rock > 0).map(|m| format!("{} {} of {}", m.group, m.body_on_rock, m.n)).collect();
    s.push_str(&format!(
        "\nTrunk, hip or thigh on the rock (no fall: the trial went on; CSV column `body_on_rock_in`, the phase): {}.\n",
        if leaned.is_empty() { "none".to_string() } else { leaned.join(", ") }
    ));
    s.push_str("\nTouches by the force a steady push needs to slide the rock (μ·m·g·cos slope, sim truth; CSV column `slide_force_n`), all groups, trials that pushed:\n\n");
    s.push_str("| slides at (N) | pushed | touch | moved | mean peak force (N) |\n|---|---|---|---|---|\n");
    for b in slide {
        let range = if b.hi_n.is_finite() { format!("{:.1}–{:.1}", b.lo_n, b.hi_n) } else { format!("≥ {:.1}", b.lo_n) };
        s.push_str(&format!("| {range} | {} | {} | {} | {} |\n", b.pushed, b.touch, b.moved, fmt(b.force, 1)));
    }
    s.push_str("\nFailures (kind in phase: count):\n\n");
    for m in sums {
        for (k, v) in &m.failures {
            s.push_str(&format!("- {}: {k}: {v}\n", m.group));
        }
    }
    if sums.iter().all(|m| m.failures.is_empty()) {
        s.push_str("- none\n");
    }
    if name == "trials" {
        s.push_str("\nPaper (Table III, 14 real trials): pos err 0.12 m, yaw err 16.37°, touch 12/14 (86 %), WP 0.04 / 0.10 / 0.06 / 0.04 m, max force 33 N, displacement 0.17 m, efficiency 0.51 (ratio of the means; the mean of its twelve per-trial ratios is 0.57).\n");
    }
    if name == "contact-point" {
        s.push_str("\nPaper (Figure 5, 50 trials each): efficiency ordering closest-to-foot > closest-to-base > centre (numbers only in the figure; its error bars are one standard deviation, so per-trial efficiencies).\n");
    }
    std::fs::write(path, s).with_context(|| format!("writing {}", path.display()))
}

const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

fn write_png(path: &Path, name: &str, sums: &[Summary]) -> Result<()> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).map_err(|_| anyhow::anyhow!("font"))?;
    let root = BitMapBackend::new(path, (900, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let ours: Vec<f64> = sums.iter().map(|m| m.eff_paper.unwrap_or(0.0)).collect();
    let theirs: Vec<Option<f64>> = sums.iter().map(|m| paper(name, &m.group).map(|p| p.2)).collect();
    let top = ours.iter().chain(theirs.iter().flatten()).copied().fold(0.1f64, f64::max) * 1.25;
    let n = sums.len();
    let mut chart = ChartBuilder::on(&root)
        .margin(15)
        .caption(format!("felis experiment {name}: efficiency (100 · mean disp / mean max force) ± se, blue ours, grey paper"), ("sans-serif", 18))
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..n as f64, 0f64..top)?;
    // Group names centred under their bars (the mesh's own x ticks fall where plotters puts them).
    chart.configure_mesh().disable_x_mesh().x_labels(0).y_desc("efficiency").draw()?;
    let label_style = TextStyle::from(("sans-serif", 14)).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Top,
    ));
    for (i, m) in sums.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
        root.draw(&Text::new(m.group.clone(), (px, py + 6), label_style.clone()))?;
    }
    for (i, m) in sums.iter().enumerate() {
        let x = i as f64;
        chart.draw_series(std::iter::once(Rectangle::new([(x + 0.15, 0.0), (x + 0.5, ours[i])], BLUE.filled())))?;
        if let (Some(e), Some(sd)) = (m.eff_paper, m.eff_paper_se) {
            chart.draw_series(std::iter::once(PathElement::new(vec![(x + 0.325, (e - sd).max(0.0)), (x + 0.325, e + sd)], BLACK)))?;
        }
        if let Some(p) = theirs[i] {
            chart.draw_series(std::iter::once(Rectangle::new([(x + 0.5, 0.0), (x + 0.85, p)], RGBColor(160, 160, 160).filled())))?;
        }
    }
    root.present()?;
    Ok(())
}

/// An experiment's summary as JSON (`NAME-summary.json` beside the CSV): what `felis experiment
/// presets` reads.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
struct RunSummary {
    experiment: String,
    preset: Preset,
    scenario: String,
    seed: u64,
    /// The last world seed (trial i of a group runs world `seed + i`, or of the whole run for approach).
    last_seed: u64,
    /// The command that reran it.
    command: String,
    navigation: NavigationMode,
    trials: usize,
    groups: Vec<Summary>,
}

/// The command that reruns an experiment (its options that change the trials).
fn command_line(name: &str, c: &Common, trials: usize) -> String {
    let mut s = format!("felis experiment {name} --seed {}", c.seed);
    if let Some(n) = c.trials {
        s.push_str(&format!(" --trials {n}"));
    } else {
        s.push_str(&format!(" ({trials} trials)"));
    }
    let flags: [(&str, Option<String>); 7] = [
        ("--preset", c.settings.preset.map(|p| p.name().to_string())),
        ("--scenario", c.scenario.clone()),
        ("--strategy", c.strategy.map(|s| s.name().to_string())),
        ("--config", c.settings.config.as_ref().map(|p| p.display().to_string())),
        ("--navigation-onnx", c.settings.navigation_onnx.as_ref().map(|p| p.display().to_string())),
        ("--locomotion-onnx", c.settings.locomotion_onnx.as_ref().map(|p| p.display().to_string())),
        ("--pedipulation-onnx", c.settings.pedipulation_onnx.as_ref().map(|p| p.display().to_string())),
    ];
    for (k, v) in flags {
        if let Some(v) = v {
            s.push_str(&format!(" {k} {v}"));
        }
    }
    if c.settings.navigation == NavigationMode::Teleport {
        s.push_str(" --navigation teleport");
    }
    if c.settings.state.state == crate::estimation::StateSource::Estimate {
        s.push_str(" --state estimate");
        if let Some(p) = &c.settings.state.estimator_config {
            s.push_str(&format!(" --estimator-config {}", p.display()));
        }
    }
    s
}

/// The default output folder: `experiments/NAME`, `experiments/NAME-paper` under `--preset paper`.
fn default_out(name: &str, preset: Preset) -> String {
    match preset {
        Preset::Paper if name != "preset-ablation" => format!("experiments/{name}-paper"),
        _ => format!("experiments/{name}"),
    }
}

/// The summary of experiment `name` under `preset` in DIR/NAME[-paper][SUFFIX].
fn read_summary(dir: &Path, name: &str, preset: Preset, suffix: &str) -> Result<RunSummary> {
    let folder = match preset {
        Preset::Felis => dir.join(format!("{name}{suffix}")),
        Preset::Paper => dir.join(format!("{name}-paper{suffix}")),
    };
    let path = folder.join(format!("{name}-summary.json"));
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {} (run `felis experiment {name}{}` first)", path.display(), if preset == Preset::Paper { " --preset paper" } else { "" }))?;
    let s: RunSummary = serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    anyhow::ensure!(s.preset == preset && s.experiment == name, "{} holds experiment {} under preset {}", path.display(), s.experiment, s.preset.name());
    Ok(s)
}

/// "0.123 ± 0.045" or "-".
fn pm(v: Option<f64>, e: Option<f64>) -> String {
    match v {
        Some(v) => format!("{v:.3} ± {}", fmt(e, 3)),
        None => "-".into(),
    }
}

/// "N trials, scenario S, seeds A–B: `command`".
fn provenance(r: &RunSummary) -> String {
    format!("{} trials, scenario {}, world seeds {}–{} (`{}`)", r.trials, r.scenario, r.seed, r.last_seed, r.command)
}

/// Table I's section of `presets_markdown` for one pair of runs (paper preset, felis preset).
fn approach_section(title: &str, runs: [&RunSummary; 2]) -> String {
    let mut s = format!("\n## {title}\n\n`--preset paper`: {}. `--preset felis`: {}. Efficiency the paper's way ± se per 45° bucket of pushing heading; Algorithm 1's heading is 225°.\n\n", provenance(runs[0]), provenance(runs[1]));
    s.push_str("| heading (°) | paper | `--preset paper` (touch / pushed) | `--preset felis` (touch / pushed) |\n|---|---|---|---|\n");
    let cell = |m: Option<&Summary>| m.map_or("-".into(), |m| format!("{} ({} / {})", pm(m.eff_paper, m.eff_paper_se), m.touch, m.pushed));
    for g in &runs[0].groups {
        let other = runs[1].groups.iter().find(|m| m.group == g.group);
        s.push_str(&format!("| {} | {} | {} | {} |\n", g.group, paper("approach", &g.group).map_or("-".into(), |p| format!("{:.4}", p.2)), cell(Some(g)), cell(other)));
    }
    s.push_str(&format!(
        "\nOrderings (\">\" beyond two standard errors of the gap, else \"≈\"):\n\n- paper: 225-270 > 180-225 > 135-180 > 270-315 > 315-360 > 090-135 > 045-090 > 000-045 (no errors given)\n- `--preset paper`: {}\n- `--preset felis`: {}\n",
        efficiency_ordering(&runs[0].groups, Efficiency::Paper),
        efficiency_ordering(&runs[1].groups, Efficiency::Paper)
    ));
    s
}

/// Figure 5's section of `presets_markdown` for one pair of runs (paper preset, felis preset).
fn contact_section(title: &str, runs: [&RunSummary; 2]) -> String {
    let mut s = format!("\n## {title}\n\n`--preset paper`: {}. `--preset felis`: {}. The paper gives no numbers, only the ordering closest-to-foot > closest-to-base > centre; its error bars are one standard deviation, so its bars are likely per-trial means.\n\n", provenance(runs[0]), provenance(runs[1]));
    s.push_str("| strategy | `--preset paper`: paper's way ± se | per-trial mean ± sd | touch / pushed | `--preset felis`: paper's way ± se | per-trial mean ± sd | touch / pushed |\n|---|---|---|---|---|---|---|\n");
    let cells = |m: Option<&Summary>| m.map_or("- | - | -".into(), |m| format!("{} | {} | {} / {}", pm(m.eff_paper, m.eff_paper_se), pm(m.eff, m.eff_std), m.touch, m.pushed));
    for g in &runs[0].groups {
        let f = runs[1].groups.iter().find(|m| m.group == g.group);
        s.push_str(&format!("| {} | {} | {} |\n", g.group, cells(Some(g)), cells(f)));
    }
    s.push_str(&format!(
        "\nOrderings:\n\n- paper: closest-to-foot > closest-to-base > centre\n- `--preset paper`, the paper's way: {}; per-trial mean: {}\n- `--preset felis`, the paper's way: {}; per-trial mean: {}\n",
        efficiency_ordering(&runs[0].groups, Efficiency::Paper),
        efficiency_ordering(&runs[0].groups, Efficiency::PerTrialMean),
        efficiency_ordering(&runs[1].groups, Efficiency::Paper),
        efficiency_ordering(&runs[1].groups, Efficiency::PerTrialMean)
    ));
    s
}

/// The comparison of `felis experiment presets` as Markdown: Table III, Table I and Figure 5, and
/// the same on more worlds where those runs are given.
fn presets_markdown(trials: [&RunSummary; 2], approach: [&RunSummary; 2], contact: [&RunSummary; 2], more: &[(&str, [&RunSummary; 2])]) -> String {
    let mut s = String::from("# The paper, `--preset paper` and `--preset felis` side by side\n\nWritten by `felis experiment presets` from the experiments' summaries (`NAME-summary.json`); every figure of ours is computed the paper's way (`mission::metrics`: the foot sensor's rise over idle for touch and max force, efficiency as 100 · mean displacement / mean max force over the trials that pushed, a trial without a touch counting 0), ± its standard error. *per-trial mean* is ours: the mean of the touches' own ratios. `--preset paper`'s settings and what stays ours: `mission::preset`.\n\n");
    s.push_str(&format!("## Table III (`felis experiment trials`)\n\n`--preset paper`: {}. `--preset felis`: {}.\n\n", provenance(trials[0]), provenance(trials[1])));
    s.push_str("| | paper (14 real trials) | `--preset paper` | `--preset felis` |\n|---|---|---|---|\n");
    let (p, f) = (&trials[0].groups[0], &trials[1].groups[0]);
    let row = |label: &str, paper: &str, get: &dyn Fn(&Summary) -> String| format!("| {label} | {paper} | {} | {} |\n", get(p), get(f));
    s.push_str(&row("trials / done / pushed", "14 / 14 / 14", &|m| format!("{} / {} / {}", m.n, m.done, m.pushed)));
    s.push_str(&row("touch", "12 (86 %)", &|m| format!("{} ({:.0} % of pushed)", m.touch, 100.0 * m.touch as f64 / m.pushed.max(1) as f64)));
    s.push_str(&row("touches off the rock (ground) / foot met the rock with ≥ 25 N (sim truth, ours)", "-", &|m| format!("{} / {}", m.touch_off_rock, m.foot_rock_touch)));
    s.push_str(&row("pos / yaw error at arrival (m, °; n)", "0.12 / 16.37", &|m| format!("{} / {} ({})", fmt(m.pos_nav, 3), fmt(m.yaw_nav, 2), m.arrived_nav)));
    s.push_str(&row("pos / yaw error at the switch (m, °; n)", "-", &|m| format!("{} / {} ({})", fmt(m.pos, 3), fmt(m.yaw, 2), m.arrived)));
    s.push_str(&row("WP0–3 (m)", "0.04 / 0.10 / 0.06 / 0.04", &|m| m.wp.iter().map(|v| fmt(*v, 3)).collect::<Vec<_>>().join(" / ")));
    s.push_str(&row("max force (N)", "33", &|m| fmt(m.force, 1)));
    s.push_str(&row("displacement (m)", "0.17", &|m| fmt(m.disp, 3)));
    s.push_str(&row("**efficiency (paper's way)**", "**0.51**", &|m| format!("**{}**", pm(m.eff_paper, m.eff_paper_se))));
    s.push_str(&row("efficiency, per-trial mean (ours)", "0.57", &|m| pm(m.eff, m.eff_se)));
    s.push_str(&approach_section("Table I (`felis experiment approach`)", approach));
    s.push_str(&contact_section("Figure 5 (`felis experiment contact-point`, flat ground)", contact));
    for (title, runs) in more {
        s.push_str(&if runs[0].experiment == "approach" { approach_section(title, *runs) } else { contact_section(title, *runs) });
    }
    s
}

/// Runs `felis experiment ...`.
pub fn run(target: ExperimentTarget) -> Result<()> {
    let (name, c) = match target {
        ExperimentTarget::Trials(c) => ("trials", c),
        ExperimentTarget::Approach(c) => ("approach", c),
        ExperimentTarget::ContactPoint(c) => ("contact-point", c),
        ExperimentTarget::SplineDuration(c) => ("spline-duration", c),
        ExperimentTarget::PresetAblation(c) => ("preset-ablation", c),
        ExperimentTarget::Presets { dir } => {
            let read = |name: &str, suffix: &str| -> Result<[RunSummary; 2]> { Ok([read_summary(&dir, name, Preset::Paper, suffix)?, read_summary(&dir, name, Preset::Felis, suffix)?]) };
            let (t, a, k) = (read("trials", "")?, read("approach", "")?, read("contact-point", "")?);
            // The same experiments on more worlds, where both presets' runs are there.
            let a2 = read("approach", "-seed1000").ok();
            let k2 = read("contact-point", "-seed1000").ok();
            let mut more = Vec::new();
            if let Some(r) = &a2 {
                more.push(("Table I on more worlds", [&r[0], &r[1]]));
            }
            if let Some(r) = &k2 {
                more.push(("Figure 5 on more worlds (flat ground)", [&r[0], &r[1]]));
            }
            let md = presets_markdown([&t[0], &t[1]], [&a[0], &a[1]], [&k[0], &k[1]], &more);
            let path = dir.join("presets.md");
            std::fs::write(&path, &md).with_context(|| format!("writing {}", path.display()))?;
            println!("{md}\nwrote {}", path.display());
            return Ok(());
        }
    };
    anyhow::ensure!(c.trials != Some(0), "--trials must be at least 1");
    let (specs, custom) = specs(name, &c)?;
    let policies = Policies::load(&specs[0].cfg);
    let scenarios: BTreeMap<String, Scenario> = {
        let mut m = BTreeMap::new();
        for s in &specs {
            if !m.contains_key(&s.scenario) {
                let sc = match (&custom, s.scenario.as_str()) {
                    (Some(sc), "default-225") => sc.clone(),
                    _ => Scenario::load(&s.scenario)?,
                };
                m.insert(s.scenario.clone(), sc);
            }
        }
        m
    };
    let preset = specs[0].cfg.preset;
    let out = c.out.clone().unwrap_or_else(|| PathBuf::from(default_out(name, preset)));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(c.jobs.unwrap_or(0)).build()?;
    let bar = (!c.quiet).then(|| {
        let b = indicatif::ProgressBar::new(specs.len() as u64);
        b.set_style(indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} trials").expect("valid template"));
        b
    });
    let started = std::time::Instant::now();
    let rows: Vec<Row> = pool.install(|| {
        specs
            .par_iter()
            .map(|s| -> Result<Row> {
                let mut m = c.settings.mission(&scenarios[&s.scenario], &s.scenario, s.seed, s.cfg.clone(), policies.clone())?;
                let report = match &c.record {
                    None => m.run(),
                    Some(dir) => {
                        let to = MissionRecordTo {
                            dir: dir.clone(),
                            stem: Some(format!("{name}_{}_seed{}", s.group, s.seed)),
                            command: format!("felis experiment {name}"),
                            extra: [("experiment".to_string(), name.to_string()), ("group".to_string(), s.group.clone())].into(),
                        };
                        let (report, summary) = super::record::record_mission(&mut m, &s.scenario, s.seed, &to);
                        if !summary.recorded {
                            tracing::warn!(seed = s.seed, group = %s.group, reason = ?summary.unrecorded_reason, "trial not recorded");
                        }
                        report
                    }
                };
                if let Some(b) = &bar {
                    b.inc(1);
                }
                Ok(Row { group: s.group.clone(), report })
            })
            .collect::<Result<Vec<Row>>>()
    })?;
    if let Some(b) = bar {
        b.finish();
    }
    let wall = started.elapsed().as_secs_f64();
    let sim: f64 = rows.iter().map(|r| r.report.sim_s).sum();
    let mut groups: Vec<String> = Vec::new();
    for r in &rows {
        if !groups.contains(&r.group) {
            groups.push(r.group.clone());
        }
    }
    groups.sort();
    let sums: Vec<Summary> = groups.iter().map(|g| summarise(g, &rows.iter().filter(|r| &r.group == g).collect::<Vec<_>>())).collect();
    write_csv(&out.join(format!("{name}.csv")), &rows)?;
    let note = match (name, specs[0].scenario.as_str()) {
        ("approach", _) => "Slope vector (the ground normal's horizontal part, downhill) at 225°: the plane rises toward 45°. Pushing heading forced into each 45° bucket (world frame), closest-to-base contact. Algorithm 1's heading, the downhill push, is 225°: the border of buckets 180-225 and 225-270.".to_string(),
        ("contact-point", "flat") => "Flat ground, the same worlds for each strategy.".to_string(),
        ("preset-ablation", sc) => format!("Scenario {sc}, the same worlds for each group. Group 0 is `--preset paper`, 8 is `--preset felis`; groups 1–7 are `--preset paper` with one of `felis`'s settings swapped in (`cli::experiment::ABLATION`): T = 1.0 s; the approach route with docking; re-planning; the plane-fit slope; the world-frame spline; the 0.5 s home ramp; the ±0.6 navigation clip. Not in the paper."),
        ("contact-point", sc) => format!("Scenario {sc}, the same worlds for each strategy."),
        ("spline-duration", sc) => format!(
            "Scenario {sc}, the same worlds for each spline duration T (group TN.NNs; Algorithm 2's knots at 0, T/3, 2T/3, T). Not in the paper: the authors' launch pushes in 4 s (go2_rl_ws `push_duration_sec`); a shorter T meets the rock faster, which decides how many light rocks reach the 25 N touch before they slide. The missions' default is 1.0 s (`affordance::spline::DEFAULT_DURATION_S`), chosen with the base-pose offset p_ee,d and the home ramp."
        ),
        (_, "default") => "Scenario default: slopes 4–10°, random rocks.".to_string(),
        (_, sc) => format!("Scenario {sc}."),
    };
    let slide = by_slide_force(&rows.iter().collect::<Vec<_>>());
    let header = Header { name, command: command_line(name, &c, rows.len()), navigation: c.settings.navigation, preset: (name != "preset-ablation").then_some(preset), note };
    write_markdown(&out.join(format!("{name}.md")), &header, &sums, &slide)?;
    let last_seed = specs.iter().map(|s| s.seed).max().unwrap_or(c.seed);
    let summary = RunSummary { experiment: name.to_string(), preset, scenario: specs[0].scenario.clone(), seed: c.seed, last_seed, command: command_line(name, &c, rows.len()), navigation: c.settings.navigation, trials: rows.len(), groups: sums.clone() };
    let json = out.join(format!("{name}-summary.json"));
    std::fs::write(&json, serde_json::to_string_pretty(&summary)? + "\n").with_context(|| format!("writing {}", json.display()))?;
    write_png(&out.join(format!("{name}.png")), name, &sums)?;
    for m in &sums {
        println!(
            "{:>16}: {}/{} done, {} touches, efficiency (paper's way) {} ± {}, per-trial mean {} (paper {})",
            m.group, m.done, m.n, m.touch, fmt(m.eff_paper, 3), fmt(m.eff_paper_se, 3), fmt(m.eff, 3), paper(name, &m.group).map_or("-".into(), |p| format!("{:.4}", p.2))
        );
    }
    println!("{} trials, {sim:.0} sim s in {wall:.1} wall s ({:.1}× real time); wrote {}", rows.len(), sim / wall.max(1e-9), out.display());
    if let Some(dir) = &c.record {
        println!("trial recordings in {} (index {})", dir.display(), crate::record::TrialIndex::in_dir(dir).path().display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::mission::Settings;
    use super::*;

    /// The options of a command line that names none.
    fn common() -> Common {
        Common { trials: None, seed: 0, jobs: None, out: None, settings: Settings::default(), strategy: None, scenario: None, quiet: true, record: None }
    }

    #[test]
    fn buckets_and_the_papers_table_line_up() {
        assert_eq!(bucket_name(0), "000-045");
        assert_eq!(bucket_name(7), "315-360");
        assert_eq!(paper("approach", "225-270"), Some((41.23, 0.2020, 0.4894)));
        assert_eq!(paper("approach", "all"), None);
        assert_eq!(paper("contact-point", "centre"), None);
    }

    #[test]
    fn approach_specs_force_each_bucket_and_the_scenario_slope_direction() {
        let c = Common { trials: Some(16), seed: 3, settings: Settings { navigation: NavigationMode::Teleport, ..Settings::default() }, ..common() };
        let (v, scenario) = specs("approach", &c).unwrap();
        assert_eq!(v.len(), 16);
        for (i, s) in v.iter().enumerate() {
            let h = s.cfg.push_heading_deg.unwrap();
            let b = i % BUCKETS;
            assert!(h >= 45.0 * b as f64 && h < 45.0 * (b + 1) as f64, "trial {i}: {h}° not in {}", s.group);
            assert_eq!(s.seed, 3 + i as u64);
        }
        let w = scenario.unwrap().draw(1);
        // Slope vector 225° (downhill): the ascent toward 45°, Algorithm 1's downhill heading 225°.
        assert!((w.slope_dir_rad.to_degrees() - 45.0).abs() < 1e-9);
        let up = nalgebra::UnitVector2::new_normalize(nalgebra::Vector2::new(w.slope_dir_rad.cos(), w.slope_dir_rad.sin()));
        let o = nalgebra::Point3::origin();
        let (psi, _) = crate::affordance::base_pose::push_heading(Some(up), w.slope_rad, &o, &o, &Default::default());
        assert!((psi.to_degrees().rem_euclid(360.0) - 225.0).abs() < 1e-9, "{}", psi.to_degrees());
        assert!(specs("nonsense", &c).is_err());
        // --strategy: trials and approach take it, contact-point (all three) refuses it.
        let foot = Common { strategy: Some(Strategy::ClosestToFoot), ..c.clone() };
        let (v, _) = specs("trials", &foot).unwrap();
        assert!(v.iter().all(|s| s.cfg.strategy() == Strategy::ClosestToFoot));
        let (v, _) = specs("approach", &foot).unwrap();
        assert!(v.iter().all(|s| s.cfg.strategy() == Strategy::ClosestToFoot));
        // --scenario: trials and contact-point take it, approach (its own world) refuses it.
        let slope8 = Common { scenario: Some("slope8".into()), strategy: None, ..c.clone() };
        assert!(specs("trials", &slope8).unwrap().0.iter().all(|s| s.scenario == "slope8"));
        assert!(specs("approach", &slope8).is_err());
        let refused = specs("contact-point", &foot).err().expect("contact-point refuses --strategy");
        assert!(refused.to_string().contains("--strategy"), "{refused}");
    }

    #[test]
    fn spline_duration_specs_run_the_same_worlds_at_each_duration() {
        let c = Common { trials: Some(3), seed: 7, ..common() };
        let (v, custom) = specs("spline-duration", &c).unwrap();
        assert!(custom.is_none());
        assert_eq!(v.len(), 3 * SPLINE_DURATIONS_S.len());
        for (k, t_s) in SPLINE_DURATIONS_S.iter().enumerate() {
            let group = &v[3 * k..3 * (k + 1)];
            assert!(group.iter().all(|s| s.group == duration_group(*t_s) && s.cfg.pipeline.affordance.spline.duration_s == *t_s && s.scenario == "default"));
            assert_eq!(group.iter().map(|s| s.seed).collect::<Vec<_>>(), vec![7, 8, 9], "the same worlds for every T");
        }
        assert_eq!(duration_group(1.5), "T1.50s");
        assert_eq!(duration_group(1.25), "T1.25s");
        let mut names: Vec<String> = SPLINE_DURATIONS_S.iter().map(|t| duration_group(*t)).collect();
        names.sort();
        assert_eq!(names, SPLINE_DURATIONS_S.iter().map(|t| duration_group(*t)).collect::<Vec<_>>(), "groups sort in T's order");
    }

    #[test]
    fn a_summary_counts_touches_moved_rocks_bumps_and_leaning_apart() {
        use crate::mission::report::test_support::report;
        // A touch that moved the rock 0.2 m; a push under 25 N that moved it 0.05 m with the
        // trunk on the rock; a push that left it (1 cm) after the approach had bumped it 3 cm.
        let touch = report(None);
        let mut slid = report(None);
        slid.table.touch = false;
        slid.table.max_force_n = Some(18.0);
        slid.table.displacement_m = Some(0.05);
        slid.table.efficiency = None;
        slid.body_on_rock_in = Some(Phase::Push);
        let mut stuck = slid.clone();
        stuck.body_on_rock_in = None;
        stuck.table.displacement_m = Some(0.01);
        stuck.table.rock_moved_before_push_m = Some(0.03);
        let mut never = report(None);
        never.table = crate::mission::metrics::table_row(&[], &Default::default());
        never.table.position_error_m = Some(0.5);
        let f = crate::mission::Failure::TimeLimit { limit_s: 90.0 };
        never.failure = Some(crate::mission::report::FailureReport { phase: Phase::Navigate, reason: f.to_string(), detail: f });
        let rows: Vec<Row> = [touch, slid, stuck, never].into_iter().map(|report| Row { group: "all".into(), report }).collect();
        let s = summarise("all", &rows.iter().collect::<Vec<_>>());
        assert_eq!((s.n, s.done, s.pushed, s.touch, s.moved, s.bumped, s.body_on_rock), (4, 3, 3, 1, 2, 1, 1));
        // The per-trial mean is the touches' only (the paper prints "-" for the others); the paper's
        // efficiency counts the two pushes without a touch with displacement 0 and their 18 N:
        // 100 · (0.2 / 3) / ((40 + 18 + 18) / 3) = 0.263.
        assert_eq!(s.eff, Some(0.5));
        assert!((s.eff_paper.unwrap() - 100.0 * 0.2 / 76.0).abs() < 1e-12, "{:?}", s.eff_paper);
        assert!((s.disp.unwrap() - 0.2 / 3.0).abs() < 1e-12 && (s.force.unwrap() - 76.0 / 3.0).abs() < 1e-12);
        // The trial that failed on the way has no pose error at the switch: 3 arrived, not 4.
        assert_eq!((s.arrived, s.pos), (3, Some(0.02)));
        assert_eq!((s.arrived_nav, s.pos_nav), (3, Some(0.06)));
        // The three pushes met the rock with 41 N each (sim truth); the touch among them is on the rock.
        assert_eq!((s.foot_rock_touch, s.touch_off_rock), (3, 0));
        // A touch whose foot met the rock with 10 N only: the sensor's rise came from the ground.
        let mut stamp = report(None);
        stamp.table.foot_rock_force_max_n = Some(10.0);
        let rows = [Row { group: "all".into(), report: stamp }];
        let s = summarise("all", &rows.iter().collect::<Vec<_>>());
        assert_eq!((s.touch, s.foot_rock_touch, s.touch_off_rock), (1, 0, 1));
    }

    #[test]
    fn touches_are_counted_by_the_force_that_slides_the_rock() {
        use crate::mission::report::test_support::report;
        let with = |slide: f64, force: Option<f64>, disp: f64| {
            let mut r = report(None);
            r.rock.as_mut().unwrap().slide_force_n = slide;
            r.table.max_force_n = force;
            r.table.touch = force.is_some_and(|f| f > 25.0);
            r.table.displacement_m = force.map(|_| disp);
            Row { group: "all".into(), report: r }
        };
        // Light (8 N): one slid 5 cm at 15 N, one touched at 30 N; middle (20 N): one touched at
        // 40 N, one never pushed (aborted: not counted); heavy (25 N, on the edge): pressed at
        // 28 N, moved 1 cm. A trial without a rock is in no bucket.
        let mut none = report(None);
        none.rock = None;
        let rows = [with(8.0, Some(15.0), 0.05), with(8.0, Some(30.0), 0.1), with(20.0, Some(40.0), 0.0), with(20.0, None, 0.0), with(25.0, Some(28.0), 0.01), Row { group: "all".into(), report: none }];
        let b = by_slide_force(&rows.iter().collect::<Vec<_>>());
        assert_eq!(b.len(), 3);
        assert_eq!((b[0].pushed, b[0].touch, b[0].moved, b[0].force), (2, 1, 2, Some(22.5)));
        assert_eq!((b[1].pushed, b[1].touch, b[1].moved, b[1].force), (1, 1, 0, Some(40.0)));
        assert_eq!((b[2].lo_n, b[2].pushed, b[2].touch, b[2].moved), (25.0, 1, 1, 0));
    }

    #[test]
    fn an_efficiency_gap_within_two_standard_errors_is_no_ordering() {
        use crate::mission::report::test_support::report;
        let group = |name: &str, effs: &[f64]| {
            let rows: Vec<Row> = effs
                .iter()
                .map(|e| {
                    // 40 N, the displacement that gives efficiency e.
                    let mut r = report(None);
                    r.table.displacement_m = Some(e * 40.0 / 100.0);
                    Row { group: name.into(), report: r }
                })
                .collect();
            summarise(name, &rows.iter().collect::<Vec<_>>())
        };
        // Means 0.30, 0.20 (se 0.01 each: a gap of 7 se) and 0.19 (se 0.01: under one).
        let a = group("a", &[0.29, 0.31]);
        let b = group("b", &[0.19, 0.21]);
        let c = group("c", &[0.18, 0.20]);
        assert_eq!(
            efficiency_ordering(&[c, a, b], Efficiency::PerTrialMean),
            "a > b (gap 0.100, 7.1 se) ≈ c (gap 0.010, 0.7 se); first against last: a > c (gap 0.110, 7.8 se)"
        );
        let (a, b) = (group("a", &[0.29, 0.31]), group("b", &[0.19, 0.21]));
        assert_eq!(efficiency_ordering(&[b, a], Efficiency::PerTrialMean), "a > b (gap 0.100, 7.1 se)", "two groups: no first-against-last");
        assert_eq!(efficiency_ordering(&[], Efficiency::Paper), "");
    }

    #[test]
    fn the_presets_table_sets_the_papers_figures_beside_both_presets() {
        use crate::mission::report::test_support::report;
        let run = |name: &str, preset: Preset, groups: &[&str], disp: f64| {
            let rows: Vec<Row> = groups.iter().map(|g| {
                let mut r = report(None);
                r.table.displacement_m = Some(disp);
                Row { group: g.to_string(), report: r }
            }).collect();
            let sums = groups.iter().map(|g| summarise(g, &rows.iter().filter(|r| &r.group == g).collect::<Vec<_>>())).collect();
            RunSummary { experiment: name.into(), preset, scenario: "flat".into(), seed: 0, last_seed: 0, command: String::new(), navigation: NavigationMode::Policy, trials: rows.len(), groups: sums }
        };
        let buckets: Vec<String> = (0..BUCKETS).map(bucket_name).collect();
        let buckets: Vec<&str> = buckets.iter().map(String::as_str).collect();
        let strategies = ["centre", "closest-to-base", "closest-to-foot"];
        let t = [run("trials", Preset::Paper, &["all"], 0.1), run("trials", Preset::Felis, &["all"], 0.2)];
        let a = [run("approach", Preset::Paper, &buckets, 0.1), run("approach", Preset::Felis, &buckets, 0.2)];
        let k = [run("contact-point", Preset::Paper, &strategies, 0.1), run("contact-point", Preset::Felis, &strategies, 0.2)];
        let md = presets_markdown([&t[0], &t[1]], [&a[0], &a[1]], [&k[0], &k[1]], &[("Figure 5 on more worlds", [&k[0], &k[1]])]);
        // 100 · 0.1 / 40 = 0.25 under the paper preset, 0.5 under ours, beside the paper's 0.51.
        assert!(md.contains("| **efficiency (paper's way)** | **0.51** | **0.250 ± -** | **0.500 ± -** |"), "{md}");
        assert!(md.contains("| 225-270 | 0.4894 | 0.250 ± - (1 / 1) | 0.500 ± - (1 / 1) |"), "{md}");
        assert!(md.contains("| closest-to-foot | 0.250 ± - | 0.250 ± 0.000 | 1 / 1 | 0.500 ± - | 0.500 ± 0.000 | 1 / 1 |"), "{md}");
        assert_eq!(md.matches("| closest-to-foot |").count(), 2, "Figure 5 and its runs on more worlds");
        // A summary round-trips through its JSON, and a folder holding the other preset is refused.
        let dir = std::env::temp_dir().join(format!("felis-presets-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("trials-paper")).unwrap();
        std::fs::write(dir.join("trials-paper/trials-summary.json"), serde_json::to_string(&t[1]).unwrap()).unwrap();
        assert!(read_summary(&dir, "trials", Preset::Paper, "").unwrap_err().to_string().contains("under preset felis"));
        std::fs::write(dir.join("trials-paper/trials-summary.json"), serde_json::to_string(&t[0]).unwrap()).unwrap();
        assert_eq!(read_summary(&dir, "trials", Preset::Paper, "").unwrap().groups[0].eff_paper, t[0].groups[0].eff_paper);
        assert!(read_summary(&dir, "approach", Preset::Felis, "").is_err());
        assert!(read_summary(&dir, "trials", Preset::Paper, "-seed1000").is_err());
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(default_out("trials", Preset::Paper), "experiments/trials-paper");
        assert_eq!(default_out("preset-ablation", Preset::Paper), "experiments/preset-ablation");
    }

    #[test]
    fn the_preset_ablation_swaps_one_setting_at_a_time_on_the_same_worlds() {
        let c = Common { trials: Some(2), seed: 5, ..common() };
        let (v, _) = specs("preset-ablation", &c).unwrap();
        assert_eq!(v.len(), 2 * ABLATION.len());
        let cfg = |g: &str| v.iter().find(|s| s.group == g).unwrap().cfg.clone();
        // Experiments confirm every step themselves.
        let (paper, felis) = (MissionConfig { auto_confirm: true, ..Preset::Paper.config() }, MissionConfig { auto_confirm: true, ..Preset::Felis.config() });
        assert_eq!(cfg("0-paper"), paper);
        assert_eq!(cfg("8-felis"), felis);
        let t1 = cfg("1-T1.0s");
        assert_eq!(t1.pipeline.affordance.spline.duration_s, felis.pipeline.affordance.spline.duration_s);
        let mut back = t1.clone();
        back.pipeline.affordance.spline.duration_s = paper.pipeline.affordance.spline.duration_s;
        assert_eq!(back, paper, "one setting swapped, nothing else");
        let route = cfg("2-route+docking");
        assert!(route.approach.enabled && route.dock.enabled && route.converge_s == felis.converge_s && route.push_frame == paper.push_frame);
        assert!(v.iter().filter(|s| s.group == "5-world-frame").map(|s| s.seed).eq([5, 6]), "the same worlds in every group");
        let paper = Common { settings: Settings { preset: Some(Preset::Paper), ..Settings::default() }, ..c.clone() };
        assert!(specs("preset-ablation", &paper).is_err());
        assert_eq!(command_line("trials", &paper, 2), "felis experiment trials --seed 5 --trials 2 --preset paper");
    }

    #[test]
    fn the_mean_of_a_column_skips_failed_trials_instead_of_counting_zeros() {
        assert_eq!(mean(&[]), None);
        assert_eq!(mean(&[1.0, 3.0]), Some(2.0));
        assert_eq!(std(&[1.0, 3.0]), Some(1.0));
        // Sample sd √2 over √2 values.
        assert!((std_err(&[1.0, 3.0]).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(std_err(&[1.0]), None);
        assert_eq!(fmt(None, 2), "-");
    }
}
