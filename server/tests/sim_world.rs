//! Foundation tests of the simulated world (issue "Foundation"): standing, creep on a slope,
//! determinism, the LiDAR, and the model's joint order.

use felis_server::go2;
use felis_server::robot::{LowCmd, Robot};
use felis_server::sim::lidar::HitObject;
use felis_server::sim::rock::RockShape;
use felis_server::sim::{Scenario, SimRobot, World, WorldSpec};

fn stand_for(robot: &mut SimRobot, seconds: f64) {
    robot.send(&LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND)).unwrap();
    for _ in 0..(seconds / go2::PHYSICS_DT) as usize {
        robot.advance().unwrap();
    }
}

#[test]
fn stands_at_height_and_feet_carry_the_weight_on_flat_ground() {
    let scenario = Scenario::load("default").unwrap();
    let mut robot = SimRobot::flat_ideal(&scenario).unwrap();
    stand_for(&mut robot, 2.0);
    let t = robot.truth();
    let weight = robot.world().robot_mass() * 9.81;
    let sum: f64 = t.foot_force.iter().sum();
    assert!((sum - weight).abs() < 0.02 * weight, "feet carry {sum:.1} N of {weight:.1} N");
    // Stand pose: thigh 0.8/1.0, calf −1.5 puts the trunk about 0.30–0.33 m up.
    assert!((0.28..0.34).contains(&t.p_base_w[2]), "base height {}", t.p_base_w[2]);
    assert!(t.g_proj_b[2] < -0.99, "trunk level: {:?}", t.g_proj_b);
    // The world-frame forces are what the ground exerts on each foot: up, summing to the weight.
    let up: f64 = t.foot_force_w.iter().map(|f| f[2]).sum();
    assert!((up - weight).abs() < 0.02 * weight, "ground pushes the feet up with {up:.1} N of {weight:.1} N");
    assert!(t.foot_force_w.iter().all(|f| f[2] > 0.0), "{:?}", t.foot_force_w);
    // The sensors agree with the truth: LowState foot forces and the IMU's specific force.
    let s = robot.low_state();
    assert!((s.foot_force.iter().sum::<f64>() - sum).abs() < 1e-9);
    assert!((s.imu.acc_b[2] - 9.81).abs() < 0.1, "accelerometer {:?}", s.imu.acc_b);
}

#[test]
fn no_creep_on_an_eight_degree_slope() {
    let scenario = Scenario::load("slope8").unwrap();
    let mut robot = SimRobot::from_scenario(&scenario, 11).unwrap();
    assert!((robot.world().spec.slope_rad.to_degrees() - 8.0).abs() < 1e-9);
    stand_for(&mut robot, 1.0);
    let p0 = robot.truth().p_base_w;
    stand_for(&mut robot, 10.0);
    let p1 = robot.truth().p_base_w;
    let creep = ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2) + (p1[2] - p0[2]).powi(2)).sqrt();
    assert!(creep < 0.02, "crept {creep:.4} m in 10 s");
}

#[test]
fn same_seed_same_trajectory_bit_for_bit() {
    let scenario = Scenario::load("default").unwrap();
    let run = |seed| {
        let mut robot = SimRobot::from_scenario(&scenario, seed).unwrap();
        let mut trace = Vec::new();
        robot.send(&LowCmd::pd(go2::SIT_POS, go2::GAINS_SIT)).unwrap();
        for _ in 0..400 {
            robot.advance().unwrap();
            trace.extend(robot.world().data().qpos().iter().map(|v| v.to_bits()));
            trace.extend(robot.low_state().q.iter().map(|v| v.to_bits()));
        }
        let scan = robot.lidar_scan();
        trace.extend(scan.points_w.iter().flatten().map(|v| v.to_bits() as u64));
        trace
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn lidar_sees_the_rock_and_the_ground_within_range() {
    let scenario = Scenario::load("default").unwrap();
    let mut robot = SimRobot::from_scenario(&scenario, 2).unwrap();
    stand_for(&mut robot, 0.5);
    let scan = robot.lidar_scan();
    let rock = scan.rock_points();
    let ground = scan.hits.iter().filter(|h| **h == HitObject::Terrain).count();
    assert!(rock > 30, "{rock} rock points");
    assert!(ground > 5_000, "{ground} ground points");
    let lidar_pos = robot.world().data().site_xpos()[robot.world().ids().lidar_site];
    for p in &scan.points_w {
        let d = ((p[0] as f64 - lidar_pos[0]).powi(2) + (p[1] as f64 - lidar_pos[1]).powi(2) + (p[2] as f64 - lidar_pos[2]).powi(2)).sqrt();
        assert!(d <= scenario.lidar.max_range_m + 0.1, "point at {d} m");
    }
    // Rock points lie near the rock, in the world frame and (transformed back) in the base frame.
    let p_rock = robot.truth().p_rock_w.unwrap();
    for (p, h) in scan.points_w.iter().zip(&scan.hits) {
        if *h == HitObject::Rock {
            let d = ((p[0] as f64 - p_rock[0]).powi(2) + (p[1] as f64 - p_rock[1]).powi(2)).sqrt();
            assert!(d < 0.3, "rock point {d} m from the rock centre");
        }
    }
}

#[test]
fn model_joints_are_in_sdk_order() {
    let world = World::new(WorldSpec::flat()).unwrap();
    let model = world.model();
    for (j, name) in go2::JOINT_NAMES_SDK.iter().enumerate() {
        let jid = model.name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_JOINT, name).unwrap();
        assert_eq!(model.jnt_qposadr()[jid] as usize, world.ids().base_qpos + 7 + j, "{name}");
        let act = model.name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_ACTUATOR, &name.replace("_joint", "")).unwrap();
        assert_eq!(act, j, "actuator of {name}");
    }
}

#[test]
fn a_scenario_world_starts_with_its_rock_at_rest() {
    // Dropped as drawn, rocks tip onto a stable face in the first seconds; settled, they lie still.
    let scenario = Scenario::load("default").unwrap();
    let rock_travel = |mut world: World| {
        let start = world.truth().p_rock_w.unwrap();
        for _ in 0..(2.0 / go2::PHYSICS_DT) as usize {
            world.step();
        }
        let end = world.truth().p_rock_w.unwrap();
        (0..3).map(|i| (end[i] - start[i]).powi(2)).sum::<f64>().sqrt()
    };
    let (mut still, mut unsettled_max) = (0, 0.0f64);
    for seed in 0..10 {
        let spec = scenario.draw(seed);
        unsettled_max = unsettled_max.max(rock_travel(World::new(spec.clone()).unwrap()));
        let settled = felis_server::sim::world::settle_rock(spec).unwrap();
        let moved = rock_travel(World::new(settled).unwrap());
        eprintln!("seed {seed}: the settled rock moved {moved:.4} m in 2 s");
        still += usize::from(moved < 0.005);
    }
    assert!(unsettled_max > 0.01, "the drawn rocks never moved ({unsettled_max:.4} m): the check is void");
    // Seed 2 draws an ellipsoid that rolls down its slope in any attitude (0.80 m in 2 s): a hull
    // of its extents takes its place, and every settled rock lies still (2 mm: the drop gap).
    assert_eq!(still, 10, "only {still} of 10 settled rocks lay still");
    let drawn = scenario.draw(2).rock.unwrap();
    let placed = felis_server::sim::world::settle_rock(scenario.draw(2)).unwrap().rock.unwrap();
    assert_eq!((drawn.shape, placed.shape), (RockShape::Ellipsoid, RockShape::Hull), "the rolling rock is replaced");
    assert_eq!((placed.mass_kg, placed.friction), (drawn.mass_kg, drawn.friction));
    let diameter = |r: &felis_server::sim::rock::RockSpec| {
        r.vertices.iter().flat_map(|a| r.vertices.iter().map(move |b| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt())).fold(0.0, f64::max)
    };
    let (d0, d1) = (diameter(&drawn), diameter(&placed));
    assert!((d1 / d0 - 1.0).abs() < 0.15, "a rock of the same size: {d0:.3} m drawn, {d1:.3} m placed");
    let other = felis_server::sim::world::settle_rock(scenario.draw(3)).unwrap().rock.unwrap();
    assert_eq!(other.shape, scenario.draw(3).rock.unwrap().shape, "a rock that rests keeps its shape");
    // The robot's world is the settled one.
    let robot = SimRobot::from_scenario(&scenario, 3).unwrap();
    let settled = felis_server::sim::world::settle_rock(scenario.draw(3)).unwrap();
    assert_eq!(robot.world().spec.rock.as_ref().unwrap().vertices, settled.rock.unwrap().vertices);
}

#[test]
fn the_trunk_against_the_rock_is_a_bump_and_the_trunk_on_the_ground_a_fall() {
    // Training ends an episode on either (`fall::fallen`); missions and evaluations count only
    // the second as a fall (`fall::fell`), since a robot leaning on a rock still stands.
    use felis_server::sim::fall;
    let scenario = Scenario::load("flat").unwrap();
    let mut robot = SimRobot::from_scenario(&scenario, 1).unwrap();
    stand_for(&mut robot, 1.0);
    let t = robot.truth();
    assert!(!t.fallen_contact() && !fall::fallen(robot.world(), &t), "standing: no contact");
    // The rock's centroid 0.25 m ahead of the trunk's centre at its height: it overlaps the head.
    let p = t.p_base_w;
    let yaw = robot.world().base_rotation().euler_angles().2;
    let rock_at = [p[0] + 0.25 * yaw.cos(), p[1] + 0.25 * yaw.sin(), p[2]];
    assert!(robot.world_mut().place_rock(&rock_at, 0.0), "the flat scenario has a rock");
    robot.world_mut().step();
    let t = robot.truth();
    let contacts = robot.world().fall_contacts();
    assert!(t.body_on_rock && !t.body_on_terrain, "{contacts:?}");
    assert!(contacts.iter().any(|(_, what)| *what == "rock"), "{contacts:?}");
    assert!(fall::fallen(robot.world(), &t), "training ends the episode");
    assert!(!fall::fell(robot.world(), &t) && fall::fall_reason(robot.world(), &t).is_none(), "no fall");
    // The trunk lying on the ground, legs folded: a fall, named.
    let ground = robot.world().spec.ground_height(p[0], p[1]);
    robot.world_mut().reset_to(&[p[0] - 1.0, p[1], ground + 0.06], yaw, &go2::SIT_POS);
    robot.world_mut().step();
    let t = robot.truth();
    assert!(fall::fell(robot.world(), &t));
    let why = fall::fall_reason(robot.world(), &t).unwrap();
    assert!(why.contains("over the terrain"), "{why}");
}
