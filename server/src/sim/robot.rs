//! `SimRobot`: the simulated Go2 behind the `Robot` trait, with its LiDAR. The pipeline drives it
//! exactly as it will drive the real robot; evaluation code may also read its ground truth.

use super::lidar::{Lidar, LidarScan};
use super::scenario::{Scenario, WorldSpec};
use super::sensors::SensorModel;
use super::world::{Truth, World};
use super::SimError;
use crate::robot::{LowCmd, LowState, Robot, RobotError};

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
