//! The recording's topics, their schemas and encodings: the table of the module doc (`record`) in
//! code. Foxglove's well-known schemas come from the `foxglove` crate (protobuf file descriptor sets
//! named `foxglove.*`, as Foxglove requires to recognise them); ours are JSON with a JSON Schema,
//! named `felis.*` and versioned in the channel metadata.

use std::collections::BTreeMap;

use foxglove::Encode;
use foxglove::messages as fg;

/// Version of the `felis.*` schemas; bump it when a field changes meaning or goes away.
pub const SCHEMA_VERSION: u32 = 1;

/// Channel metadata key holding [`SCHEMA_VERSION`] on `felis.*` channels.
pub const SCHEMA_VERSION_KEY: &str = "felis.schema_version";

/// One recorded topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Topic {
    /// `/tf`.
    Tf,
    /// `/odom/truth`.
    OdomTruth,
    /// `/odom/estimate`.
    OdomEstimate,
    /// `/lidar/points`.
    LidarPoints,
    /// `/perception/points`.
    PerceptionPoints,
    /// `/perception/scene`.
    PerceptionScene,
    /// `/joint_states`.
    JointStates,
    /// `/foot_forces`.
    FootForces,
    /// `/odom/truth/twist`.
    BaseTwist,
    /// `/control/state`.
    ControlState,
    /// `/mission/phase`.
    MissionPhase,
    /// `/policy/observation`.
    PolicyObservation,
    /// `/policy/action`.
    PolicyAction,
    /// `/affordance/object`.
    AffordanceObject,
    /// `/affordance/target_base_pose`.
    AffordanceBasePose,
    /// `/affordance/target_foot_poses`.
    AffordanceFootPoses,
    /// `/trial/metrics`.
    TrialMetrics,
    /// `/odom/estimate/state`.
    EstimateState,
}

/// A schema as written to the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SchemaDef {
    /// Schema name (`foxglove.PointCloud`, `felis.JointStates`).
    pub name: String,
    /// Schema encoding (`protobuf`, `jsonschema`).
    pub encoding: String,
    /// Schema data (a FileDescriptorSet, a JSON Schema).
    pub data: Vec<u8>,
    /// Message encoding (`protobuf`, `json`).
    pub message_encoding: String,
}

fn foxglove_schema<T: Encode>() -> SchemaDef {
    let s = T::get_schema().expect("Foxglove's well-known messages have schemas");
    SchemaDef { name: s.name, encoding: s.encoding, data: s.data.into_owned(), message_encoding: T::get_message_encoding() }
}

const NUM_ARRAY: &str = r#"{"type":"array","items":{"type":"number"}}"#;

fn json_schema(name: &str, title: &str, properties: &[(&str, &str)]) -> SchemaDef {
    let props: Vec<String> = properties.iter().map(|(k, v)| format!("\"{k}\":{v}")).collect();
    let text = format!(
        "{{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"title\":\"{name}\",\"description\":\"{title}\",\
         \"type\":\"object\",\"properties\":{{{}}}}}",
        props.join(",")
    );
    SchemaDef { name: name.into(), encoding: "jsonschema".into(), data: text.into_bytes(), message_encoding: "json".into() }
}

impl Topic {
    /// Every topic, in channel-id order.
    pub const ALL: [Topic; 18] = [
        Topic::Tf,
        Topic::OdomTruth,
        Topic::OdomEstimate,
        Topic::LidarPoints,
        Topic::PerceptionPoints,
        Topic::PerceptionScene,
        Topic::JointStates,
        Topic::FootForces,
        Topic::BaseTwist,
        Topic::ControlState,
        Topic::MissionPhase,
        Topic::PolicyObservation,
        Topic::PolicyAction,
        Topic::AffordanceObject,
        Topic::AffordanceBasePose,
        Topic::AffordanceFootPoses,
        Topic::TrialMetrics,
        Topic::EstimateState,
    ];

    /// Index in [`Topic::ALL`].
    pub fn index(self) -> usize {
        Topic::ALL.iter().position(|t| *t == self).expect("every topic is in ALL")
    }

    /// The topic name.
    pub fn name(self) -> &'static str {
        match self {
            Topic::Tf => "/tf",
            Topic::OdomTruth => "/odom/truth",
            Topic::OdomEstimate => "/odom/estimate",
            Topic::LidarPoints => "/lidar/points",
            Topic::PerceptionPoints => "/perception/points",
            Topic::PerceptionScene => "/perception/scene",
            Topic::JointStates => "/joint_states",
            Topic::FootForces => "/foot_forces",
            Topic::BaseTwist => "/odom/truth/twist",
            Topic::ControlState => "/control/state",
            Topic::MissionPhase => "/mission/phase",
            Topic::PolicyObservation => "/policy/observation",
            Topic::PolicyAction => "/policy/action",
            Topic::AffordanceObject => "/affordance/object",
            Topic::AffordanceBasePose => "/affordance/target_base_pose",
            Topic::AffordanceFootPoses => "/affordance/target_foot_poses",
            Topic::TrialMetrics => "/trial/metrics",
            Topic::EstimateState => "/odom/estimate/state",
        }
    }

    /// The topic with this name.
    pub fn from_name(name: &str) -> Option<Topic> {
        Topic::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The schema name alone (cheap).
    pub fn schema_name(self) -> &'static str {
        match self {
            Topic::Tf => "foxglove.FrameTransforms",
            Topic::OdomTruth | Topic::OdomEstimate => "foxglove.PoseInFrame",
            Topic::LidarPoints | Topic::PerceptionPoints => "foxglove.PointCloud",
            Topic::PerceptionScene => "foxglove.SceneUpdate",
            Topic::JointStates => "felis.JointStates",
            Topic::FootForces => "felis.FootForces",
            Topic::BaseTwist => "felis.BaseTwist",
            Topic::ControlState => "felis.ControlState",
            Topic::MissionPhase => "felis.MissionPhase",
            Topic::PolicyObservation | Topic::PolicyAction => "felis.PolicyVector",
            Topic::AffordanceObject => "felis.ObjectFeatures",
            Topic::AffordanceBasePose => "felis.TargetBasePose",
            Topic::AffordanceFootPoses => "felis.TargetFootPoses",
            Topic::TrialMetrics => "felis.TrialMetrics",
            Topic::EstimateState => "felis.EstimateState",
        }
    }

    /// True for Foxglove's well-known schemas (protobuf).
    pub fn is_foxglove(self) -> bool {
        self.schema_name().starts_with("foxglove.")
    }

    /// The frame(s) the content is in, as documented.
    pub fn frame(self) -> &'static str {
        match self {
            Topic::Tf => "world → base → {FR,FL,RR,RL}_foot; world → rock",
            Topic::OdomTruth | Topic::OdomEstimate | Topic::LidarPoints | Topic::PerceptionPoints | Topic::PerceptionScene => "world",
            Topic::FootForces | Topic::AffordanceObject | Topic::AffordanceBasePose | Topic::TrialMetrics => "world",
            Topic::BaseTwist | Topic::EstimateState => "world and base",
            Topic::AffordanceFootPoses => "goal base frame and world",
            Topic::JointStates => "joint space, SDK order",
            _ => "—",
        }
    }

    /// Channel metadata.
    pub fn metadata(self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        if !self.is_foxglove() {
            m.insert(SCHEMA_VERSION_KEY.into(), SCHEMA_VERSION.to_string());
        }
        m.insert("felis.frame".into(), self.frame().into());
        m
    }

    /// The schema written for this topic.
    pub fn schema(self) -> SchemaDef {
        let v12 = NUM_ARRAY;
        match self {
            Topic::Tf => foxglove_schema::<fg::FrameTransforms>(),
            Topic::OdomTruth | Topic::OdomEstimate => foxglove_schema::<fg::PoseInFrame>(),
            Topic::LidarPoints | Topic::PerceptionPoints => foxglove_schema::<fg::PointCloud>(),
            Topic::PerceptionScene => foxglove_schema::<fg::SceneUpdate>(),
            Topic::JointStates => json_schema(
                "felis.JointStates",
                "Joint states, SDK order (FR, FL, RR, RL x hip, thigh, calf): q rad, dq rad/s, tau N.m; cmd = LowCmd in force",
                &[
                    ("q", v12),
                    ("dq", v12),
                    ("tau", v12),
                    (
                        "cmd",
                        r#"{"type":["object","null"],"properties":{"enabled":{"type":"array","items":{"type":"boolean"}},"q":{"type":"array","items":{"type":"number"}},"dq":{"type":"array","items":{"type":"number"}},"kp":{"type":"array","items":{"type":"number"}},"kd":{"type":"array","items":{"type":"number"}},"tau_ff":{"type":"array","items":{"type":"number"}}}}"#,
                    ),
                ],
            ),
            Topic::FootForces => json_schema(
                "felis.FootForces",
                "Foot contact forces (FR, FL, RR, RL): normal_n N, force_w world frame N; fr_rock_n FR-leg/rock force magnitude N",
                &[("normal_n", v12), ("force_w", r#"{"type":"array","items":{"type":"array","items":{"type":"number"}}}"#), ("fr_rock_n", r#"{"type":"number"}"#)],
            ),
            Topic::EstimateState => json_schema(
                "felis.EstimateState",
                "The state estimator beside /odom/estimate: v_b base velocity m/s, ground_z_m ground under the base (world, m), per foot (FR, FL, RR, RL) contact_probability and stance, position_std_m and velocity_std_mps (largest axis)",
                &[
                    ("v_b", v12),
                    ("ground_z_m", r#"{"type":"number"}"#),
                    ("contact_probability", v12),
                    ("stance", r#"{"type":"array","items":{"type":"boolean"}}"#),
                    ("position_std_m", r#"{"type":"number"}"#),
                    ("velocity_std_mps", r#"{"type":"number"}"#),
                ],
            ),
            Topic::BaseTwist => json_schema(
                "felis.BaseTwist",
                "Base velocities: v_w world m/s, v_b base m/s, w_b base rad/s, gravity_b unit gravity direction in base",
                &[("v_w", v12), ("v_b", v12), ("w_b", v12), ("gravity_b", v12)],
            ),
            Topic::ControlState => json_schema(
                "felis.ControlState",
                "FSM mode (Idle, Standing, Sitting, EmergencySitting, Walking, Pedipulation, Damping, Killed), go2_rl_ws label, faults",
                &[
                    ("mode", r#"{"type":"string"}"#),
                    ("label", r#"{"type":"string"}"#),
                    ("prev_mode", r#"{"type":"string"}"#),
                    ("fault", r#"{"type":["object","null"]}"#),
                    ("last_fault", r#"{"type":["object","null"]}"#),
                    ("driver", r#"{"type":"string"}"#),
                ],
            ),
            Topic::MissionPhase => {
                json_schema("felis.MissionPhase", "Mission phase change", &[("phase", r#"{"type":"string"}"#), ("detail", r#"{"type":"string"}"#)])
            }
            Topic::PolicyObservation | Topic::PolicyAction => json_schema(
                "felis.PolicyVector",
                "A policy's observation or raw action vector (float32 values), in the policy's order; policy = locomotion | navigation | pedipulation",
                &[("policy", r#"{"type":"string"}"#), ("values", v12)],
            ),
            Topic::AffordanceObject => json_schema(
                "felis.ObjectFeatures",
                "Target object features, world frame, m",
                &[
                    ("cluster", r#"{"type":"integer"}"#),
                    ("centroid_w", v12),
                    ("aabb_min_w", v12),
                    ("aabb_max_w", v12),
                    ("extent_m", v12),
                    ("obb_centre_w", v12),
                    ("obb_axes_w", r#"{"type":"array","items":{"type":"array","items":{"type":"number"}}}"#),
                    ("obb_half_extents_m", v12),
                    ("points", r#"{"type":"integer"}"#),
                    ("height_m", r#"{"type":["number","null"]}"#),
                    ("local_slope_deg", r#"{"type":["number","null"]}"#),
                    ("ground_origin_w", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("ascent_dir_xy", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("ground_normal_w", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("distance_m", r#"{"type":"number"}"#),
                    ("candidates", r#"{"type":"integer"}"#),
                ],
            ),
            Topic::AffordanceBasePose => json_schema(
                "felis.TargetBasePose",
                "Algorithm 1 base-pose goal: world position m, yaw rad; base-frame goal at planning time; push heading rad",
                &[
                    ("p_goal_w", v12),
                    ("yaw_goal_w", r#"{"type":"number"}"#),
                    ("p_goal_b", v12),
                    ("yaw_goal_b", r#"{"type":"number"}"#),
                    ("push_heading_w", r#"{"type":"number"}"#),
                    ("heading_source", r#"{"type":"string"}"#),
                ],
            ),
            Topic::AffordanceFootPoses => json_schema(
                "felis.TargetFootPoses",
                "Contact points (world, m), p_push and Algorithm 2 waypoints/spline (goal base frame: x, y; z above ground; and world)",
                &[
                    ("strategy", r#"{"type":"string"}"#),
                    ("contacts", r#"{"type":"array","items":{"type":"object","properties":{"strategy":{"type":"string"},"p_w":{"type":"array","items":{"type":"number"}}}}}"#),
                    ("p_push_b", v12),
                    ("waypoints_b", r#"{"type":"array","items":{"type":"array","items":{"type":"number"}}}"#),
                    ("waypoints_w", r#"{"type":"array","items":{"type":"array","items":{"type":"number"}}}"#),
                    ("spline_b", r#"{"type":"array","items":{"type":"array","items":{"type":"number"}}}"#),
                    ("spline_w", r#"{"type":"array","items":{"type":"array","items":{"type":"number"}}}"#),
                    ("duration_s", r#"{"type":"number"}"#),
                ],
            ),
            Topic::TrialMetrics => json_schema(
                "felis.TrialMetrics",
                "The trial's index row; null = not produced by this run",
                &[
                    ("scenario", r#"{"type":"string"}"#),
                    ("seed", r#"{"type":"integer"}"#),
                    ("duration_s", r#"{"type":["number","null"]}"#),
                    ("slope_deg", r#"{"type":["number","null"]}"#),
                    ("perceived_slope_deg", r#"{"type":["number","null"]}"#),
                    ("object_extent_m", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("object_centroid_w", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("object_points", r#"{"type":["integer","null"]}"#),
                    ("target_base_pose", r#"{"type":["array","null"],"items":{"type":"number"},"description":"x m, y m, yaw rad (world)"}"#),
                    ("achieved_base_pose", r#"{"type":["array","null"],"items":{"type":"number"},"description":"x m, y m, yaw rad (world)"}"#),
                    ("strategy", r#"{"type":["string","null"]}"#),
                    ("contact_point_w", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("waypoint_errors_m", r#"{"type":["array","null"],"items":{"type":"number"}}"#),
                    ("max_force_n", r#"{"type":["number","null"]}"#),
                    ("displacement_m", r#"{"type":["number","null"]}"#),
                    ("efficiency", r#"{"type":["number","null"]}"#),
                    ("outcome", r#"{"type":["string","null"],"enum":["done","failed",null]}"#),
                    ("failure", r#"{"type":["string","null"]}"#),
                ],
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        let mut names: Vec<&str> = Topic::ALL.iter().map(|t| t.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Topic::ALL.len());
        for t in Topic::ALL {
            assert_eq!(Topic::from_name(t.name()), Some(t));
            assert_eq!(Topic::ALL[t.index()], t);
        }
    }

    #[test]
    fn schemas_are_named_as_foxglove_expects() {
        assert_eq!(Topic::LidarPoints.schema().name, "foxglove.PointCloud");
        assert_eq!(Topic::PerceptionScene.schema().name, "foxglove.SceneUpdate");
        assert_eq!(Topic::Tf.schema().name, "foxglove.FrameTransforms");
        assert_eq!(Topic::OdomTruth.schema().name, "foxglove.PoseInFrame");
        for t in Topic::ALL {
            let s = t.schema();
            assert_eq!(s.name, t.schema_name());
            assert!(!s.data.is_empty());
            if t.is_foxglove() {
                assert_eq!((s.encoding.as_str(), s.message_encoding.as_str()), ("protobuf", "protobuf"));
            } else {
                assert_eq!((s.encoding.as_str(), s.message_encoding.as_str()), ("jsonschema", "json"));
                let v: serde_json::Value = serde_json::from_slice(&s.data).expect("JSON Schema parses");
                assert_eq!(v["title"], t.schema_name());
                assert_eq!(t.metadata()[SCHEMA_VERSION_KEY], SCHEMA_VERSION.to_string());
            }
        }
    }
}
