//! `SimRobot`: the simulated Go2 behind the `Robot` trait, with its LiDAR. The pipeline drives it
//! exactly as it will drive the real robot; evaluation code may also read its ground truth.

use super::lidar::{Lidar, LidarScan};
use super::scenario::{Scenario, WorldSpec};
use super::sensors::SensorModel;
use super::world::{Truth, World};
use super::SimError;
use crate::robot::{BaseState, LowCmd, LowState, MissionRobot, Robot, RobotError};

/// A simulated robot in its world.
pub struct SimRobot {
    world: World,
    sensors: SensorModel,
    lidar: Lidar,
    state: LowState,
}

impl SimRobot {
    /// The world of `scenario` drawn with `seed`, its rock at rest (`world::settle_rock`).
    pub fn from_scenario(scenario: &Scenario, seed: u64) -> Result<Self, SimError> {
        let spec = super::world::settle_rock(scenario.draw(seed))?;
        let sensor_seed = spec.sensor_seed;
        let world = World::new(spec)?;
        let sensors = SensorModel::new(scenario.imu.clone(), scenario.encoders.clone(), sensor_seed);
        let lidar = Lidar::new(scenario.lidar.clone(), sensor_seed);
        Ok(Self::assemble(world, sensors, lidar))
    }

    /// A robot in a given world with given sensor models.
    pub fn assemble(world: World, mut sensors: SensorModel, lidar: Lidar) -> Self {
        let state = sensors.read(&world);
        Self { world, sensors, lidar, state }
    }

    /// A robot on flat ground with ideal sensors (tests).
    pub fn flat_ideal(scenario: &Scenario) -> Result<Self, SimError> {
        let world = World::new(WorldSpec::flat())?;
        Ok(Self::assemble(world, SensorModel::ideal(), Lidar::new(scenario.lidar.clone(), 0)))
    }

    /// Ground truth.
    pub fn truth(&self) -> Truth {
        self.world.truth()
    }

    /// The base's state of `truth`, over this world's terrain.
    pub fn base_state_of(&self, truth: &Truth) -> BaseState {
        base_state(&self.world, truth)
    }

    /// The world (for evaluation, rendering and tests).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, mutably (resets, pushes, randomisation).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Publishes a LiDAR cloud now.
    pub fn lidar_scan(&mut self) -> LidarScan {
        self.lidar.scan(&mut self.world)
    }

    /// Seconds between LiDAR clouds.
    pub fn lidar_period_s(&self) -> f64 {
        self.lidar.period_s()
    }
}

impl Robot for SimRobot {
    fn low_state(&self) -> &LowState {
        &self.state
    }

    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError> {
        self.world.set_command(cmd).map_err(|e| RobotError::BadCommand(e.to_string()))
    }

    fn advance(&mut self) -> Result<(), RobotError> {
        self.world.step();
        if !self.world.is_finite() {
            return Err(RobotError::Backend(SimError::Unstable(self.world.time()).to_string()));
        }
        self.state = self.sensors.read(&self.world);
        Ok(())
    }
}

/// The base's state of `truth`, over `world`'s terrain: what the simulator reports in place of the
/// real robot's estimate.
pub fn base_state(world: &World, truth: &Truth) -> BaseState {
    BaseState {
        time_s: truth.time_s,
        p_base_w: truth.p_base_w,
        q_base_w: truth.q_base_w,
        yaw_rad: world.base_rotation().euler_angles().2,
        v_base_b: truth.v_base_b,
        w_base_b: truth.w_base_b,
        g_proj_b: truth.g_proj_b,
        q: truth.q,
        dq: truth.dq,
        p_feet_w: truth.p_feet_w,
        foot_force: truth.foot_force,
        ground_z_m: world.spec.ground_height(truth.p_base_w[0], truth.p_base_w[1]),
    }
}

impl MissionRobot for SimRobot {
    fn base_state(&self) -> BaseState {
        self.base_state_of(&self.world.truth())
    }

    fn terrain_height_w(&self, x: f64, y: f64) -> f64 {
        self.world.spec.ground_height(x, y)
    }

    fn lidar_period_s(&self) -> f64 {
        SimRobot::lidar_period_s(self)
    }

    fn lidar_scan(&mut self) -> LidarScan {
        SimRobot::lidar_scan(self)
    }

    fn sim(&self) -> Option<&SimRobot> {
        Some(self)
    }

    fn sim_mut(&mut self) -> Option<&mut SimRobot> {
        Some(self)
    }
}
