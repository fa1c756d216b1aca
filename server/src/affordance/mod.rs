//! Pose affordance (paper III-C): the base-pose goal for the navigation policy (Algorithm 1), the
//! contact point on the object (paper IV strategies) and the pedipulation push spline
//! (Algorithm 2), fed by `perception`.
//!
//! Pure functions, one module each: `transforms` (the frame operations Algorithm 1 names),
//! `base_pose` (Algorithm 1 and the sign convention on slopes), `contact`, `spline` (Algorithm 2),
//! `plan` (all of it for one target), `pipeline` (perception + plan, timed, with the config).

pub mod base_pose;
pub mod contact;
pub mod pipeline;
pub mod plan;
pub mod spline;
pub mod transforms;

pub use base_pose::{BasePoseGoal, PushSense, base_pose_goal};
pub use contact::Strategy;
pub use pipeline::{PipelineConfig, PipelineRun, Timings};
pub use plan::{AffordanceConfig, Plan, RobotPose};
pub use spline::PushSpline;
