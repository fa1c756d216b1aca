//! End-to-end checks of the estimator on the simulated Go2 (paper V): standing, the estimate stays
//! at rest; walking 10 s under the shipped locomotion policy driven by the estimate alone, the robot
//! does not fall and the estimate tracks truth.

use super::*;
use crate::robot::{MissionRobot as _, Robot as _};
use crate::policy::onnx::OnnxPolicy;
use crate::sim::scenario::assets_dir;

fn policy() -> OnnxPolicy {
    OnnxPolicy::load(&assets_dir().join("policies/locomotion.onnx"), crate::policy::observation::LOCOMOTION_DIM, 12).unwrap()
}

#[test]
fn walking_ten_seconds_on_the_estimate_does_not_fall() {
    let scenario = crate::sim::Scenario::load("default").unwrap();
    let cfg = EstimatorConfig::default();
    let r = crate::eval::estimator::episode(&policy(), &cfg, &scenario, 8.0, 7, 1.0, 10.0, StateSource::Estimate).unwrap();
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    assert!(!r.fell, "fell at {:.2} s", r.sim_s);
    assert!(r.sim_s > 10.9, "{}", r.sim_s);
    assert!(r.max_velocity_error_mps < 0.5, "velocity error up to {:.2} m/s", r.max_velocity_error_mps);
}

#[test]
fn a_standing_robot_stays_at_rest_in_the_estimate_and_the_wrapper_reports_it() {
    let scenario = crate::sim::Scenario::load("default").unwrap();
    let sim = crate::sim::SimRobot::from_scenario(&scenario, 3).unwrap();
    let start = sim.base_state();
    let mut robot = Estimated::new(sim, EstimatorConfig::default());
    let hold = crate::robot::LowCmd::pd(robot.low_state().q, crate::go2::GAINS_STAND);
    for _ in 0..400 {
        robot.send(&hold).unwrap();
        robot.advance().unwrap();
    }
    let e = robot.base_state();
    let t = robot.sim().unwrap().base_state();
    let v = nalgebra::Vector3::from(e.v_base_b);
    assert!(v.norm() < 0.05, "{v}");
    assert!((e.height_m() - t.height_m()).abs() < 0.02, "height {} vs {}", e.height_m(), t.height_m());
    assert!((e.p_base_w[0] - t.p_base_w[0]).hypot(e.p_base_w[1] - t.p_base_w[1]) < 0.02);
    assert!(robot.diagnostics().stance.iter().all(|&s| s), "{:?}", robot.diagnostics());
    assert!((start.p_base_w[0] - e.p_base_w[0]).abs() < 0.05);
}

#[test]
fn a_non_finite_lowstate_fails_the_update_and_the_last_finite_state_stays() {
    let scenario = crate::sim::Scenario::load("flat").unwrap();
    let sim = crate::sim::SimRobot::from_scenario(&scenario, 0).unwrap();
    let mut est = Estimator::standing(EstimatorConfig::default(), sim.low_state(), sim.base_state().p_base_w);
    let mut low = sim.low_state().clone();
    low.time_s += 0.005;
    est.update(&low).unwrap();
    let good = est.state().clone();
    low.time_s += 0.005;
    low.imu.acc_b[0] = f64::NAN;
    let e = est.update(&low).unwrap_err();
    assert!(e.to_string().contains("diverged"), "{e}");
    assert_eq!(est.state(), &good);
    assert!(est.diverged().is_some());
    low.imu.acc_b[0] = 0.0;
    assert!(est.update(&low).is_err(), "divergence is latched");
}
