//! One trial's report (paper Table III's columns and how the mission went): what `felis mission`
//! prints as JSON, what the experiments aggregate and the recorder's index row is made of.

use serde::Serialize;

use super::metrics::{self, TableRow};
use super::phase::{Failure, Phase};
use super::policies::NavigationMode;

/// The goal the base is sent to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Goal {
    /// World x, m.
    pub x_m: f64,
    /// World y, m.
    pub y_m: f64,
    /// World yaw, degrees.
    pub yaw_deg: f64,
    /// Distance from the base when planned, m.
    pub distance_m: f64,
}

/// One trial's outcome: Table III's columns and how the mission went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionReport {
    /// Scenario name.
    pub scenario: String,
    /// World seed.
    pub seed: u64,
    /// Contact strategy.
    pub strategy: crate::affordance::Strategy,
    /// The mission preset the settings started from (`mission::preset`).
    pub preset: super::preset::Preset,
    /// Confirmations automatic.
    pub auto: bool,
    /// How the base reached the goal.
    pub navigation: NavigationMode,
    /// Terrain slope at the object as perceived, degrees.
    pub slope_deg: Option<f64>,
    /// The world's slope, degrees (sim truth).
    pub slope_true_deg: f64,
    /// Table III's trace columns.
    #[serde(flatten)]
    pub table: TableRow,
    /// The phases with their start and duration, sim s.
    pub phases: Vec<super::phase::PhaseRecord>,
    /// Null, or why the trial stopped.
    pub failure: Option<FailureReport>,
    /// Controller mode at the end (go2_rl_ws label).
    pub final_mode: String,
    /// Sim time at the end, s.
    pub sim_s: f64,
    /// The base-pose goal.
    pub goal: Option<Goal>,
    /// The push point given to the spline (clamped), command frame, m.
    pub push_point_c: Option<[f64; 3]>,
    /// Perception runs.
    pub perceptions: usize,
    /// Goal changes after re-perceiving.
    pub replans: usize,
    /// The phase in which the trunk, a hip or a thigh first touched the rock (no fall: the robot
    /// stood on; `None` when it never did).
    pub body_on_rock_in: Option<Phase>,
    /// The rock as simulated (mass, size, friction, the force that slides it); `None` without one.
    pub rock: Option<metrics::RockFacts>,
    /// Intermediate navigation goals of the last route planned (`mission::approach`).
    pub route_waypoints: usize,
    /// Policy status ("ok" or the reason).
    pub policies: std::collections::BTreeMap<String, String>,
}

/// Why and where.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureReport {
    /// Phase it failed in.
    pub phase: Phase,
    /// One line.
    pub reason: String,
    /// The failure, machine-readable.
    pub detail: Failure,
}


/// A hand-made report of a done trial (or of one that failed with `failure`), for the tests of
/// what reads reports (the index row, the experiments' summaries).
#[cfg(test)]
pub(crate) mod test_support {
    use super::*;
    use crate::mission::metrics::TableRow;

    pub(crate) fn report(failure: Option<FailureReport>) -> MissionReport {
        MissionReport {
            scenario: "flat".into(),
            seed: 7,
            strategy: crate::affordance::Strategy::ClosestToFoot,
            preset: crate::mission::Preset::Felis,
            auto: true,
            navigation: NavigationMode::Teleport,
            slope_deg: Some(0.4),
            slope_true_deg: 0.0,
            table: TableRow {
                position_error_m: Some(0.02),
                yaw_error_deg: Some(1.0),
                position_error_nav_m: Some(0.06),
                yaw_error_nav_deg: Some(4.0),
                touch: true,
                waypoint_errors_m: Some([0.01, 0.02, 0.03, 0.04]),
                waypoint_errors_xy_m: Some([0.01, 0.01, 0.02, 0.04]),
                max_force_n: Some(40.0),
                foot_idle_n: Some(2.0),
                leg_rock_force_max_n: Some(45.0),
                foot_rock_force_max_n: Some(41.0),
                displacement_m: Some(0.2),
                efficiency: Some(0.5),
                rock_moved_before_push_m: Some(0.0),
            },
            phases: Vec::new(),
            failure,
            final_mode: "STANDING".into(),
            sim_s: 12.5,
            goal: Some(Goal { x_m: 1.0, y_m: -0.5, yaw_deg: 90.0, distance_m: 1.2 }),
            push_point_c: None,
            perceptions: 3,
            replans: 0,
            body_on_rock_in: None,
            rock: Some(metrics::RockFacts { mass_kg: 1.5, size_m: 0.25, height_m: 0.15, friction: 0.8, slide_force_n: 11.8 }),
            route_waypoints: 0,
            policies: Default::default(),
        }
    }
}

