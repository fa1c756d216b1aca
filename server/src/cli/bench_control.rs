//! `felis bench control`: cost of the FSM update and of a whole controller tick, and the 200 Hz
//! loop's tick lateness (jitter p50/p99/max) on the wall clock while standing up and walking, beside a bare 5 ms wait loop measured
//! in the same run (paper V "Sim-to-Real"; go2-facts.md §1.3: 5 ms control timer).

use std::hint::black_box;
use std::time::Instant;

use anyhow::Result;

use crate::control::control_loop::{Clock, ControlLoop, JitterSummary, jitter_summary};
use crate::control::controller::Controller;
use crate::control::injection::ScriptedPolicy;
use crate::control::fsm::{self, Mode, Request, RequestSource, Status, Submitted};
use crate::control::kinematic::KinematicRobot;
use crate::go2::{LOCOMOTION_DEFAULT_POS, PEDIPULATION_DEFAULT_POS, PHYSICS_DT};
use crate::robot::Robot;

/// Arguments of `felis bench control`.
#[derive(clap::Args)]
pub struct Args {
    /// Wall-clock seconds for each jitter measurement (controller loop, then bare wait loop).
    #[arg(long, default_value_t = 3.0)]
    pub seconds: f64,
    /// Iterations for the per-update cost measurements.
    #[arg(long, default_value_t = 1_000_000)]
    pub iterations: usize,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The figures.
#[derive(Debug, serde::Serialize)]
struct Report {
    fsm_next_mode_ns: f64,
    fsm_next_mode_with_requests_ns: f64,
    controller_tick_ns: f64,
    loop_jitter: Option<JitterSummary>,
    bare_wait_jitter: Option<JitterSummary>,
    loop_ticks: usize,
    final_mode: Mode,
}

fn ns_per(iterations: usize, started: Instant) -> f64 {
    started.elapsed().as_secs_f64() * 1e9 / iterations as f64
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<()> {
    let n = args.iterations.max(1);
    let status = Status {
        good_stand: true,
        ramp_done: true,
        walking_ready: true,
        pedipulation_ready: true,
        ..Status::default()
    };

    // FSM alone: a walking tick with no request (the common case), and one with three requests.
    let t = Instant::now();
    for _ in 0..n {
        black_box(fsm::next_mode(black_box(Mode::Walking), black_box(&[]), black_box(&status)));
    }
    let fsm_ns = ns_per(n, t);
    let reqs = [Submitted::operator(Request::Pedipulate), Submitted::autonomy(Request::Sit), Submitted::operator(Request::Start)];
    let t = Instant::now();
    for _ in 0..n {
        black_box(fsm::next_mode(black_box(Mode::Walking), black_box(&reqs), black_box(&status)));
    }
    let fsm_req_ns = ns_per(n, t);

    // A whole controller tick (posture, supervisor, FSM, command, 50 Hz policy polls) while walking.
    let (mut controller, robot, mut walking, mut pedi) = walking_rig()?;
    let state = robot.low_state().clone();
    let t0 = robot.low_state().time_s;
    let t = Instant::now();
    for i in 0..n {
        let mut s = state.clone();
        s.time_s = t0 + i as f64 * PHYSICS_DT;
        black_box(controller.step(s.time_s, &s, &mut walking, &mut pedi));
    }
    let tick_ns = ns_per(n, t);

    // The loop on the wall clock at 200 Hz on a fresh kinematic robot: stand up, then walk.
    let ticks = (args.seconds / PHYSICS_DT).round().max(1.0) as usize;
    let mut robot = KinematicRobot::sitting();
    let mut lp = ControlLoop::new(Controller::new(), Clock::wall(PHYSICS_DT));
    lp.controller.submit(Request::Stand, RequestSource::Operator);
    let mut final_mode = Mode::Idle;
    for _ in 0..ticks {
        let r = lp.tick(&mut robot, &mut walking, &mut pedi)?;
        if r.prev_mode == Mode::Standing && r.mode == Mode::Standing && r.status.good_stand && r.status.ramp_done {
            lp.controller.submit(Request::Start, RequestSource::Operator);
        }
        final_mode = r.mode;
    }
    let loop_jitter = lp.jitter();

    // Baseline: the same deadlines with no work.
    let mut clock = Clock::wall(PHYSICS_DT);
    let bare: Vec<f64> = (0..ticks).filter_map(|_| clock.wait_next()).collect();
    let report = Report {
        fsm_next_mode_ns: fsm_ns,
        fsm_next_mode_with_requests_ns: fsm_req_ns,
        controller_tick_ns: tick_ns,
        loop_jitter,
        bare_wait_jitter: jitter_summary(&bare),
        loop_ticks: ticks,
        final_mode,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

/// A controller walking on a kinematic robot (stood up on the simulated clock).
fn walking_rig() -> Result<(Controller, KinematicRobot, ScriptedPolicy, ScriptedPolicy)> {
    let mut robot = KinematicRobot::sitting();
    let mut walking = ScriptedPolicy::holding(LOCOMOTION_DEFAULT_POS);
    let mut pedi = ScriptedPolicy::holding(PEDIPULATION_DEFAULT_POS);
    let mut lp = ControlLoop::simulated(&robot);
    lp.controller.submit(Request::Stand, RequestSource::Operator);
    for _ in 0..400 {
        lp.tick(&mut robot, &mut walking, &mut pedi)?;
    }
    lp.controller.submit(Request::Start, RequestSource::Operator);
    let mode = lp.tick(&mut robot, &mut walking, &mut pedi)?.mode;
    anyhow::ensure!(mode == Mode::Walking, "bench setup: in {mode:?}, not Walking");
    Ok((lp.controller, robot, walking, pedi))
}

fn print_report(r: &Report) {
    println!("FSM next_mode (walking, no request):   {:>9.1} ns", r.fsm_next_mode_ns);
    println!("FSM next_mode (walking, 3 requests):   {:>9.1} ns", r.fsm_next_mode_with_requests_ns);
    println!("controller tick (walking):             {:>9.1} ns", r.controller_tick_ns);
    let line = |name: &str, j: &Option<JitterSummary>| match j {
        Some(j) => println!(
            "{name:<38} p50 {:>7.1} µs  p99 {:>7.1} µs  max {:>8.1} µs  ({} ticks)",
            j.p50_us, j.p99_us, j.max_us, j.ticks
        ),
        None => println!("{name:<38} no samples"),
    };
    line("200 Hz loop lateness (controller):", &r.loop_jitter);
    line("200 Hz bare wait lateness (baseline):", &r.bare_wait_jitter);
    println!("final mode: {:?}", r.final_mode);
}
