//! Mission presets: `felis` (the defaults, our settings) and `paper` (as close to the paper and
//! the authors' go2_rl_ws deployment as the simulator allows), so a figure printed beside the
//! paper's can be computed with the paper's own pipeline settings (paper III-C, IV, V).
//!
//! `paper` changes, from the `felis` defaults:
//! * Algorithm 2's T = 4 s (go2_rl_ws `push_duration_sec`; `felis`: 1.0 s);
//! * the base-pose goal sent directly (no approach route), navigation ending at the reach
//!   thresholds (paper IV: "within a predefined threshold"; `felis`: docking to 2.5 cm / 2° and
//!   the docking command holding the goal while Pedipulate is awaited);
//! * the goal computed once (paper III-C; `felis`: re-planned when the object seems to move);
//! * the slope as the mean of the footprint's ground normals (paper V; `felis`: a plane fit);
//! * the contact point closest to the base (paper V);
//! * the spline body-fixed, as the executor sends it (`felis`: held in the world at the trigger);
//! * the foot's command jumping to home on entering Pedipulation, as the executor's HOME_HOLD
//!   publishes it (`felis`: a 0.5 s ramp);
//! * navigation commands clipped at go2_rl_ws' ±1.0 (`felis`: ±0.6).
//!
//! Both keep p_ee,d at x 0.35 m (`affordance::base_pose`: the paper's V describes "a robot
//! morphology-dependent translational offset ... keeping the object in robot's reach"; its
//! Algorithm 1 text names the training box's mean, x 0.45 m, which `p_ee_d_b = None` gives), the
//! perception pipeline's clean-ups, and the policies shipped in `assets/policies/`.

use super::config::{MissionConfig, PushFrame};
use crate::affordance::spline::EXECUTOR_DURATION_S;
use crate::affordance::Strategy;
use crate::perception::slope::SlopeMethod;

pub use super::config::Preset;

impl Preset {
    /// The mission config of this preset, every other key at its default.
    pub fn config(self) -> MissionConfig {
        let mut cfg = MissionConfig { preset: self, ..MissionConfig::default() };
        if self == Preset::Paper {
            cfg.pipeline.affordance.spline.duration_s = EXECUTOR_DURATION_S;
            cfg.approach.enabled = false;
            cfg.dock.enabled = false;
            cfg.converge_s = 0.0;
            cfg.replan_shift_m = f64::INFINITY;
            cfg.pipeline.perception.slope.method = SlopeMethod::MeanNormal;
            cfg.pipeline.affordance.contact.strategy = Strategy::ClosestToBase;
            cfg.push_frame = PushFrame::Base;
            cfg.home_ramp_s = 0.0;
            cfg.navigation_clip = 1.0;
        }
        cfg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn felis_is_the_defaults_and_paper_differs_where_the_module_says() {
        assert_eq!(Preset::Felis.config(), MissionConfig::default());
        let p = Preset::Paper.config();
        assert_eq!(p.preset, Preset::Paper);
        assert_eq!(p.pipeline.affordance.spline.duration_s, 4.0);
        assert!(!p.approach.enabled && !p.dock.enabled && p.converge_s == 0.0);
        assert_eq!(p.replan_shift_m, f64::INFINITY);
        assert_eq!(p.pipeline.perception.slope.method, SlopeMethod::MeanNormal);
        assert_eq!(p.strategy(), Strategy::ClosestToBase);
        assert_eq!((p.push_frame, p.home_ramp_s, p.navigation_clip), (PushFrame::Base, 0.0, 1.0));
        // Everything else is the default: no difference left unnamed.
        let named = MissionConfig {
            preset: Preset::Felis,
            pipeline: MissionConfig::default().pipeline,
            approach: MissionConfig::default().approach,
            dock: MissionConfig::default().dock,
            converge_s: MissionConfig::default().converge_s,
            replan_shift_m: MissionConfig::default().replan_shift_m,
            push_frame: PushFrame::World,
            home_ramp_s: MissionConfig::default().home_ramp_s,
            navigation_clip: MissionConfig::default().navigation_clip,
            ..p.clone()
        };
        assert_eq!(named, MissionConfig::default());
        let mut pipeline = p.pipeline.clone();
        pipeline.affordance.spline.duration_s = crate::affordance::spline::DEFAULT_DURATION_S;
        pipeline.perception.slope.method = SlopeMethod::PlaneFit;
        assert_eq!(pipeline, MissionConfig::default().pipeline);
        p.validate().unwrap();
        assert_eq!(Preset::Paper.name(), "paper");
    }
}
