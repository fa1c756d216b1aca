//! The mission orchestrator end to end on the simulator (issue 8): phase transitions with
//! confirmations, the failure paths (no rock, rock out of reach, a missing policy, a confirmation
//! that never comes, a fault mid-push) and determinism. Two rocks cannot be put in one simulated
//! world; that path is tested on a synthetic cloud in `mission::orchestrator`'s unit tests.
//!
//! Push tests use `NavigationMode::Teleport` and a scripted pedipulation actor that holds the
//! default pose (all-zero actions): they test the orchestration, not the policies, so they run
//! without trained navigation or pedipulation files and in a few seconds of sim time.

use std::sync::Arc;

use felis_server::mission::{Actor, Confirmation, Failure, InjectedFault, Mission, MissionConfig, NavigationMode, Phase, Policies};
use felis_server::sim::Scenario;
use felis_shared::modes::Mode;

/// All-zero actions of a fixed width: the policy's default pose.
struct Zeros(usize);

impl Actor for Zeros {
    fn act(&self, _obs: &[f32]) -> Result<Vec<f32>, felis_server::policy::onnx::PolicyError> {
        Ok(vec![0.0; self.0])
    }
}

fn scripted() -> Policies {
    Policies { locomotion: Err(Arc::new(felis_server::policy::onnx::PolicyError::Inference("not used".into()))), navigation: Err(Arc::new(felis_server::policy::onnx::PolicyError::Inference("not used".into()))), pedipulation: Ok(Arc::new(Zeros(12))) }
}

fn quick() -> MissionConfig {
    let mut cfg = MissionConfig { auto_confirm: true, pedipulate_hold_s: 0.3, home_ramp_s: 0.2, return_hold_s: 0.3, ..MissionConfig::default() };
    cfg.pipeline.affordance.spline.duration_s = 1.5;
    cfg
}

fn mission(scenario: &Scenario, seed: u64, cfg: MissionConfig, policies: Policies, nav: NavigationMode) -> Mission {
    Mission::new(scenario, "test", seed, cfg, policies, nav).unwrap()
}

fn default_scenario() -> Scenario {
    Scenario::load("flat").unwrap()
}

#[test]
fn a_confirmed_trial_goes_through_every_phase_and_waits_for_each_confirmation() {
    let s = default_scenario();
    let cfg = MissionConfig { auto_confirm: false, ..quick() };
    let mut m = mission(&s, 3, cfg, scripted(), NavigationMode::Teleport);
    let mut asked = Vec::new();
    while !m.finished() && m.now_s() < 30.0 {
        m.tick();
        if let Some(c) = m.awaiting() {
            if asked.last() != Some(&c) {
                asked.push(c);
                // Nothing moves on while a confirmation is awaited.
                let phase = m.phase();
                for _ in 0..40 {
                    m.tick();
                }
                assert_eq!(m.phase(), phase, "{c:?} was not awaited");
            }
            m.confirm(c);
        }
    }
    let r = m.report();
    assert_eq!(r.failure, None, "{:?}", r.failure);
    assert_eq!(asked, vec![Confirmation::ArmNavigation, Confirmation::EnterPedipulation, Confirmation::TriggerPush]);
    let phases: Vec<Phase> = r.phases.iter().map(|p| p.phase).collect();
    assert_eq!(phases, vec![Phase::Perceive, Phase::PlanBase, Phase::Settle, Phase::Pedipulate, Phase::Push, Phase::ReturnHome, Phase::Done]);
    assert_eq!(r.final_mode, "STANDING");
    let push = r.phases.iter().find(|p| p.phase == Phase::Push).unwrap();
    assert!((push.duration_s - 1.5).abs() < 0.011, "push lasted {}", push.duration_s);
    // Teleported to the goal: the pose error is the settling drift only, and the waypoints were measured.
    assert!(r.table.position_error_m.unwrap() < 0.05, "{:?}", r.table);
    assert!(r.table.waypoint_errors_m.is_some() && r.push_point_c.is_some());
    assert!(r.slope_deg.unwrap() < 1.5, "flat scenario perceived as {:?}°", r.slope_deg);
}

#[test]
fn entering_pedipulate_the_foot_command_runs_from_the_stance_to_home() {
    let s = default_scenario();
    let cfg = quick();
    let (home, ramp_s) = (cfg.pipeline.affordance.spline.home, cfg.home_ramp_s);
    let mut m = mission(&s, 3, cfg, scripted(), NavigationMode::Teleport);
    let r = m.run();
    assert_eq!(r.failure, None, "{:?}", r.failure);
    let held: Vec<_> = m.trace().iter().filter(|x| x.phase == Phase::Pedipulate).collect();
    let d = |a: &[f64; 3], b: &[f64; 3]| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
    let (t0, first) = (held[0].t_s, held[0].foot_cmd_c.unwrap());
    // The standing foot lies ~0.15 m inside home (y ≈ −0.15 against −0.30): the command starts at the foot.
    assert!(d(&first, &home) > 0.08, "first command {first:?}, home {home:?}");
    let foot = felis_server::policy::foot_target::COMMAND_BOX.clamp(&held[0].foot_c).0;
    assert!(d(&first, &foot) < 0.03, "first command {first:?}, foot {foot:?}");
    let mut last = f64::INFINITY;
    for x in &held {
        let gap = d(&x.foot_cmd_c.unwrap(), &home);
        assert!(gap <= last + 1e-9, "the command moves toward home: {gap} after {last} at {}", x.t_s);
        last = gap;
        if x.t_s - t0 >= ramp_s + 0.011 {
            assert!(gap < 1e-9, "home after the ramp, at {} s: {gap}", x.t_s - t0);
        }
    }
    assert!(held.last().unwrap().t_s - t0 > ramp_s, "the hold outlasts the ramp");
}

#[test]
fn no_rock_fails_after_scanning_and_stays_standing() {
    let text = std::fs::read_to_string(felis_server::sim::scenario::assets_dir().join("scenarios/flat.toml")).unwrap();
    let start = text.find("[rock]").unwrap();
    let end = text.find("[spawn]").unwrap();
    let s = Scenario::parse(&format!("{}{}", &text[..start], &text[end..])).unwrap();
    let r = mission(&s, 1, quick(), scripted(), NavigationMode::Teleport).run();
    let f = r.failure.expect("no rock must fail");
    assert_eq!(f.phase, Phase::Perceive);
    assert!(matches!(f.detail, Failure::NoObject { .. }), "{f:?}");
    assert_eq!(r.final_mode, "STANDING");
    assert!(r.goal.is_none() && !r.table.touch);
}

#[test]
fn a_goal_beyond_the_navigation_range_is_out_of_reach() {
    let cfg = MissionConfig { max_goal_distance_m: 0.2, ..quick() };
    let r = mission(&default_scenario(), 2, cfg, scripted(), NavigationMode::Teleport).run();
    let f = r.failure.expect("out of reach");
    assert_eq!(f.phase, Phase::PlanBase);
    assert!(matches!(f.detail, Failure::OutOfReach { limit_m, .. } if limit_m == 0.2), "{f:?}");
    assert!(f.reason.contains("out of reach"));
}

#[test]
fn a_missing_navigation_policy_fails_with_its_path_before_moving_and_is_deterministic() {
    let cfg = MissionConfig { navigation_onnx: "/no/such/navigation.onnx".into(), ..quick() };
    let policies = || Policies { navigation: Err(felis_server::policy::onnx::OnnxPolicy::load(std::path::Path::new("/no/such/navigation.onnx"), 10, 3).unwrap_err().into()), ..scripted() };
    let mut policies_a = policies();
    // The locomotion slot is fine here: the navigation one is what is missing.
    policies_a.locomotion = Ok(Arc::new(Zeros(12)));
    let mut policies_b = policies();
    policies_b.locomotion = Ok(Arc::new(Zeros(12)));
    let a = mission(&default_scenario(), 5, cfg.clone(), policies_a, NavigationMode::Policy).run();
    let f = a.failure.clone().expect("must fail");
    assert_eq!(f.phase, Phase::PlanBase);
    assert!(f.reason.contains("navigation") && f.reason.contains("/no/such/navigation.onnx"), "{}", f.reason);
    assert_eq!(a.final_mode, "STANDING");
    let b = mission(&default_scenario(), 5, cfg, policies_b, NavigationMode::Policy).run();
    assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap(), "same seed, same report");
}

#[test]
fn an_unconfirmed_step_times_out() {
    let cfg = MissionConfig { auto_confirm: false, confirm_timeout_s: 0.5, ..quick() };
    let r = mission(&default_scenario(), 4, cfg, scripted(), NavigationMode::Teleport).run();
    let f = r.failure.expect("must time out");
    assert!(matches!(f.detail, Failure::ConfirmationTimeout { what: Confirmation::ArmNavigation, .. }), "{f:?}");
}

#[test]
fn a_fault_mid_push_ends_in_damping() {
    let mut m = mission(&default_scenario(), 6, quick(), scripted(), NavigationMode::Teleport);
    while m.phase() != Phase::Push && !m.finished() {
        m.tick();
    }
    assert_eq!(m.phase(), Phase::Push, "{:?}", m.report().failure);
    for _ in 0..60 {
        m.tick();
    }
    m.inject(InjectedFault::PedipulationSilent);
    let r = m.run();
    let f = r.failure.expect("the fault must fail the mission");
    assert_eq!(f.phase, Phase::Push);
    assert!(matches!(&f.detail, Failure::Fault { mode, .. } if mode == "DAMPING"), "{f:?}");
    assert_eq!(m.mode(), Mode::Damping);
}

/// Always the same raw action.
struct Constant(Vec<f32>);

impl Actor for Constant {
    fn act(&self, _obs: &[f32]) -> Result<Vec<f32>, felis_server::policy::onnx::PolicyError> {
        Ok(self.0.clone())
    }
}

#[test]
fn a_navigation_that_never_arrives_times_out_and_stops_in_standing() {
    // The "locomotion" holds the default pose, so a full-speed forward command goes nowhere: the
    // mission walks (FSM Walking), waits out the navigation timeout and ends with a Stand.
    let policies = Policies { locomotion: Ok(Arc::new(Zeros(12))), navigation: Ok(Arc::new(Constant(vec![4.0, 0.0, 0.0]))), ..scripted() };
    let cfg = MissionConfig { navigate_timeout_s: 1.0, ..quick() };
    let mut m = mission(&default_scenario(), 7, cfg, policies, NavigationMode::Policy);
    let mut walked = false;
    while !m.finished() {
        m.tick();
        walked |= m.mode() == Mode::Walking;
    }
    let r = m.report();
    assert!(walked, "the FSM never entered Walking: {:?}", r.failure);
    let f = r.failure.expect("must time out");
    assert_eq!(f.phase, Phase::Navigate);
    assert!(matches!(f.detail, Failure::NavigationTimeout { timeout_s, distance_m, .. } if timeout_s == 1.0 && distance_m > 0.1), "{f:?}");
    assert_eq!(r.final_mode, "STANDING");
    let nav = r.phases.iter().find(|p| p.phase == Phase::Navigate).unwrap();
    assert!((nav.duration_s - 1.0).abs() < 0.05, "{nav:?}");
}

#[test]
fn waiting_for_pedipulate_the_base_holds_the_goal_with_the_shipped_policies() {
    // An operator who takes 20 s to press Pedipulate: the base must still be at the goal then.
    let s = Scenario::load("default").unwrap();
    let cfg = MissionConfig { auto_confirm: false, ..quick() };
    let policies = Policies::load(&cfg);
    let (reach_m, reach_yaw_deg) = (cfg.reach_position_m, cfg.reach_yaw_deg);
    let mut m = mission(&s, 1, cfg, policies, NavigationMode::Policy);
    let mut waited_from = None;
    while !m.finished() && m.now_s() < 90.0 {
        m.tick();
        match m.awaiting() {
            Some(Confirmation::EnterPedipulation) => {
                let t0 = *waited_from.get_or_insert(m.now_s());
                if m.now_s() - t0 >= 20.0 {
                    m.confirm(Confirmation::EnterPedipulation);
                }
            }
            Some(c) => m.confirm(c),
            None => {}
        }
    }
    let r = m.report();
    assert!(waited_from.is_some(), "never reached the goal: {:?}", r.failure);
    assert_eq!(r.failure, None, "{:?}", r.failure);
    let e = r.table.position_error_m.unwrap();
    assert!(e <= reach_m, "after a 20 s wait the base is {e:.3} m from the goal (reach threshold {reach_m} m)");
    // Docking closed the heading error well inside the navigation threshold, and held it.
    let yaw = r.table.yaw_error_deg.unwrap().abs();
    assert!(yaw <= reach_yaw_deg / 2.0, "heading {yaw:.2}° off after the wait");
}

#[test]
fn the_route_goes_around_the_rock_that_the_direct_way_walks_into() {
    // `default` seed 10 (shipped policies): the robot sees the rock from the side opposite the
    // pushing heading. Sent straight to the goal it walks into the rock (0.34 m in `felis
    // experiment trials --config` with `[approach] enabled = false`; seed 23 until perception's
    // base band went to 0.03 m); the route (`mission::approach`) brings it in from behind the goal
    // (0.001 m).
    let s = Scenario::load("default").unwrap();
    let run = |enabled: bool| {
        let mut cfg = MissionConfig { auto_confirm: true, ..MissionConfig::default() };
        cfg.approach.enabled = enabled;
        let policies = Policies::load(&cfg);
        mission(&s, 10, cfg, policies, NavigationMode::Policy).run()
    };
    let routed = run(true);
    assert_eq!(routed.failure, None, "{:?}", routed.failure);
    assert!(routed.route_waypoints >= 1, "a route was planned");
    let moved = routed.table.rock_moved_before_push_m.unwrap();
    assert!(moved < 0.02, "the rock moved {moved:.3} m before the push");
    let direct = run(false);
    assert_eq!(direct.route_waypoints, 0);
    let moved = direct.table.rock_moved_before_push_m.unwrap();
    assert!(moved > 0.05, "the direct way no longer hits the rock ({moved:.3} m): this test's world needs another seed");
}

/// The simulated Go2 without its simulator: `MissionRobot::sim` is `None`, as on the real robot.
struct NoTruth(felis_server::sim::SimRobot);

impl felis_server::robot::Robot for NoTruth {
    fn low_state(&self) -> &felis_server::robot::LowState {
        self.0.low_state()
    }
    fn send(&mut self, cmd: &felis_server::robot::LowCmd) -> Result<(), felis_server::robot::RobotError> {
        self.0.send(cmd)
    }
    fn advance(&mut self) -> Result<(), felis_server::robot::RobotError> {
        self.0.advance()
    }
}

impl felis_server::robot::MissionRobot for NoTruth {
    fn base_state(&self) -> felis_server::robot::BaseState {
        felis_server::robot::MissionRobot::base_state(&self.0)
    }
    fn terrain_height_w(&self, x: f64, y: f64) -> f64 {
        self.0.terrain_height_w(x, y)
    }
    fn lidar_period_s(&self) -> f64 {
        self.0.lidar_period_s()
    }
    fn lidar_scan(&mut self) -> felis_server::sim::lidar::LidarScan {
        self.0.lidar_scan()
    }
}

#[test]
fn simulator_truth_never_steers_the_mission() {
    // The same trial (shipped policies, navigation included) on the simulated robot and on the same
    // robot with its simulator hidden: the phases, their timing and the goal are the same, so
    // nothing the real robot lacks (contact forces, the rock's position, falls by contact) feeds
    // back into the control path; only the sim-only measures are missing from the second report.
    let s = default_scenario();
    let cfg = MissionConfig { auto_confirm: true, ..MissionConfig::default() };
    let with = mission(&s, 2, cfg.clone(), Policies::load(&cfg), NavigationMode::Policy).run();
    let robot = felis_server::sim::SimRobot::from_scenario(&s, 2).unwrap();
    let without = Mission::on(Box::new(NoTruth(robot)), "test", 2, cfg.clone(), Policies::load(&cfg), NavigationMode::Policy).run();
    assert_eq!(with.failure, None, "{:?}", with.failure);
    assert_eq!(without.failure, None, "{:?}", without.failure);
    assert_eq!(with.phases, without.phases);
    assert_eq!((with.goal, with.push_point_c, with.table.position_error_m), (without.goal, without.push_point_c, without.table.position_error_m));
    assert!(with.table.displacement_m.is_some() && with.rock.is_some());
    assert_eq!((without.table.displacement_m, without.rock), (None, None), "no rock measures without a simulator");
    assert!(without.slope_true_deg.is_nan());
}
