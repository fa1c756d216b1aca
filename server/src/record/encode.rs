//! Samples → message bytes, on the writer thread: Foxglove's well-known messages as protobuf
//! (`foxglove::messages`, prost), our own as JSON; and the 3D scene of a perception run (paper
//! III-C, V): cluster boxes, the local slope (uphill arrow on the ground under the target), the
//! base-pose goal (sphere + heading arrow), the push heading, the contact points of every
//! strategy, the push spline and its waypoints.

use felis_shared::mission::Strategy;
use foxglove::messages as fg;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use prost::Message as _;

use super::samples::{Cloud, Frames, PerceptionSnapshot, Sample, WorldPose};
use super::topics::Topic;
use crate::go2::FOOT_NAMES;

/// Foxglove timestamp of a log time in ns.
pub fn timestamp(t_ns: u64) -> fg::Timestamp {
    let sec = u32::try_from(t_ns / 1_000_000_000).unwrap_or(u32::MAX);
    fg::Timestamp::new_checked(sec, (t_ns % 1_000_000_000) as u32).unwrap_or(fg::Timestamp::MAX)
}

fn v3(p: [f64; 3]) -> fg::Vector3 {
    fg::Vector3 { x: p[0], y: p[1], z: p[2] }
}

fn quat(q_wxyz: [f64; 4]) -> fg::Quaternion {
    fg::Quaternion { x: q_wxyz[1], y: q_wxyz[2], z: q_wxyz[3], w: q_wxyz[0] }
}

fn uq(q: &UnitQuaternion<f64>) -> fg::Quaternion {
    fg::Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

fn pose(p: [f64; 3], q: fg::Quaternion) -> Option<fg::Pose> {
    Some(fg::Pose { position: Some(v3(p)), orientation: Some(q) })
}

fn identity() -> fg::Quaternion {
    fg::Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }
}

fn yaw_quat(yaw: f64) -> fg::Quaternion {
    uq(&UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw))
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<fg::Color> {
    Some(fg::Color { r, g, b, a })
}

fn json<T: serde::Serialize>(v: &T) -> Vec<u8> {
    // Our samples are plain structs with string keys: serialisation cannot fail.
    serde_json::to_vec(v).unwrap_or_else(|e| format!("{{\"encode_error\":\"{e}\"}}").into_bytes())
}

/// Encodes `sample` at `t_ns`, appending one (topic, bytes) per message.
pub fn encode(t_ns: u64, sample: &Sample, out: &mut Vec<(Topic, Vec<u8>)>) {
    match sample {
        Sample::Joints(j) => out.push((Topic::JointStates, json(j))),
        Sample::Feet(f) => out.push((Topic::FootForces, json(f))),
        Sample::Twist(t) => out.push((Topic::BaseTwist, json(t))),
        Sample::Estimate(e) => out.push((Topic::EstimateState, json(e))),
        Sample::Control(c) => out.push((Topic::ControlState, json(c))),
        Sample::Mission(m) => out.push((Topic::MissionPhase, json(m))),
        Sample::Observation(o) => out.push((Topic::PolicyObservation, json(o))),
        Sample::Action(a) => out.push((Topic::PolicyAction, json(a))),
        Sample::Metrics(m) => out.push((Topic::TrialMetrics, json(m))),
        Sample::Odometry(_, p) => out.push((sample.topics()[0], pose_in_frame(t_ns, p).encode_to_vec())),
        Sample::Frames(f) => out.push((Topic::Tf, frame_transforms(t_ns, f).encode_to_vec())),
        Sample::Lidar(c) => out.push((Topic::LidarPoints, lidar_cloud(t_ns, c).encode_to_vec())),
        Sample::Perception(p) => {
            out.push((Topic::PerceptionPoints, perception_cloud(t_ns, p).encode_to_vec()));
            out.push((Topic::PerceptionScene, scene(t_ns, p).encode_to_vec()));
            if let Some(o) = &p.object {
                out.push((Topic::AffordanceObject, json(o)));
            }
            if let Some(b) = &p.base_pose {
                out.push((Topic::AffordanceBasePose, json(b)));
            }
            if let Some(f) = &p.foot {
                out.push((Topic::AffordanceFootPoses, json(f)));
            }
        }
    }
}

/// `foxglove.PoseInFrame` of a base pose.
pub fn pose_in_frame(t_ns: u64, p: &WorldPose) -> fg::PoseInFrame {
    fg::PoseInFrame { timestamp: Some(timestamp(t_ns)), frame_id: "world".into(), pose: pose(p.p_w, quat(p.q_wxyz)) }
}

/// `foxglove.FrameTransforms`: world → base, base → each foot (translation only), world → rock.
pub fn frame_transforms(t_ns: u64, f: &Frames) -> fg::FrameTransforms {
    let ts = Some(timestamp(t_ns));
    let tf = |parent: &str, child: &str, p: [f64; 3], q: fg::Quaternion| fg::FrameTransform {
        timestamp: ts,
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(v3(p)),
        rotation: Some(q),
    };
    let [w, x, y, z] = f.base.q_wxyz;
    let q_base = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    let p_base = Vector3::from(f.base.p_w);
    let mut transforms = vec![tf("world", "base", f.base.p_w, quat(f.base.q_wxyz))];
    for (name, p_w) in FOOT_NAMES.iter().zip(f.feet_w.iter()) {
        let p_b = q_base.inverse_transform_vector(&(Vector3::from(*p_w) - p_base));
        transforms.push(tf("base", name, [p_b.x, p_b.y, p_b.z], identity()));
    }
    if let Some(r) = &f.rock {
        transforms.push(tf("world", "rock", r.p_w, quat(r.q_wxyz)));
    }
    fg::FrameTransforms { transforms }
}

fn field(name: &str, offset: u32, ty: fg::packed_element_field::NumericType) -> fg::PackedElementField {
    fg::PackedElementField { name: name.into(), offset, r#type: ty as i32 }
}

/// `foxglove.PointCloud` of a LiDAR cloud: x, y, z float32 and `hit` uint8, 13 bytes a point.
pub fn lidar_cloud(t_ns: u64, c: &Cloud) -> fg::PointCloud {
    use fg::packed_element_field::NumericType::{Float32, Uint8};
    const STRIDE: usize = 13;
    let mut data = Vec::with_capacity(c.points.len() * STRIDE);
    for (i, p) in c.points.iter().enumerate() {
        for v in p {
            data.extend_from_slice(&v.to_le_bytes());
        }
        data.push(c.hits.get(i).copied().unwrap_or(2));
    }
    fg::PointCloud {
        timestamp: Some(timestamp(t_ns)),
        frame_id: c.frame.clone(),
        pose: pose([0.0; 3], identity()),
        point_stride: STRIDE as u32,
        fields: vec![field("x", 0, Float32), field("y", 4, Float32), field("z", 8, Float32), field("hit", 12, Uint8)],
        data: data.into(),
    }
}

/// `foxglove.PointCloud` of perception's cleaned cloud: x, y, z float32, `cluster` int32, `label`
/// uint8 (0 ground, 1 unclustered object, 2 target, 3 other cluster), 20 bytes a point.
pub fn perception_cloud(t_ns: u64, s: &PerceptionSnapshot) -> fg::PointCloud {
    use fg::packed_element_field::NumericType::{Float32, Int32, Uint8};
    const STRIDE: usize = 20;
    let mut data = Vec::with_capacity(s.points.len() * STRIDE);
    for (i, p) in s.points.iter().enumerate() {
        for v in p {
            data.extend_from_slice(&v.to_le_bytes());
        }
        data.extend_from_slice(&s.cluster_of.get(i).copied().unwrap_or(-1).to_le_bytes());
        data.push(s.labels.get(i).copied().unwrap_or(1));
        data.extend_from_slice(&[0, 0, 0]);
    }
    fg::PointCloud {
        timestamp: Some(timestamp(t_ns)),
        frame_id: s.frame.clone(),
        pose: pose([0.0; 3], identity()),
        point_stride: STRIDE as u32,
        fields: vec![
            field("x", 0, Float32),
            field("y", 4, Float32),
            field("z", 8, Float32),
            field("cluster", 12, Int32),
            field("label", 16, Uint8),
        ],
        data: data.into(),
    }
}

fn box_orientation(axes: &[[f64; 3]; 3]) -> fg::Quaternion {
    let mut m = Matrix3::from_fn(|r, c| axes[c][r]);
    if m.determinant() < 0.0 {
        m.column_mut(2).neg_mut();
    }
    if !m.iter().all(|v| v.is_finite()) || m.determinant().abs() < 1e-9 {
        return identity();
    }
    uq(&UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m)))
}

fn sphere(p: [f64; 3], d: f64, c: Option<fg::Color>) -> fg::SpherePrimitive {
    fg::SpherePrimitive { pose: pose(p, identity()), size: Some(v3([d, d, d])), color: c }
}

fn text(p: [f64; 3], s: &str) -> fg::TextPrimitive {
    fg::TextPrimitive {
        pose: pose([p[0], p[1], p[2] + 0.12], identity()),
        billboard: true,
        font_size: 14.0,
        scale_invariant: true,
        color: color(1.0, 1.0, 1.0, 1.0),
        text: s.into(),
    }
}

fn arrow(p: [f64; 3], yaw: f64, length: f64, c: Option<fg::Color>) -> fg::ArrowPrimitive {
    fg::ArrowPrimitive {
        pose: pose(p, yaw_quat(yaw)),
        shaft_length: length * 0.75,
        shaft_diameter: 0.03,
        head_length: length * 0.25,
        head_diameter: 0.08,
        color: c,
    }
}

/// The slope arrow's direction: uphill along the ground plane (the ascent direction in xy, rising
/// by the slope), world frame, unit.
pub fn uphill_dir(ascent_dir_xy: [f64; 2], slope_deg: f64) -> [f64; 3] {
    let s = slope_deg.to_radians();
    [ascent_dir_xy[0] * s.cos(), ascent_dir_xy[1] * s.cos(), s.sin()]
}

/// An arrow from `p` along `dir` (any length; +x when zero).
fn arrow_along(p: [f64; 3], dir: [f64; 3], length: f64, c: Option<fg::Color>) -> fg::ArrowPrimitive {
    let q = UnitQuaternion::rotation_between(&Vector3::x(), &Vector3::from(dir)).unwrap_or_else(UnitQuaternion::identity);
    fg::ArrowPrimitive { pose: pose(p, uq(&q)), ..arrow(p, 0.0, length, c) }
}

fn strategy_color(s: Strategy) -> Option<fg::Color> {
    match s {
        Strategy::ClosestToBase => color(0.2, 0.4, 1.0, 1.0),
        Strategy::ClosestToFoot => color(1.0, 0.2, 1.0, 1.0),
        Strategy::Centre => color(1.0, 1.0, 0.2, 1.0),
    }
}

/// `foxglove.SceneUpdate` of a perception run: deletes the previous scene, then one entity per
/// cluster box and one each for the slope, the goal, the push heading, the contacts and the spline.
pub fn scene(t_ns: u64, s: &PerceptionSnapshot) -> fg::SceneUpdate {
    let ts = Some(timestamp(t_ns));
    let entity = |id: String| fg::SceneEntity { timestamp: ts, frame_id: s.frame.clone(), id, ..Default::default() };
    let mut entities = Vec::new();
    for (i, c) in s.clusters.iter().enumerate() {
        let mut e = entity(format!("cluster/{i}"));
        let size = c.half_extents_m.map(|h| (2.0 * h).max(0.01));
        let col = if c.target { color(1.0, 0.5, 0.0, 0.45) } else { color(0.6, 0.6, 0.6, 0.3) };
        e.cubes.push(fg::CubePrimitive { pose: pose(c.centre_w, box_orientation(&c.axes_w)), size: Some(v3(size)), color: col });
        e.texts.push(text([c.centre_w[0], c.centre_w[1], c.centre_w[2] + size[2] / 2.0], &format!("{}{} ({} pts)", if c.target { "target " } else { "" }, i, c.points)));
        e.metadata.push(fg::KeyValuePair { key: "points".into(), value: c.points.to_string() });
        entities.push(e);
    }
    if let Some(o) = &s.object
        && let (Some(origin), Some(slope_deg)) = (o.ground_origin_w, o.local_slope_deg)
    {
        let mut e = entity("slope".into());
        match o.ascent_dir_xy {
            Some(d) => {
                e.arrows.push(arrow_along(origin, uphill_dir(d, slope_deg), 0.5, color(1.0, 0.85, 0.1, 1.0)));
                e.texts.push(text(origin, &format!("slope {slope_deg:.1}° uphill")));
            }
            None => e.texts.push(text(origin, &format!("level ground ({slope_deg:.1}°)"))),
        }
        entities.push(e);
    }
    if let Some(b) = &s.base_pose {
        let mut e = entity("goal".into());
        e.spheres.push(sphere(b.p_goal_w, 0.12, color(0.1, 0.9, 0.2, 0.9)));
        e.arrows.push(arrow(b.p_goal_w, b.yaw_goal_w, 0.5, color(0.1, 0.9, 0.2, 1.0)));
        e.texts.push(text(b.p_goal_w, "base-pose goal"));
        entities.push(e);
        if let Some(o) = &s.object {
            let mut e = entity("push_heading".into());
            e.arrows.push(arrow(o.centroid_w, b.push_heading_w, 0.6, color(1.0, 0.15, 0.1, 1.0)));
            entities.push(e);
        }
    }
    if let Some(f) = &s.foot {
        let mut e = entity("contacts".into());
        for c in &f.contacts {
            let d = if c.strategy == f.strategy { 0.08 } else { 0.05 };
            e.spheres.push(sphere(c.p_w, d, strategy_color(c.strategy)));
            e.texts.push(text(c.p_w, c.strategy.name()));
        }
        entities.push(e);
        let mut e = entity("spline".into());
        e.lines.push(fg::LinePrimitive {
            r#type: fg::line_primitive::Type::LineStrip as i32,
            pose: pose([0.0; 3], identity()),
            thickness: 3.0,
            scale_invariant: true,
            points: f.spline_w.iter().map(|p| fg::Point3 { x: p[0], y: p[1], z: p[2] }).collect(),
            color: color(0.0, 0.9, 0.9, 1.0),
            ..Default::default()
        });
        for (k, w) in f.waypoints_w.iter().enumerate() {
            e.spheres.push(sphere(*w, 0.04, color(1.0, 1.0, 1.0, 1.0)));
            e.texts.push(text(*w, &format!("WP{k}")));
        }
        entities.push(e);
    }
    fg::SceneUpdate {
        deletions: vec![fg::SceneEntityDeletion { timestamp: ts, r#type: fg::scene_entity_deletion::Type::All as i32, id: String::new() }],
        entities,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_split_seconds() {
        let ts = timestamp(3_250_000_000);
        assert_eq!((ts.sec(), ts.nsec()), (3, 250_000_000));
    }

    #[test]
    fn lidar_cloud_packs_13_bytes_a_point() {
        let c = Cloud { frame: "world".into(), points: vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], hits: vec![0, 1] };
        let m = lidar_cloud(5, &c);
        assert_eq!(m.data.len(), 26);
        assert_eq!(m.data[12], 0);
        assert_eq!(m.data[25], 1);
        assert_eq!(f32::from_le_bytes(m.data[13..17].try_into().unwrap()), 4.0);
        let back = fg::PointCloud::decode(m.encode_to_vec().as_slice()).unwrap();
        assert_eq!(back, m);
    }

    #[test]
    fn the_slope_arrow_points_uphill_along_the_ground() {
        let d = uphill_dir([0.0, 1.0], 30.0);
        assert!(d[0].abs() < 1e-12 && (d[1] - 0.75f64.sqrt()).abs() < 1e-12 && (d[2] - 0.5).abs() < 1e-12, "{d:?}");
        let a = arrow_along([0.0; 3], d, 0.5, None);
        let q = a.pose.unwrap().orientation.unwrap();
        let x = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)) * Vector3::x();
        assert!((x - Vector3::from(d)).norm() < 1e-9, "the arrow's +x is the uphill direction: {x:?}");
    }

    #[test]
    fn feet_are_published_in_the_base_frame() {
        let f = Frames {
            base: WorldPose { p_w: [1.0, 0.0, 0.3], q_wxyz: [std::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2] },
            feet_w: [[1.0, 0.2, 0.0]; 4],
            rock: None,
        };
        let m = frame_transforms(0, &f);
        assert_eq!(m.transforms.len(), 5);
        let t = m.transforms[1].translation.unwrap();
        // Base yawed +90°: a point 0.2 m along world +y is 0.2 m ahead (+x) of the base.
        assert!((t.x - 0.2).abs() < 1e-12 && t.y.abs() < 1e-12 && (t.z + 0.3).abs() < 1e-12, "{t:?}");
    }
}
