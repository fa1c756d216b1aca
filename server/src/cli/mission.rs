//! `felis mission`: one whole trial in simulation, as fast as it runs (issue 8; paper Table III):
//! perceive → base-pose goal → navigate → settle → pedipulate → push → return home, printing
//! Table III's columns, the phases with their durations and the failure (null or its reason).
//! `--record DIR` records the whole trial as one MCAP file plus a `DIR/trials.csv` row (issue 9),
//! failed trials included: the file holds what happened up to the failure.

use std::path::PathBuf;

use anyhow::{Context, Result};

use crate::affordance::Strategy;
use crate::mission::{Mission, MissionConfig, MissionReport, NavigationMode, Policies, Preset};
use crate::sim::Scenario;

/// Arguments of `felis mission`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario and its seed.
    #[command(flatten)]
    pub world: super::WorldArgs,
    /// Contact-point strategy for the push (paper IV, Figure 5).
    #[arg(long, value_parser = strategy_parser())]
    pub strategy: Option<Strategy>,
    /// Give every confirmation (arm navigation, enter pedipulation, trigger push) automatically;
    /// without it the mission waits for them and fails after the confirmation timeout.
    #[arg(long)]
    pub auto: bool,
    /// The mission's settings: preset, config file, policy files, navigation mode.
    #[command(flatten)]
    pub settings: Settings,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also print the wall time and real-time factor (to stderr; they are not deterministic).
    #[arg(long)]
    pub timing: bool,
    /// Record the trial into this folder: one MCAP file (Foxglove opens it) and a row of
    /// DIR/trials.csv (docs/recording.md).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// Write the trial's trace (every policy step: phase, base, FR foot and its command in the
    /// command frame, the rock in the base's heading frame, the FR-foot/rock force; the base is the
    /// simulator's truth, and under `--state estimate` the estimated pose follows in `est_*`) to this
    /// CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Algorithm 1's desired foot position p_ee,d in the base frame, "x,y,z" m (default
    /// 0.35,-0.20,0.15; the paper's mean of the command box is 0.45,-0.20,0.15).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_xyz)]
    pub p_ee_d: Option<[f64; 3]>,
}

/// The mission settings `felis mission` and `felis experiment` share.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct Settings {
    /// The mission defaults: `felis` (ours) or `paper` (the paper's and go2_rl_ws' settings:
    /// `mission::preset`); default `felis`, or the `preset` the config file names.
    #[arg(long, value_enum)]
    pub preset: Option<Preset>,
    /// Mission settings as TOML (`mission::MissionConfig`: thresholds, timings, the route, the
    /// pipeline); keys left out keep the preset's values, the other options override it.
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// How the base reaches the goal: the navigation policy, or placed there (push experiments only).
    #[arg(long, value_enum, default_value = "policy")]
    pub navigation: NavigationMode,
    /// Navigation policy file (default assets/policies/navigation.onnx).
    #[arg(long)]
    pub navigation_onnx: Option<PathBuf>,
    /// Locomotion policy file (default assets/policies/locomotion.onnx, the navigation policy's partner).
    #[arg(long)]
    pub locomotion_onnx: Option<PathBuf>,
    /// Pedipulation policy file (default assets/policies/pedipulation.onnx).
    #[arg(long)]
    pub pedipulation_onnx: Option<PathBuf>,
    /// The base state the policies and the mission read.
    #[command(flatten)]
    pub state: super::StateArgs,
    /// The robot: the embedded simulator or a Go2 over DDS.
    #[command(flatten)]
    pub robot: super::RobotArgs,
}

impl Settings {
    /// The mission config: the config file over the preset (or the preset alone), with the policy
    /// files these options name.
    pub fn mission_config(&self) -> Result<MissionConfig> {
        let mut cfg = MissionConfig::resolve(self.config.as_deref(), self.preset)?;
        for (slot, arg) in [(&mut cfg.navigation_onnx, &self.navigation_onnx), (&mut cfg.locomotion_onnx, &self.locomotion_onnx), (&mut cfg.pedipulation_onnx, &self.pedipulation_onnx)] {
            if let Some(p) = arg {
                slot.clone_from(p);
            }
        }
        Ok(cfg)
    }
}

impl Settings {
    /// A mission in `scenario`'s world drawn with `seed` on the base state `--state` names.
    /// With `--robot dds`, a mission on the Go2 over DDS instead, on the estimate (a robot has no
    /// truth to read).
    pub fn mission(&self, scenario: &Scenario, scenario_name: &str, seed: u64, cfg: MissionConfig, policies: Policies) -> Result<Mission> {
        let est = self.state.estimator()?;
        match self.robot.robot {
            super::RobotKind::Sim => Ok(Mission::with_state(scenario, scenario_name, seed, cfg, policies, self.navigation, self.state.state, &est)?),
            super::RobotKind::Dds => {
                cfg.validate()?;
                if self.navigation != NavigationMode::Policy {
                    anyhow::bail!("--robot dds walks with the navigation policy: --navigation {:?} needs the simulator", self.navigation);
                }
                let bridge = self.robot.bridge();
                let go2 = crate::dds::Go2Robot::connect(bridge.clone()).with_context(|| format!("connecting to the Go2 on DDS domain {} over {}", bridge.dds.domain, bridge.dds.iface))?;
                let robot = crate::estimation::Estimated::new(go2, est);
                Ok(Mission::on(Box::new(robot), "dds", seed, cfg, policies, self.navigation))
            }
        }
    }
}

fn parse_xyz(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s.split(',').map(|t| t.trim().parse::<f64>().map_err(|e| format!("{t:?}: {e}"))).collect::<Result<_, _>>()?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([x, y, z]),
        _ => Err(format!("expected three finite numbers x,y,z, got {s:?}")),
    }
}

/// One row of `--trace`.
#[derive(serde::Serialize)]
struct TraceRow {
    t_s: f64,
    phase: String,
    base_x_w: f64,
    base_y_w: f64,
    base_z_w: f64,
    yaw_rad: f64,
    foot_x: f64,
    foot_y: f64,
    foot_z: f64,
    cmd_x: Option<f64>,
    cmd_y: Option<f64>,
    cmd_z: Option<f64>,
    /// Rock centre relative to the base in the heading frame (x ahead, y left), m.
    rock_x: Option<f64>,
    rock_y: Option<f64>,
    /// The FR foot's force sensor (normal force on the foot geom, ground or rock), N.
    fr_foot_sensor_n: f64,
    /// Its largest over the 5 ms ticks since the previous row, N.
    fr_foot_sensor_peak_n: f64,
    /// The rock's force on the FR foot geom, largest since the previous row, N.
    fr_foot_rock_peak_n: f64,
    /// The rock's force on the FR lower leg (foot or calf), N.
    fr_rock_force_n: f64,
    /// The largest over the 5 ms ticks since the previous row, N.
    fr_rock_peak_n: f64,
    /// The estimated pose the mission steered by (`--state estimate`; empty on truth): world m, rad.
    est_x_w: Option<f64>,
    est_y_w: Option<f64>,
    est_z_w: Option<f64>,
    est_yaw_rad: Option<f64>,
}

fn write_trace(path: &std::path::Path, trace: &[crate::mission::metrics::TraceSample]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    for s in trace {
        let rock = s.p_rock_w.map(|r| {
            let (sy, cy) = s.yaw.sin_cos();
            let (dx, dy) = (r[0] - s.p_base_w[0], r[1] - s.p_base_w[1]);
            (cy * dx + sy * dy, -sy * dx + cy * dy)
        });
        w.serialize(TraceRow {
            t_s: s.t_s,
            phase: format!("{:?}", s.phase),
            base_x_w: s.p_base_w[0],
            base_y_w: s.p_base_w[1],
            base_z_w: s.p_base_w[2],
            yaw_rad: s.yaw,
            foot_x: s.foot_c[0],
            foot_y: s.foot_c[1],
            foot_z: s.foot_c[2],
            cmd_x: s.foot_cmd_c.map(|c| c[0]),
            cmd_y: s.foot_cmd_c.map(|c| c[1]),
            cmd_z: s.foot_cmd_c.map(|c| c[2]),
            rock_x: rock.map(|r| r.0),
            rock_y: rock.map(|r| r.1),
            fr_foot_sensor_n: s.fr_foot_sensor_n,
            fr_foot_sensor_peak_n: s.fr_foot_sensor_peak_n,
            fr_foot_rock_peak_n: s.fr_foot_rock_peak_n,
            fr_rock_force_n: s.fr_rock_force_n,
            fr_rock_peak_n: s.fr_rock_peak_n,
            est_x_w: s.estimate.map(|e| e[0]),
            est_y_w: s.estimate.map(|e| e[1]),
            est_z_w: s.estimate.map(|e| e[2]),
            est_yaw_rad: s.estimate.map(|e| e[3]),
        })?;
    }
    w.flush()?;
    Ok(())
}

/// What `felis mission --json` prints: the report, and the recording when there is one.
#[derive(serde::Serialize)]
struct Output<'a> {
    #[serde(flatten)]
    report: &'a MissionReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    recording: Option<&'a super::record::RecordSummary>,
}

/// The `--strategy` parser: one of the strategies' names, listed in `--help`.
pub fn strategy_parser() -> impl clap::builder::TypedValueParser<Value = Strategy> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(Strategy::ALL.map(Strategy::name)).try_map(|s| s.parse::<Strategy>())
}

/// The mission config of the command line's options.
pub fn config(args: &Args) -> Result<MissionConfig> {
    let mut cfg = args.settings.mission_config()?;
    cfg.auto_confirm |= args.auto;
    if let Some(s) = args.strategy {
        cfg.pipeline.affordance.contact.strategy = s;
    }
    if let Some(p) = args.p_ee_d {
        cfg.pipeline.affordance.base_pose.p_ee_d_b = Some(p);
    }
    Ok(cfg)
}

/// Runs one trial.
pub fn trial(scenario_name: &str, seed: u64, cfg: MissionConfig, policies: Policies, nav: NavigationMode) -> Result<MissionReport> {
    let scenario = Scenario::load(scenario_name)?;
    let mut m = Mission::new(&scenario, scenario_name, seed, cfg, policies, nav)?;
    Ok(m.run())
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.digits$}"))
}

/// Runs `felis mission`.
pub fn run(args: Args) -> Result<()> {
    let cfg = config(&args)?;
    let policies = Policies::load(&cfg);
    let started = std::time::Instant::now();
    let scenario = Scenario::load(&args.world.scenario)?;
    let mut m = args.settings.mission(&scenario, &args.world.scenario, args.world.seed, cfg, policies)?;
    let (report, recording) = match &args.record {
        None => (m.run(), None),
        Some(dir) => {
            let to = super::record::MissionRecordTo { dir: dir.clone(), stem: None, command: "felis mission".into(), extra: Default::default() };
            let (report, summary) = super::record::record_mission(&mut m, &args.world.scenario, args.world.seed, &to);
            (report, Some(summary))
        }
    };
    if let Some(path) = &args.trace {
        write_trace(path, m.trace())?;
    }
    let wall = started.elapsed().as_secs_f64();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&Output { report: &report, recording: recording.as_ref() })?);
    } else {
        let t = &report.table;
        println!(
            "scenario {} seed {} ({}, preset {}, {:?} navigation): slope {}° (true {:.2}°)\n  pos error {} m, yaw error {}° (at navigation's arrival {} m, {}°), touch {}, waypoints {} m, max force {} N over idle {} N (leg/rock {} N), displacement {} m, efficiency {}",
            report.scenario,
            report.seed,
            report.strategy,
            report.preset.name(),
            report.navigation,
            opt(report.slope_deg, 2),
            report.slope_true_deg,
            opt(t.position_error_m, 3),
            opt(t.yaw_error_deg, 2),
            opt(t.position_error_nav_m, 3),
            opt(t.yaw_error_nav_deg, 2),
            if t.touch { "YES" } else { "NO" },
            t.waypoint_errors_m.map_or("-".to_string(), |w| w.map(|v| format!("{v:.3}")).join("/")),
            opt(t.max_force_n, 1),
            opt(t.foot_idle_n, 1),
            opt(t.leg_rock_force_max_n, 1),
            opt(t.displacement_m, 3),
            opt(t.efficiency, 3),
        );
        let phases: Vec<String> = report.phases.iter().map(|p| format!("{:?} {:.2} s", p.phase, p.duration_s)).collect();
        println!("  phases: {}", phases.join(" → "));
        if let Some(k) = report.rock {
            println!("  rock: {:.2} kg, {:.2} m across, {:.2} m high, friction {:.2}: a steady push slides it at {:.1} N", k.mass_kg, k.size_m, k.height_m, k.friction, k.slide_force_n);
        }
        if let Some(phase) = report.body_on_rock_in {
            println!("  the trunk or a thigh touched the rock in {phase:?} (no fall: the trial went on)");
        }
        match &report.failure {
            None => println!("  done, controller in {}", report.final_mode),
            Some(f) => println!("  FAILED in {:?}: {} (controller in {})", f.phase, f.reason, report.final_mode),
        }
        if let Some(r) = &recording {
            println!("  {}", super::record::describe(r));
        }
    }
    if args.timing {
        eprintln!("{:.1} sim s in {wall:.2} wall s: {:.1}× real time", report.sim_s, report.sim_s / wall.max(1e-9));
    }
    if let Some(f) = &report.failure {
        anyhow::bail!("mission failed in {:?}: {}", f.phase, f.reason);
    }
    Ok(())
}
