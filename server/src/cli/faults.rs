//! `felis faults`: injects each fault of issues 6 and 33 into a run (stand up, stand, walk or
//! pedipulate with a scripted policy, inject) and reports whether the controller reached the named
//! safe mode within one 5 ms tick of detection, with that mode's command, bounded commands
//! throughout, and the robot upright or safely down 2 s later (paper V "Sim-to-Real"; go2-facts.md §1.3).

use anyhow::{Result, bail};

use crate::control::fault_cases::{self, CaseResult};
use crate::control::kinematic::KinematicRobot;
use crate::sim::{Scenario, SimRobot};

/// Which robot the faults are injected into.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RobotKind {
    /// Joints follow the command kinematically (no physics): isolates the controller.
    Kinematic,
    /// The MuJoCo Go2 on flat ground with ideal sensors.
    Sim,
}

/// Arguments of `felis faults`.
#[derive(clap::Args)]
pub struct Args {
    /// Print the cases as a JSON list.
    #[arg(long)]
    pub json: bool,
    /// Robot to run on.
    #[arg(long, value_enum, default_value_t = RobotKind::Sim)]
    pub robot: RobotKind,
    /// Scenario for `--robot sim` (its LiDAR settings; the world is flat ground).
    #[arg(long, default_value = "default")]
    pub scenario: String,
}

/// Runs every case; fails (after printing) when any case fails.
pub fn run(args: Args) -> Result<()> {
    let results = match args.robot {
        RobotKind::Kinematic => fault_cases::run_all(KinematicRobot::sitting)?,
        RobotKind::Sim => {
            let scenario = Scenario::load(&args.scenario)?;
            let mut robots = Vec::new();
            for _ in fault_cases::cases() {
                robots.push(SimRobot::flat_ideal(&scenario)?);
            }
            let mut robots = robots.into_iter();
            fault_cases::run_all(|| robots.next().expect("one robot per case"))?
        }
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&results)?);
    } else {
        print_table(&results);
    }
    let failed: Vec<&str> = results.iter().filter(|r| !r.pass).map(|r| r.case.as_str()).collect();
    if !failed.is_empty() {
        bail!("{} of {} fault cases failed: {}", failed.len(), results.len(), failed.join(", "));
    }
    Ok(())
}

fn print_table(results: &[CaseResult]) {
    println!(
        "{:<38} {:<17} {:<17} {:>13} {:>7} {:>9} {:>9} {:>6}  cause",
        "case", "expected", "reached", "ticks_to_safe", "cmd_ok", "unbounded", "tilt_2s_°", "pass"
    );
    for r in results {
        let ticks = r.ticks_to_safe.map_or("-".to_string(), |t| t.to_string());
        println!(
            "{:<38} {:<17} {:<17} {:>13} {:>7} {:>9} {:>9.1} {:>6}  {}",
            r.case,
            format!("{:?}", r.expected_mode),
            format!("{:?}", r.reached_mode),
            ticks,
            r.command_problem.is_none(),
            r.unbounded_commands,
            r.tilt_after_deg,
            r.pass,
            r.cause.as_deref().unwrap_or("-")
        );
        if let Some(p) = &r.command_problem {
            println!("    command: {p}");
        }
    }
}
