//! The shipped policies load with the contract of their layout and do their most basic job in the
//! simulator (issue "Policies I": the locomotion policy keeps the robot standing for 5 s at zero
//! command).

use felis_server::go2;
use felis_server::policy::driver::{LocomotionDriver, LocomotionLayout};
use felis_server::policy::onnx::OnnxPolicy;
use felis_server::sim::scenario::assets_dir;
use felis_server::sim::{World, WorldSpec};

#[test]
fn shipped_locomotion_policy_stands_for_five_seconds_at_zero_command() {
    let path = assets_dir().join("policies/locomotion.onnx");
    let policy = OnnxPolicy::load(&path, 49, 12).expect("the shipped locomotion policy loads as 49 → 12");
    assert_eq!((policy.input_name.as_str(), policy.output_name.as_str()), ("obs", "actions"));
    for slope_deg in [0.0f64, 8.0] {
        let mut spec = WorldSpec::flat();
        spec.slope_rad = slope_deg.to_radians();
        let mut world = World::new(spec).unwrap();
        let mut driver = LocomotionDriver::new(LocomotionLayout::Locomotion);
        let p0 = world.truth().p_base_w;
        for _ in 0..(5.0 / go2::POLICY_DT) as usize {
            let cmd = driver.act(&policy, &felis_server::sim::robot::base_state(&world, &world.truth()), &[0.0, 0.0, 0.0]).expect("finite actions");
            world.set_command(&cmd).unwrap();
            for _ in 0..go2::POLICY_DECIMATION {
                world.step();
            }
            assert!(!felis_server::eval::locomotion::has_fallen(&world), "fell on {slope_deg}° at t = {:.2} s", world.time());
            assert!(!felis_server::train::legged::beyond_monitor_limits(&world.truth()), "beyond the joint monitor's limits on {slope_deg}° at t = {:.2} s", world.time());
        }
        let t = world.truth();
        let ground = world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        assert!(t.p_base_w[2] - ground > 0.18, "trunk at {:.3} m on {slope_deg}°", t.p_base_w[2] - ground);
        let drift = ((t.p_base_w[0] - p0[0]).powi(2) + (t.p_base_w[1] - p0[1]).powi(2)).sqrt();
        assert!(drift < 0.5, "wandered {drift:.2} m at zero command on {slope_deg}°");
    }
}

#[test]
fn shipped_pedipulation_policy_stands_on_three_legs_holding_home_for_five_seconds() {
    use felis_server::train::env::Task;
    use felis_server::train::pedipulation::{PedipulationConfig, PedipulationTask, Segment};
    use rand::SeedableRng;
    let path = assets_dir().join("policies/pedipulation.onnx");
    let policy = OnnxPolicy::load(&path, 53, 12).expect("the shipped pedipulation policy loads as 53 → 12");
    assert_eq!((policy.input_name.as_str(), policy.output_name.as_str()), ("obs", "actions"));
    let cfg: PedipulationConfig = felis_server::train::config::load_toml(&assets_dir().join("train/pedipulation.toml")).unwrap();
    let home = cfg.spline.home;
    let cfg = std::sync::Arc::new(cfg);
    for slope_deg in [0.0f64, 8.0] {
        let mut task = PedipulationTask::new(cfg.clone(), slope_deg.to_radians(), 1.0, None).unwrap();
        task.randomize = false;
        task.noiseless = true;
        task.set_schedule(vec![Segment::Hold { target: home, duration_s: 5.0 }]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        task.reset(&mut rng);
        let p0 = task.world().truth().p_base_w;
        let (mut obs, mut terms) = (vec![0.0f32; 53], vec![0.0f32; task.term_names().len()]);
        for k in 0..(5.0 / go2::POLICY_DT) as usize {
            task.observe(&mut obs);
            let a = policy.run(&obs).expect("finite actions");
            assert!(!task.step(&a, &mut rng, &mut terms).terminated, "fell on {slope_deg}° at step {k}");
            assert!(!felis_server::train::legged::beyond_monitor_limits(&task.world().truth()), "beyond the joint monitor's limits on {slope_deg}° at step {k}");
        }
        let t = task.world().truth();
        let ground = task.world().spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        assert!(t.p_base_w[2] - ground > 0.18, "trunk at {:.3} m on {slope_deg}°", t.p_base_w[2] - ground);
        let drift = ((t.p_base_w[0] - p0[0]).powi(2) + (t.p_base_w[1] - p0[1]).powi(2)).sqrt();
        assert!(drift < 0.3, "wandered {drift:.2} m holding home on {slope_deg}°");
        let foot = task.foot_c(&t);
        let err = (0..3).map(|i| (foot[i] - home[i]).powi(2)).sum::<f64>().sqrt();
        assert!(err < 0.10, "foot {err:.3} m from home on {slope_deg}°");
    }
}

#[test]
fn shipped_navigation_policy_reaches_flat_goals_over_the_shipped_locomotion_policy() {
    use felis_server::eval::navigation::episode;
    use felis_server::train::navigation::NavigationConfig;
    let nav = OnnxPolicy::load(&assets_dir().join("policies/navigation.onnx"), 10, 3).expect("the shipped navigation policy loads as 10 → 3");
    assert_eq!((nav.input_name.as_str(), nav.output_name.as_str()), ("obs", "actions"));
    let cfg: NavigationConfig = felis_server::train::config::load_toml(&assets_dir().join("train/navigation.toml")).unwrap();
    let loco = std::sync::Arc::new(cfg.locomotion.load().unwrap());
    let cfg = std::sync::Arc::new(cfg);
    // Three goals drawn from the training ranges (±3 m, any heading), flat ground, 10 s each.
    for seed in [11u64, 12, 13] {
        let out = episode(&nav, &loco, &cfg, 0.0, 0, seed).unwrap();
        assert!(out.success(), "seed {seed}: {out:?} (start {:.2} m away)", out.start_distance_m);
    }
}
