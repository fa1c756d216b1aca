//! `felis serve --robot dds` (issue 32): the console's server drives `felis go2-sim`'s Go2 over
//! loopback DDS. The console stands it up, `/api/state` reports the DDS link, a world reset is
//! refused (a real robot has no world to reset).

mod serve_common;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use felis_server::dds::{BridgeConfig, DdsConfig, Go2Sim};
use felis_server::estimation::StateSource;
use felis_server::sim::{Scenario, SimRobot};
use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{Command, Outcome};
use serve_common::TestServer;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_console_stands_up_a_go2_over_dds() {
    let lo = DdsConfig { domain: 33, iface: "lo".into() };
    let sim = SimRobot::from_scenario(&Scenario::load("default").unwrap(), 1).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let sim_lo = lo.clone();
    let go2 = std::thread::spawn(move || {
        let mut g = Go2Sim::new(sim, &sim_lo).unwrap();
        g.run(Some(60.0), false, &flag).unwrap();
        let t = g.sim().truth();
        let ground = g.sim().world().spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        (t, ground)
    });
    let mut cfg = TestServer::config(16);
    cfg.state = StateSource::Estimate;
    // The 50 ms link watchdog has its own test (dds_interop); a loaded test machine may deschedule
    // the simulator's thread for longer.
    cfg.robot = Some(BridgeConfig { dds: lo, connect_timeout: Duration::from_secs(30), stale_after: Duration::from_millis(1000), ..Default::default() });
    let server = TestServer::start_with(cfg).await;
    let mut ws = server.operator().await;
    assert_eq!(ws.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    let Outcome::Refused(why) = ws.command(2, Command::ResetScenario { seed: Some(3) }).await else { panic!("a reset was accepted on a real robot") };
    assert!(why.contains("no world to reset"), "{why}");
    let deadline = Instant::now() + Duration::from_secs(20);
    let state = loop {
        let s = server.server.hub.api_state.lock().unwrap().clone();
        if let Some(s) = s.filter(|s| s.mode == Mode::Standing && s.time_s > 3.0) {
            break s;
        }
        assert!(Instant::now() < deadline, "no standing state within 20 s");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert_eq!(state.robot.kind, "dds");
    assert!(state.robot.connected && state.robot.fault.is_none(), "{:?}", state.robot);
    assert!(state.robot.lowstate_hz > 100.0, "{:?}", state.robot);
    assert_eq!(state.robot.crc_errors, 0);
    ws.close().await;
    server.stop();
    stop.store(true, Ordering::Relaxed);
    let (truth, ground) = go2.join().unwrap();
    assert!(truth.p_base_w[2] - ground > 0.25, "the lying robot stood up over DDS: base at {:?}", truth.p_base_w);
}
