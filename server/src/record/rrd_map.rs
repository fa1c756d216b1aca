//! What `felis export-rrd` makes of a recording (issue 9 "Rerun: `felis export-rrd FILE.mcap` with
//! the same entities, so `rerun FILE.rrd` shows the trial"): the mapping from our topics to Rerun
//! entities as plain data ([`Item`]), so it is built and tested without the `rerun` crate; the
//! `rerun` feature's `record::rrd` turns items into Rerun archetypes and writes the `.rrd`.
//!
//! | topic | entity | Rerun archetype |
//! | --- | --- | --- |
//! | `/tf` | `world/base`, `world/base/{FR,FL,RR,RL}_foot`, `world/rock` | Transform3D (a trunk box, foot and rock markers logged once under them) |
//! | `/odom/truth`, `/odom/estimate` | `plots/base/position`, `plots/base_estimate/position` | Scalars x, y, z |
//! | `/lidar/points` | `world/lidar` | Points3D coloured by truth hit (terrain grey, rock orange, other blue) |
//! | `/perception/points` | `world/perception/points` | Points3D coloured by label (ground, object, target, other cluster) |
//! | `/perception/scene` | `world/perception/scene/<entity>/{boxes,spheres,arrows,lines,labels}` | Boxes3D, Points3D, Arrows3D, LineStrips3D: cluster boxes, slope, goal, push heading, contacts, spline, waypoints (the scene is cleared first, as its deletion says) |
//! | `/joint_states` | `plots/joints/{q,dq,tau}` | Scalars, 12 series (SDK order names) |
//! | `/foot_forces` | `plots/feet/normal_n`, `plots/feet/fr_rock_n` | Scalars |
//! | `/odom/truth/twist` | `plots/base/v_b`, `plots/base/w_b` | Scalars |
//! | `/policy/observation`, `/policy/action` | `plots/policy/<policy>/{observation,action}` | Scalars |
//! | `/control/state` | `log/control` | TextLog on mode change and fault |
//! | `/mission/phase` | `log/mission` | TextLog |
//! | `/affordance/*`, `/trial/metrics` | `affordance/{object,target_base_pose,target_foot_poses}`, `trial/metrics` | TextDocument (the JSON) |
//!
//! Time: one timeline `sim_time`, the message's log time. A message that does not decode is
//! skipped and counted, never a panic.

use std::collections::BTreeMap;

use foxglove::messages as fg;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::reader::{Decoded, RecordedMessage, decode};
use super::topics::Topic;
use crate::go2::{FOOT_NAMES, JOINT_NAMES_SDK};

/// RGBA.
pub type Rgba = [u8; 4];

/// One thing to log at one entity path.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A transform of the entity relative to its parent entity.
    Transform {
        /// Entity path.
        path: String,
        /// Translation, m.
        translation: [f32; 3],
        /// Rotation, quaternion (x, y, z, w).
        rotation_xyzw: [f32; 4],
    },
    /// Points (or spheres: `radii`).
    Points {
        /// Entity path.
        path: String,
        /// Positions, m.
        positions: Vec<[f32; 3]>,
        /// Per point (or one for all).
        colors: Vec<Rgba>,
        /// Per point, m (empty: the viewer's default).
        radii: Vec<f32>,
        /// Per point (empty: none).
        labels: Vec<String>,
    },
    /// Oriented boxes.
    Boxes {
        /// Entity path.
        path: String,
        /// Centres, m.
        centers: Vec<[f32; 3]>,
        /// Half sizes, m.
        half_sizes: Vec<[f32; 3]>,
        /// Rotations (x, y, z, w).
        rotations_xyzw: Vec<[f32; 4]>,
        /// Per box.
        colors: Vec<Rgba>,
    },
    /// Arrows.
    Arrows {
        /// Entity path.
        path: String,
        /// Tails, m.
        origins: Vec<[f32; 3]>,
        /// Tail to tip, m.
        vectors: Vec<[f32; 3]>,
        /// Per arrow.
        colors: Vec<Rgba>,
    },
    /// Line strips.
    Lines {
        /// Entity path.
        path: String,
        /// Each strip's points, m.
        strips: Vec<Vec<[f32; 3]>>,
        /// Per strip.
        colors: Vec<Rgba>,
    },
    /// One sample of one or more time series.
    Scalars {
        /// Entity path.
        path: String,
        /// One value per series.
        values: Vec<f64>,
    },
    /// The names of an entity's series (logged once, static).
    SeriesNames {
        /// Entity path.
        path: String,
        /// One per series.
        names: Vec<String>,
    },
    /// A log line.
    Text {
        /// Entity path.
        path: String,
        /// The line.
        text: String,
        /// `INFO`, `WARN`, `ERROR`.
        level: &'static str,
    },
    /// A document (Markdown).
    Document {
        /// Entity path.
        path: String,
        /// Markdown.
        markdown: String,
    },
    /// Clears an entity and everything under it.
    Clear {
        /// Entity path.
        path: String,
    },
}

impl Item {
    /// The entity path.
    pub fn path(&self) -> &str {
        match self {
            Item::Transform { path, .. }
            | Item::Points { path, .. }
            | Item::Boxes { path, .. }
            | Item::Arrows { path, .. }
            | Item::Lines { path, .. }
            | Item::Scalars { path, .. }
            | Item::SeriesNames { path, .. }
            | Item::Text { path, .. }
            | Item::Document { path, .. }
            | Item::Clear { path } => path,
        }
    }
}

/// The entity path of a `/tf` frame.
pub fn frame_path(frame: &str) -> String {
    match frame {
        "world" => "world".into(),
        "base" => "world/base".into(),
        "rock" => "world/rock".into(),
        f if FOOT_NAMES.contains(&f) => format!("world/base/{f}"),
        f => format!("world/frames/{}", sanitize(f)),
    }
}

fn sanitize(s: &str) -> String {
    let t: String = s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '_' }).collect();
    if t.is_empty() { "_".into() } else { t }
}

/// Colour of a `/lidar/points` truth hit: terrain grey, rock orange, other blue.
pub fn hit_color(hit: u8) -> Rgba {
    match hit {
        0 => [150, 150, 150, 255],
        1 => [255, 128, 0, 255],
        _ => [60, 120, 255, 255],
    }
}

/// Colour of a `/perception/points` label: ground green-grey, object not clustered yellow, target
/// cluster orange, other cluster blue.
pub fn label_color(label: u8) -> Rgba {
    match label {
        0 => [120, 150, 120, 255],
        1 => [230, 220, 60, 255],
        2 => [255, 110, 0, 255],
        _ => [60, 120, 255, 255],
    }
}

fn rgba(c: &Option<fg::Color>) -> Rgba {
    let c = (*c).unwrap_or(fg::Color { r: 1.0, g: 1.0, b: 1.0, a: 1.0 });
    [c.r, c.g, c.b, c.a].map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// x, y, z and a `u8` label field (`hit` or `label`) of each point of a Foxglove point cloud
/// (little-endian float32 x, y, z at their offsets); empty when the layout does not fit.
pub fn cloud_points(c: &fg::PointCloud) -> Vec<([f32; 3], u8)> {
    super::reader::cloud_points(c).into_iter().map(|(p, _, label)| (p, label)).collect()
}

fn pose_parts(p: &Option<fg::Pose>) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let t = p.as_ref().and_then(|p| p.position).map_or(Vector3::zeros(), |v| Vector3::new(v.x, v.y, v.z));
    let q = p.as_ref().and_then(|p| p.orientation).map_or(UnitQuaternion::identity(), |q| {
        let q = Quaternion::new(q.w, q.x, q.y, q.z);
        if q.norm() > 1e-9 && q.coords.iter().all(|v| v.is_finite()) { UnitQuaternion::from_quaternion(q) } else { UnitQuaternion::identity() }
    });
    (t, q)
}

fn f3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn xyzw(q: &UnitQuaternion<f64>) -> [f32; 4] {
    [q.i as f32, q.j as f32, q.k as f32, q.w as f32]
}

/// The items of one `foxglove.SceneUpdate` under `root`: a clear (the update deletes everything
/// before), then per scene entity its cubes, spheres, arrows, lines and texts (as labelled points).
pub fn scene_items(root: &str, s: &fg::SceneUpdate) -> Vec<Item> {
    let mut out = Vec::new();
    if !s.deletions.is_empty() {
        out.push(Item::Clear { path: root.into() });
    }
    for e in &s.entities {
        let base = format!("{root}/{}", sanitize_path(&e.id));
        if !e.cubes.is_empty() {
            let (mut centers, mut half_sizes, mut rotations_xyzw, mut colors) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for c in &e.cubes {
                let (t, q) = pose_parts(&c.pose);
                let size = c.size.map_or([0.0; 3], |s| [s.x, s.y, s.z]);
                centers.push(f3(&t));
                half_sizes.push(size.map(|v| (0.5 * v) as f32));
                rotations_xyzw.push(xyzw(&q));
                colors.push(rgba(&c.color));
            }
            out.push(Item::Boxes { path: format!("{base}/boxes"), centers, half_sizes, rotations_xyzw, colors });
        }
        if !e.spheres.is_empty() {
            let positions = e.spheres.iter().map(|s| f3(&pose_parts(&s.pose).0)).collect();
            let radii = e.spheres.iter().map(|s| s.size.map_or(0.02, |v| 0.5 * v.x) as f32).collect();
            let colors = e.spheres.iter().map(|s| rgba(&s.color)).collect();
            out.push(Item::Points { path: format!("{base}/spheres"), positions, colors, radii, labels: Vec::new() });
        }
        if !e.arrows.is_empty() {
            let (mut origins, mut vectors, mut colors) = (Vec::new(), Vec::new(), Vec::new());
            for a in &e.arrows {
                let (t, q) = pose_parts(&a.pose);
                origins.push(f3(&t));
                vectors.push(f3(&(q * Vector3::x() * (a.shaft_length + a.head_length))));
                colors.push(rgba(&a.color));
            }
            out.push(Item::Arrows { path: format!("{base}/arrows"), origins, vectors, colors });
        }
        if !e.lines.is_empty() {
            let strips = e
                .lines
                .iter()
                .map(|l| {
                    let (t, q) = pose_parts(&l.pose);
                    l.points.iter().map(|p| f3(&(q * Vector3::new(p.x, p.y, p.z) + t))).collect()
                })
                .collect();
            let colors = e.lines.iter().map(|l| rgba(&l.color)).collect();
            out.push(Item::Lines { path: format!("{base}/lines"), strips, colors });
        }
        if !e.texts.is_empty() {
            let positions = e.texts.iter().map(|t| f3(&pose_parts(&t.pose).0)).collect();
            let labels = e.texts.iter().map(|t| t.text.clone()).collect();
            out.push(Item::Points { path: format!("{base}/labels"), positions, colors: vec![[255, 255, 255, 255]], radii: vec![0.005], labels });
        }
    }
    out
}

/// An entity id as one path part per `/`-separated piece (`cluster/0` stays two parts).
fn sanitize_path(id: &str) -> String {
    id.split('/').map(sanitize).collect::<Vec<_>>().join("/")
}

fn nums(v: &serde_json::Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(serde_json::Value::as_f64).collect()
}

fn document(path: &str, v: &serde_json::Value) -> Item {
    let pretty = serde_json::to_string_pretty(v).unwrap_or_default();
    Item::Document { path: path.into(), markdown: format!("```json\n{pretty}\n```") }
}

/// Series names logged once, before any message.
pub fn static_items() -> Vec<Item> {
    let names = |p: &str, n: Vec<String>| Item::SeriesNames { path: p.into(), names: n };
    let joints: Vec<String> = JOINT_NAMES_SDK.iter().map(|s| s.to_string()).collect();
    let feet: Vec<String> = FOOT_NAMES.iter().map(|s| s.to_string()).collect();
    let xyz = || ["x", "y", "z"].map(String::from).to_vec();
    let mut v = vec![
        names("plots/joints/q", joints.clone()),
        names("plots/joints/dq", joints.clone()),
        names("plots/joints/tau", joints),
        names("plots/feet/normal_n", feet),
        names("plots/feet/fr_rock_n", vec!["FR leg / rock".into()]),
        names("plots/base/position", xyz()),
        names("plots/base_estimate/position", xyz()),
        names("plots/base/v_b", xyz()),
        names("plots/base/w_b", xyz()),
    ];
    // The robot's shape under its frames: the Go2 trunk (0.376 × 0.094 × 0.114 m), the feet
    // (0.022 m spheres) and a marker at the rock's centre.
    v.push(Item::Boxes {
        path: "world/base/trunk".into(),
        centers: vec![[0.0; 3]],
        half_sizes: vec![[0.188, 0.047, 0.057]],
        rotations_xyzw: vec![[0.0, 0.0, 0.0, 1.0]],
        colors: vec![[200, 200, 210, 255]],
    });
    for f in FOOT_NAMES {
        v.push(Item::Points { path: format!("world/base/{f}/foot"), positions: vec![[0.0; 3]], colors: vec![[40, 40, 40, 255]], radii: vec![0.022], labels: Vec::new() });
    }
    v.push(Item::Points { path: "world/rock/centre".into(), positions: vec![[0.0; 3]], colors: vec![[255, 128, 0, 255]], radii: vec![0.03], labels: vec!["rock".into()] });
    v
}

/// What the mapping keeps between messages.
#[derive(Debug, Default)]
pub struct MapState {
    last_mode: Option<String>,
    /// Messages that did not decode, per topic.
    pub skipped: BTreeMap<String, u64>,
    /// Policy entities whose series were named.
    named: std::collections::BTreeSet<String>,
}

/// The items of one recorded message (none for a topic we do not know or one that does not decode).
pub fn message_items(m: &RecordedMessage, st: &mut MapState) -> Vec<Item> {
    let Some(topic) = m.topic else { return Vec::new() };
    let decoded = match decode(topic, &m.data) {
        Ok(d) => d,
        Err(_) => {
            *st.skipped.entry(m.topic_name.clone()).or_default() += 1;
            return Vec::new();
        }
    };
    let mut out = Vec::new();
    match (topic, decoded) {
        (Topic::Tf, Decoded::Frames(f)) => {
            for t in &f.transforms {
                let tr = t.translation.map_or([0.0; 3], |v| [v.x as f32, v.y as f32, v.z as f32]);
                let q = t.rotation.map_or([0.0, 0.0, 0.0, 1.0], |q| [q.x as f32, q.y as f32, q.z as f32, q.w as f32]);
                out.push(Item::Transform { path: frame_path(&t.child_frame_id), translation: tr, rotation_xyzw: q });
            }
        }
        (Topic::OdomTruth | Topic::OdomEstimate, Decoded::Pose(p)) => {
            let (t, _) = pose_parts(&p.pose);
            let path = if topic == Topic::OdomTruth { "plots/base/position" } else { "plots/base_estimate/position" };
            out.push(Item::Scalars { path: path.into(), values: vec![t.x, t.y, t.z] });
        }
        (Topic::LidarPoints | Topic::PerceptionPoints, Decoded::Cloud(c)) => {
            let pts = cloud_points(&c);
            let color = if topic == Topic::LidarPoints { hit_color } else { label_color };
            let path = if topic == Topic::LidarPoints { "world/lidar" } else { "world/perception/points" };
            out.push(Item::Points {
                path: path.into(),
                positions: pts.iter().map(|p| p.0).collect(),
                colors: pts.iter().map(|p| color(p.1)).collect(),
                radii: vec![0.01],
                labels: Vec::new(),
            });
        }
        (Topic::PerceptionScene, Decoded::Scene(s)) => out.extend(scene_items("world/perception/scene", &s)),
        (_, Decoded::Json(v)) => json_items(topic, &v, st, &mut out),
        _ => {
            *st.skipped.entry(m.topic_name.clone()).or_default() += 1;
        }
    }
    out
}

fn json_items(topic: Topic, v: &serde_json::Value, st: &mut MapState, out: &mut Vec<Item>) {
    let series = |out: &mut Vec<Item>, path: &str, key: &str| {
        if let Some(values) = nums(&v[key]) {
            out.push(Item::Scalars { path: path.into(), values });
        }
    };
    match topic {
        Topic::JointStates => {
            for k in ["q", "dq", "tau"] {
                series(out, &format!("plots/joints/{k}"), k);
            }
        }
        Topic::FootForces => {
            series(out, "plots/feet/normal_n", "normal_n");
            if let Some(f) = v["fr_rock_n"].as_f64() {
                out.push(Item::Scalars { path: "plots/feet/fr_rock_n".into(), values: vec![f] });
            }
        }
        Topic::BaseTwist => {
            series(out, "plots/base/v_b", "v_b");
            series(out, "plots/base/w_b", "w_b");
        }
        Topic::PolicyObservation | Topic::PolicyAction => {
            let policy = sanitize(v["policy"].as_str().unwrap_or("unknown"));
            let kind = if topic == Topic::PolicyObservation { "observation" } else { "action" };
            let path = format!("plots/policy/{policy}/{kind}");
            if let Some(values) = nums(&v["values"]) {
                if st.named.insert(path.clone()) {
                    out.push(Item::SeriesNames { path: path.clone(), names: (0..values.len()).map(|i| format!("{kind}[{i}]")).collect() });
                }
                out.push(Item::Scalars { path, values });
            }
        }
        Topic::ControlState => {
            let mode = v["label"].as_str().or(v["mode"].as_str()).unwrap_or("?").to_string();
            if let Some(f) = v["fault"].as_object() {
                let cause = f.get("cause").and_then(|c| c.as_str()).unwrap_or("fault");
                out.push(Item::Text { path: "log/control".into(), text: format!("FAULT: {cause} → {mode}"), level: "ERROR" });
            } else if st.last_mode.as_deref() != Some(mode.as_str()) {
                out.push(Item::Text { path: "log/control".into(), text: format!("mode {mode}"), level: "INFO" });
            }
            st.last_mode = Some(mode);
        }
        Topic::MissionPhase => {
            let phase = v["phase"].as_str().unwrap_or("?");
            let detail = v["detail"].as_str().unwrap_or("");
            let text = if detail.is_empty() { format!("phase {phase}") } else { format!("phase {phase}: {detail}") };
            out.push(Item::Text { path: "log/mission".into(), text, level: if phase == "failed" { "WARN" } else { "INFO" } });
        }
        Topic::AffordanceObject => out.push(document("affordance/object", v)),
        Topic::AffordanceBasePose => out.push(document("affordance/target_base_pose", v)),
        Topic::AffordanceFootPoses => out.push(document("affordance/target_foot_poses", v)),
        Topic::TrialMetrics => out.push(document("trial/metrics", v)),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::encode::{encode, scene};
    use crate::record::samples::{Cloud, ControlState, Frames, JointStates, PhaseChange, PolicyVector, Sample, WorldPose};
    use felis_shared::modes::Mode;

    fn message(topic: Topic, data: Vec<u8>) -> RecordedMessage {
        RecordedMessage { topic: Some(topic), channel_id: 0, topic_name: topic.name().into(), sequence: 0, log_time_ns: 0, data }
    }

    fn encoded(sample: Sample) -> Vec<RecordedMessage> {
        let mut out = Vec::new();
        encode(0, &sample, &mut out);
        out.into_iter().map(|(t, d)| message(t, d)).collect()
    }

    #[test]
    fn transforms_go_to_the_frame_tree() {
        let f = Frames { base: WorldPose { p_w: [1.0, 2.0, 0.3], q_wxyz: [1.0, 0.0, 0.0, 0.0] }, feet_w: [[1.2, 1.9, 0.0]; 4], rock: Some(WorldPose { p_w: [2.0, 0.0, 0.1], q_wxyz: [1.0, 0.0, 0.0, 0.0] }) };
        let items = message_items(&encoded(Sample::Frames(f))[0], &mut MapState::default());
        let paths: Vec<&str> = items.iter().map(Item::path).collect();
        assert_eq!(paths, ["world/base", "world/base/FR_foot", "world/base/FL_foot", "world/base/RR_foot", "world/base/RL_foot", "world/rock"]);
        let Item::Transform { translation, .. } = &items[1] else { panic!() };
        assert!((translation[0] - 0.2).abs() < 1e-6 && (translation[2] + 0.3).abs() < 1e-6, "foot in the base frame: {translation:?}");
        assert_eq!(frame_path("odd frame"), "world/frames/odd_frame");
    }

    #[test]
    fn clouds_keep_their_points_and_label_colours() {
        let c = Cloud { frame: "world".into(), points: vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], hits: vec![0, 1] };
        let items = message_items(&encoded(Sample::Lidar(c))[0], &mut MapState::default());
        let [Item::Points { path, positions, colors, .. }] = &items[..] else { panic!("{items:?}") };
        assert_eq!(path, "world/lidar");
        assert_eq!(positions, &vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        assert_eq!(colors, &vec![hit_color(0), hit_color(1)]);
        let bad = fg::PointCloud { point_stride: 2, ..fg::PointCloud::default() };
        assert!(cloud_points(&bad).is_empty(), "no x/y/z fields: no points, no panic");
    }

    #[test]
    fn json_channels_become_series_and_logs() {
        let mut st = MapState::default();
        let j = JointStates { q: [0.1; 12], dq: [0.0; 12], tau: [1.0; 12], cmd: None };
        let items = message_items(&encoded(Sample::Joints(j))[0], &mut st);
        assert_eq!(items.iter().map(Item::path).collect::<Vec<_>>(), ["plots/joints/q", "plots/joints/dq", "plots/joints/tau"]);
        assert!(matches!(&items[0], Item::Scalars { values, .. } if values.len() == 12 && values[0] == 0.1));
        // The mode is logged when it changes, not on every heartbeat.
        let standing = encoded(Sample::Control(ControlState::fixed(Mode::Standing)));
        assert_eq!(message_items(&standing[0], &mut st).len(), 1);
        assert_eq!(message_items(&standing[0], &mut st).len(), 0);
        let phase = encoded(Sample::Mission(PhaseChange { phase: felis_shared::mission::Phase::Failed, detail: "no rock".into() }));
        assert!(matches!(&message_items(&phase[0], &mut st)[..], [Item::Text { text, level: "WARN", .. }] if text == "phase failed: no rock"));
        // Policy series are named once per policy and kind.
        let obs = encoded(Sample::Observation(PolicyVector::new("pedipulation", &[0.5, 1.5])));
        let first = message_items(&obs[0], &mut st);
        assert!(matches!(&first[..], [Item::SeriesNames { names, .. }, Item::Scalars { path, values }] if names.len() == 2 && path == "plots/policy/pedipulation/observation" && values == &vec![0.5, 1.5]));
        assert_eq!(message_items(&obs[0], &mut st).len(), 1);
        // Garbage is skipped and counted.
        assert!(message_items(&message(Topic::JointStates, b"not json".to_vec()), &mut st).is_empty());
        assert_eq!(st.skipped["/joint_states"], 1);
    }

    #[test]
    fn a_scene_becomes_boxes_spheres_arrows_and_lines_after_a_clear() {
        let mut e = fg::SceneEntity { id: "goal".into(), ..Default::default() };
        e.spheres.push(fg::SpherePrimitive { pose: None, size: Some(fg::Vector3 { x: 0.2, y: 0.2, z: 0.2 }), color: None });
        // An arrow yawed +90°: it points along world +y.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        e.arrows.push(fg::ArrowPrimitive {
            pose: Some(fg::Pose { position: Some(fg::Vector3 { x: 1.0, y: 0.0, z: 0.0 }), orientation: Some(fg::Quaternion { x: 0.0, y: 0.0, z: h, w: h }) }),
            shaft_length: 0.3,
            head_length: 0.1,
            ..Default::default()
        });
        let mut c = fg::SceneEntity { id: "cluster/0".into(), ..Default::default() };
        c.cubes.push(fg::CubePrimitive { pose: None, size: Some(fg::Vector3 { x: 0.2, y: 0.4, z: 0.6 }), color: None });
        let s = fg::SceneUpdate { deletions: vec![fg::SceneEntityDeletion::default()], entities: vec![e, c] };
        let items = scene_items("world/perception/scene", &s);
        let paths: Vec<&str> = items.iter().map(Item::path).collect();
        assert_eq!(paths, ["world/perception/scene", "world/perception/scene/goal/spheres", "world/perception/scene/goal/arrows", "world/perception/scene/cluster/0/boxes"]);
        assert!(matches!(&items[1], Item::Points { radii, .. } if (radii[0] - 0.1).abs() < 1e-6));
        let Item::Arrows { origins, vectors, .. } = &items[2] else { panic!() };
        assert_eq!(origins[0], [1.0, 0.0, 0.0]);
        assert!(vectors[0][0].abs() < 1e-6 && (vectors[0][1] - 0.4).abs() < 1e-6, "{vectors:?}");
        assert!(matches!(&items[3], Item::Boxes { half_sizes, .. } if half_sizes[0] == [0.1, 0.2, 0.3]));
    }

    #[test]
    fn a_real_perception_scene_maps_every_entity() {
        let spec = crate::perception::synthetic::SceneSpec::rock_on_slope(8_000, 2);
        let cloud = crate::perception::synthetic::generate(&spec).points;
        let run = crate::affordance::pipeline::run(&cloud, &crate::affordance::RobotPose::default(), &crate::affordance::PipelineConfig::default()).unwrap();
        let snap = crate::record::samples::PerceptionSnapshot::from_run(&run, "world");
        let items = scene_items("s", &scene(0, &snap));
        for p in ["s/slope/arrows", "s/goal/spheres", "s/goal/arrows", "s/push_heading/arrows", "s/contacts/spheres", "s/spline/lines", "s/spline/spheres"] {
            assert!(items.iter().any(|i| i.path() == p), "{p} missing from {:?}", items.iter().map(Item::path).collect::<Vec<_>>());
        }
        assert!(items.iter().any(|i| i.path().starts_with("s/cluster/") && i.path().ends_with("/boxes")));
    }
}
