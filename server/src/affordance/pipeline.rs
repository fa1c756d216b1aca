//! The whole chain on one cloud, timed per stage: perception (paper V) then the plan (paper III-C).
//! The CLI (`felis perceive`) and the benchmark (`felis bench perceive`) both run it.

use std::time::Instant;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::plan::{self, AffordanceConfig, Plan, RobotPose};
use super::spline::SplineError;
use crate::perception::{ConfigError, Perception, PerceptionConfig, perceive};

/// Every setting of the chain; a TOML file with `[perception.*]` and `[affordance.*]` tables, any
/// key omitted keeps its default.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PipelineConfig {
    pub perception: PerceptionConfig,
    pub affordance: AffordanceConfig,
}

impl PipelineConfig {
    /// Parses and validates a TOML config.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let cfg: Self = toml::from_str(text)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Checks every value, naming the first bad key and why.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.perception.validate()?;
        self.affordance.validate()
    }
}

/// Wall time per stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    pub clean: f64,
    pub normals: f64,
    pub segmentation: f64,
    pub clustering: f64,
    pub slope: f64,
    pub affordance: f64,
    pub total: f64,
}

/// Perception, the plan (none without a target) and the timings.
#[derive(Debug, Clone)]
pub struct PipelineRun {
    pub perception: Perception,
    pub plan: Option<Plan>,
    pub timings: Timings,
}

/// Runs perception and planning on `raw` (the cloud's frame is the world of Algorithm 1).
pub fn run(raw: &[Point3<f64>], robot: &RobotPose, cfg: &PipelineConfig) -> Result<PipelineRun, SplineError> {
    let start = Instant::now();
    let perception = perceive(raw, &robot.p_w, &cfg.perception);
    let t = Instant::now();
    let plan = plan::plan(&perception, robot, &cfg.affordance)?;
    let affordance = t.elapsed().as_secs_f64() * 1e3;
    let p = perception.timings;
    let timings = Timings {
        clean: p.clean_ms,
        normals: p.normals_ms,
        segmentation: p.segmentation_ms,
        clustering: p.clustering_ms,
        slope: p.slope_ms,
        affordance,
        total: start.elapsed().as_secs_f64() * 1e3,
    };
    Ok(PipelineRun { perception, plan, timings })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_overrides_by_name_and_rejects_unknown_keys() {
        let cfg = PipelineConfig::from_toml_str(
            "[perception.segment]\nground_cosine = 0.9\n[affordance.contact]\nstrategy = \"closest-to-foot\"\n\
             [affordance.spline]\nduration_s = 5.0\n[perception.slope]\nmethod = \"mean-normal\"\n",
        )
        .unwrap();
        assert_eq!(cfg.perception.segment.ground_cosine, 0.9);
        assert_eq!(cfg.affordance.contact.strategy, super::super::Strategy::ClosestToFoot);
        assert_eq!(cfg.affordance.spline.duration_s, 5.0);
        assert_eq!(cfg.perception.dbscan, Default::default());
        assert!(PipelineConfig::from_toml_str("[perception.segment]\ncosine = 0.9\n").is_err());
        let err = PipelineConfig::from_toml_str("[affordance.spline]\nduration_s = -1.0\n").unwrap_err();
        assert!(err.to_string().contains("duration_s"), "{err}");
        let err = PipelineConfig::from_toml_str("[affordance.base_pose]\nsize_aware_ref_m = -0.1\n").unwrap_err();
        assert!(err.to_string().contains("size_aware_ref_m"), "{err}");
        assert!(PipelineConfig::from_toml_str("[affordance.base_pose]\nsize_aware_ref_m = 0.1\n").is_ok());
        assert_eq!(PipelineConfig::from_toml_str("").unwrap(), PipelineConfig::default());
    }

    #[test]
    fn default_config_round_trips_through_toml() {
        let text = toml::to_string(&PipelineConfig::default()).unwrap();
        assert_eq!(PipelineConfig::from_toml_str(&text).unwrap(), PipelineConfig::default());
    }

    #[test]
    fn timings_add_up() {
        let spec = crate::perception::synthetic::SceneSpec::rock_on_slope(5000, 2);
        let raw = crate::perception::synthetic::generate(&spec).points;
        let r = run(&raw, &RobotPose::default(), &PipelineConfig::default()).unwrap();
        let t = r.timings;
        let parts = t.clean + t.normals + t.segmentation + t.clustering + t.slope + t.affordance;
        assert!(parts <= t.total + 1e-6 && t.total > 0.0);
        assert!(r.plan.is_some());
    }
}
