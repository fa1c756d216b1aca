//! A whole mission over loopback DDS (issue 32): `felis go2-sim`'s `Go2Sim` (lockstep, on its own
//! thread) serves the MuJoCo Go2 on `rt/lowstate`, `rt/utlidar/cloud` and `rt/lowcmd`; the
//! mission runs on `Go2Robot` wrapped in the state estimator, so it perceives the DDS cloud,
//! estimates its state from `LowState` alone, stands up from lying, plans and walks. Nothing of
//! the simulator reaches it but those topics.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use felis_server::dds::{BridgeConfig, DdsConfig, Go2Robot, Go2Sim};
use felis_server::estimation::{Estimated, EstimatorConfig};
use felis_server::mission::{Mission, MissionConfig, NavigationMode, Phase, Policies};
use felis_server::sim::{Scenario, SimRobot};

#[test]
fn a_mission_runs_over_loopback_dds_on_the_estimate() {
    let domain = 31;
    let lo = DdsConfig { domain, iface: "lo".into() };
    let scenario = Scenario::load("default").unwrap();
    let sim = SimRobot::from_scenario(&scenario, 1).unwrap();
    let rock_start = sim.truth().p_rock_w.unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let sim_lo = lo.clone();
    let server = std::thread::spawn(move || {
        let mut g = Go2Sim::new(sim, &sim_lo).unwrap();
        let report = g.run(Some(120.0), true, &flag).unwrap();
        (report, g.sim().truth())
    });
    // Lockstep paces the simulator by the mission, so a loaded CI machine slows both alike; the
    // link's 50 ms watchdog is tested in dds_interop.
    let bridge = BridgeConfig { dds: lo, connect_timeout: Duration::from_secs(30), stale_after: Duration::from_secs(2), ..Default::default() };
    let go2 = Go2Robot::connect(bridge).expect("the bridge finds go2-sim on loopback");
    let cfg = MissionConfig { auto_confirm: true, ..Default::default() };
    let policies = Policies::load(&cfg);
    let robot = Estimated::new(go2, EstimatorConfig::default());
    let mut m = Mission::on(Box::new(robot), "dds", 1, cfg, policies, NavigationMode::Policy);
    assert!(m.sim().is_none(), "over DDS the mission has no simulator to read");
    let report = m.run();
    stop.store(true, Ordering::Relaxed);
    let (served, truth) = server.join().unwrap();
    let phases: Vec<Phase> = report.phases.iter().map(|p| p.phase).collect();
    assert!(served.lowcmds > 1000 && served.lowcmds_refused == 0, "go2-sim obeyed the bridge's sealed commands: {served:?}");
    assert!(served.clouds > 5, "{served:?}");
    assert!(phases.contains(&Phase::Navigate), "the mission perceived the rock in the DDS cloud, planned and walked: {phases:?}, {:?}", report.failure);
    let walked = ((truth.p_base_w[0] - rock_start[0]).hypot(truth.p_base_w[1] - rock_start[1]), truth.p_base_w[2]);
    assert!(walked.1 > 0.2, "the robot stood up from lying and stayed up: base at {:?}", truth.p_base_w);
    assert!(report.failure.is_none(), "the mission ran to its end over DDS: {:?}", report.failure);
    assert_eq!(phases.last(), Some(&Phase::Done), "{phases:?}");
    eprintln!("over DDS: phases {phases:?}, touch {}, base {:.2} m from the rock's start", report.table.touch, walked.0);
}
