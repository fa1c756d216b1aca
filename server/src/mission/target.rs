//! What a perception run means for the mission (paper V: the executor acts on exactly one object):
//! how many objects are in view, and whether the run gives a plan, nothing yet, or a failure.

use super::phase::Failure;
use crate::affordance::pipeline::PipelineRun;
use crate::affordance::Plan;

/// Objects in view: the clusters, counting those whose centroid lies within `same_object_within_m`
/// of the target's as part of it (DBSCAN splits a sparsely hit rock into fragments; seen on the
/// simulator's LiDAR, e.g. scenario `flat` seed 4: 31 + 10 points of one rock).
pub fn objects_in_view(run: &PipelineRun, same_object_within_m: f64) -> usize {
    let clusters = &run.perception.clusters;
    let Some(target) = run.perception.target_cluster() else { return clusters.len() };
    let c = target.features.centroid.xy();
    1 + clusters.iter().filter(|k| (k.features.centroid.xy() - c).norm() > same_object_within_m).count()
}

/// What one perception run means for the mission: a plan, nothing yet (keep scanning), or a
/// failure (several objects when exactly one is required, an object without a contact point).
pub fn decide_target(run: &PipelineRun, require_single_object: bool, same_object_within_m: f64) -> Result<Option<Plan>, Failure> {
    let count = objects_in_view(run, same_object_within_m);
    if count > 1 && require_single_object {
        return Err(Failure::SeveralObjects { count });
    }
    match (&run.plan, run.perception.target) {
        (Some(plan), _) => Ok(Some(plan.clone())),
        (None, Some(_)) => Err(Failure::NoPlan { reason: "the object has no contact point for the strategy".into() }),
        (None, None) => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::affordance::pipeline;
    use crate::affordance::plan::with_heading;
    use crate::affordance::{PipelineConfig, RobotPose};
    use crate::sim::scenario::wrap_angle;
    use nalgebra::Vector3;
    use crate::perception::synthetic::{self, Obstacle, SceneSpec, Shape};
    use nalgebra::Vector2;

    fn run_on(spec: &SceneSpec) -> PipelineRun {
        pipeline::run(&synthetic::generate(spec).points, &RobotPose::default(), &PipelineConfig::default()).unwrap()
    }

    #[test]
    fn one_rock_plans_two_rocks_fail_none_keeps_scanning() {
        let one = SceneSpec::rock_on_slope(12_000, 3);
        assert!(matches!(decide_target(&run_on(&one), true, 0.4), Ok(Some(_))));
        let mut two = one.clone();
        two.obstacles.push(Obstacle { centre_xy: Vector2::new(2.4, -0.9), shape: Shape::Ellipsoid { semi_axes: Vector3::new(0.2, 0.15, 0.12) }, yaw_rad: 0.0 });
        let run = run_on(&two);
        assert_eq!(run.perception.clusters.len(), 2, "the synthetic scene has two rocks");
        assert_eq!(decide_target(&run, true, 0.4), Err(Failure::SeveralObjects { count: 2 }));
        // Fragments within the merge radius count as one object.
        assert_eq!(objects_in_view(&run, 2.0), 1);
        // Without the executor's rule the nearest one is planned for.
        assert!(matches!(decide_target(&run, false, 0.4), Ok(Some(_))));
        // Forcing the pushing heading: the plan's own ψ gives the plan back; another ψ moves the goal
        // around the object at the same distance from its centre.
        let run = run_on(&one);
        let plan = run.plan.clone().unwrap();
        let cfg = crate::affordance::AffordanceConfig::default();
        let same = with_heading(&run.perception, &plan, &RobotPose::default(), &cfg, plan.push_heading_w).unwrap();
        assert!((same.goal.p_goal_w - plan.goal.p_goal_w).norm() < 1e-9 && same.p_push_b == plan.p_push_b);
        let turned = with_heading(&run.perception, &plan, &RobotPose::default(), &cfg, plan.push_heading_w + 1.0).unwrap();
        let o = run.perception.clusters[plan.target].centre.coords.xy();
        let r = |g: &crate::affordance::BasePoseGoal| (g.p_goal_w.xy() - o).norm();
        assert!((r(&turned.goal) - r(&plan.goal)).abs() < 1e-9 && (turned.goal.p_goal_w - plan.goal.p_goal_w).norm() > 0.2);
        assert!((wrap_angle(turned.goal.yaw_goal_w - plan.goal.yaw_goal_w) - 1.0).abs() < 1e-9);
        let mut none = one.clone();
        none.obstacles.clear();
        assert_eq!(decide_target(&run_on(&none), true, 0.4), Ok(None));
    }
}
