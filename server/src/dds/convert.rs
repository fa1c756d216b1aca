//! Between the SDK's messages and the pipeline's types (go2-facts.md §1.4, §3.2, §4.2, §4.3):
//! `LowState_` ↔ [`robot::LowState`], [`robot::LowCmd`] ↔ `LowCmd_` (both in SDK motor order, so no
//! joint map), the L1's `PointCloud2_` in its own frame `utlidar_lidar` ↔ base-frame points.
//!
//! A `LowCmd_` is built as the SDK's examples build it: `head = FE EF`, `level_flag = 0xFF`, mode
//! 0x01 on every enabled joint, the 8 unused slots at the stop values (`PosStopF`, `VelStopF`,
//! no gains), and the CRC sealed last.

use nalgebra::{Rotation3, Vector3};

use super::crc;
use super::idl;
use crate::go2::{NUM_FEET, NUM_JOINTS};
use crate::robot;

/// `head` of every `LowCmd_` / `LowState_`.
pub const HEAD: [u8; 2] = [0xFE, 0xEF];
/// `level_flag` of a low-level command.
pub const LEVEL_FLAG_LOW: u8 = 0xFF;
/// Motor mode: servo (PMSM) PD.
pub const MOTOR_MODE_SERVO: u8 = 0x01;
/// `PosStopF`: the position target of a motor that must not hold a position.
pub const POS_STOP_F: f32 = 2.146e9;
/// `VelStopF`.
pub const VEL_STOP_F: f32 = 16000.0;
/// The L1's frame id.
pub const LIDAR_FRAME: &str = "utlidar_lidar";
/// The L1's mount in the base frame (Go2 URDF, go2-facts §3.2), m.
pub const LIDAR_MOUNT_B: [f64; 3] = [0.289, 0.0, -0.047];
/// The L1's pitch about the base's y axis, rad.
pub const LIDAR_PITCH_RAD: f64 = 2.8782;
/// Newtons per foot-force count: the sensor's raw `int16` is read as Newtons (the simulated Go2
/// publishes Newtons; a real robot's scale is calibrated against its weight at stand).
pub const FOOT_FORCE_N_PER_COUNT: f64 = 1.0;

/// Why a received `LowCmd_` / `LowState_` was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// The crc field does not match the message.
    #[error("crc mismatch (carried {carried:#010x}, computed {computed:#010x})")]
    Crc { carried: u32, computed: u32 },
    /// `head` is not FE EF.
    #[error("head {0:02X?} is not FE EF")]
    Head([u8; 2]),
    /// A number the pipeline would use is not finite.
    #[error("non-finite {0}")]
    NonFinite(&'static str),
    /// A low-level command while sport mode runs the robot.
    #[error("sport mode is on: low-level commands are ignored until the motion switcher's ReleaseMode")]
    SportMode,
}

/// The `LowCmd_` for `cmd`, sealed.
pub fn low_cmd_to_idl(cmd: &robot::LowCmd) -> idl::LowCmd {
    let mut out = idl::LowCmd { head: HEAD, level_flag: LEVEL_FLAG_LOW, ..Default::default() };
    for (j, m) in out.motor_cmd.iter_mut().enumerate() {
        if j < NUM_JOINTS && cmd.enabled[j] {
            *m = idl::MotorCmd {
                mode: MOTOR_MODE_SERVO,
                q: cmd.q[j] as f32,
                dq: cmd.dq[j] as f32,
                tau: cmd.tau[j] as f32,
                kp: cmd.kp[j] as f32,
                kd: cmd.kd[j] as f32,
                reserve: [0; 3],
            };
        } else {
            *m = idl::MotorCmd { mode: if j < NUM_JOINTS { 0 } else { MOTOR_MODE_SERVO }, q: POS_STOP_F, dq: VEL_STOP_F, ..Default::default() };
        }
    }
    crc::seal_low_cmd(&mut out);
    out
}

/// The command a received `LowCmd_` asks for, after its CRC and head are checked. A motor not in
/// servo mode is off; a stop value as target means "no position/velocity term".
pub fn low_cmd_from_idl(m: &idl::LowCmd) -> Result<robot::LowCmd, FrameError> {
    check_crc(m.crc, crc::low_cmd_crc(m))?;
    if m.head != HEAD {
        return Err(FrameError::Head(m.head));
    }
    let mut cmd = robot::LowCmd::off();
    for j in 0..NUM_JOINTS {
        let c = &m.motor_cmd[j];
        if c.mode != MOTOR_MODE_SERVO {
            continue;
        }
        let finite = [c.q, c.dq, c.tau, c.kp, c.kd].iter().all(|v| v.is_finite());
        if !finite {
            return Err(FrameError::NonFinite("motor command"));
        }
        cmd.enabled[j] = true;
        let stop_q = c.q >= POS_STOP_F * 0.99;
        let stop_dq = c.dq >= VEL_STOP_F * 0.99;
        cmd.q[j] = if stop_q { 0.0 } else { c.q as f64 };
        cmd.kp[j] = if stop_q { 0.0 } else { c.kp as f64 };
        cmd.dq[j] = if stop_dq { 0.0 } else { c.dq as f64 };
        cmd.kd[j] = c.kd as f64;
        cmd.tau[j] = c.tau as f64;
    }
    Ok(cmd)
}

fn check_crc(carried: u32, computed: u32) -> Result<(), FrameError> {
    if carried == computed {
        Ok(())
    } else {
        Err(FrameError::Crc { carried, computed })
    }
}

/// The `LowState_` a Go2 publishes for `s`, sealed; `tick` is its millisecond counter.
pub fn low_state_to_idl(s: &robot::LowState, tick: u32) -> idl::LowState {
    let mut out = idl::LowState { head: HEAD, tick, ..Default::default() };
    let imu = &mut out.imu_state;
    imu.quaternion = s.imu.quat_wxyz.map(|v| v as f32);
    imu.gyroscope = s.imu.gyro_b.map(|v| v as f32);
    imu.accelerometer = s.imu.acc_b.map(|v| v as f32);
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(s.imu.quat_wxyz[0], s.imu.quat_wxyz[1], s.imu.quat_wxyz[2], s.imu.quat_wxyz[3]));
    let (r, p, y) = q.euler_angles();
    imu.rpy = [r as f32, p as f32, y as f32];
    for j in 0..NUM_JOINTS {
        let m = &mut out.motor_state[j];
        m.mode = MOTOR_MODE_SERVO;
        m.q = s.q[j] as f32;
        m.dq = s.dq[j] as f32;
        m.tau_est = s.tau_est[j] as f32;
        m.q_raw = m.q;
        m.dq_raw = m.dq;
    }
    for f in 0..NUM_FEET {
        let counts = (s.foot_force[f] / FOOT_FORCE_N_PER_COUNT).round().clamp(i16::MIN as f64, i16::MAX as f64);
        out.foot_force[f] = counts as i16;
        out.foot_force_est[f] = counts as i16;
    }
    crc::seal_low_state(&mut out);
    out
}

/// The sensor frame of a received `LowState_` (its CRC checked), stamped `time_s` by the receiver.
pub fn low_state_from_idl(m: &idl::LowState, time_s: f64) -> Result<robot::LowState, FrameError> {
    check_crc(m.crc, crc::low_state_crc(m))?;
    let imu = &m.imu_state;
    let all = imu.quaternion.iter().chain(&imu.gyroscope).chain(&imu.accelerometer).chain(m.motor_state[..NUM_JOINTS].iter().flat_map(|s| [&s.q, &s.dq, &s.tau_est]));
    if !all.into_iter().all(|v| v.is_finite()) {
        return Err(FrameError::NonFinite("sensor reading"));
    }
    let norm = imu.quaternion.iter().map(|v| (*v as f64).powi(2)).sum::<f64>().sqrt();
    if !(0.5..1.5).contains(&norm) {
        return Err(FrameError::NonFinite("IMU quaternion (not a unit quaternion)"));
    }
    Ok(robot::LowState {
        time_s,
        imu: robot::Imu {
            quat_wxyz: imu.quaternion.map(|v| v as f64 / norm),
            gyro_b: imu.gyroscope.map(|v| v as f64),
            acc_b: imu.accelerometer.map(|v| v as f64),
        },
        q: std::array::from_fn(|j| m.motor_state[j].q as f64),
        dq: std::array::from_fn(|j| m.motor_state[j].dq as f64),
        tau_est: std::array::from_fn(|j| m.motor_state[j].tau_est as f64),
        foot_force: std::array::from_fn(|f| m.foot_force[f] as f64 * FOOT_FORCE_N_PER_COUNT),
    })
}

fn lidar_rotation() -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), LIDAR_PITCH_RAD)
}

/// Base-frame points as the L1 publishes them: in `utlidar_lidar`, fields x, y, z, intensity
/// (FLOAT32, little-endian, 16 bytes a point), one row.
pub fn cloud_to_idl(points_b: &[[f32; 3]], time_s: f64) -> idl::PointCloud2 {
    let r_inv = lidar_rotation().inverse();
    let t = Vector3::from(LIDAR_MOUNT_B);
    let mut data = Vec::with_capacity(points_b.len() * 16);
    for p in points_b {
        let p_l = r_inv * (Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64) - t);
        for v in [p_l.x as f32, p_l.y as f32, p_l.z as f32, 1.0f32] {
            data.extend_from_slice(&v.to_le_bytes());
        }
    }
    let field = |name: &str, offset| idl::PointField { name: name.into(), offset, datatype: idl::POINT_FIELD_FLOAT32, count: 1 };
    let n = points_b.len() as u32;
    idl::PointCloud2 {
        header: idl::Header { stamp: idl::Time { sec: time_s.floor() as i32, nanosec: (time_s.fract() * 1e9) as u32 }, frame_id: LIDAR_FRAME.into() },
        height: 1,
        width: n,
        fields: vec![field("x", 0), field("y", 4), field("z", 8), field("intensity", 12)],
        is_bigendian: false,
        point_step: 16,
        row_step: 16 * n,
        data,
        is_dense: true,
    }
}

/// Why a cloud was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CloudError {
    /// The cloud's layout does not describe its data.
    #[error("malformed PointCloud2: {0}")]
    Malformed(String),
}

/// The points of a `PointCloud2_` in the base frame (transformed from `utlidar_lidar`; a cloud
/// already in `base` is taken as is). Non-finite points are dropped.
pub fn cloud_from_idl(c: &idl::PointCloud2) -> Result<Vec<[f32; 3]>, CloudError> {
    let offset = |name: &str| -> Result<usize, CloudError> {
        let f = c.fields.iter().find(|f| f.name == name).ok_or_else(|| CloudError::Malformed(format!("no field {name}")))?;
        if f.datatype != idl::POINT_FIELD_FLOAT32 {
            return Err(CloudError::Malformed(format!("field {name} has datatype {} (FLOAT32 = 7 expected)", f.datatype)));
        }
        Ok(f.offset as usize)
    };
    let (ox, oy, oz) = (offset("x")?, offset("y")?, offset("z")?);
    let step = c.point_step as usize;
    if c.is_bigendian {
        return Err(CloudError::Malformed("big-endian clouds are not read".into()));
    }
    if step < 12 || ox.max(oy).max(oz) + 4 > step {
        return Err(CloudError::Malformed(format!("point_step {step} does not hold x, y, z")));
    }
    let n = c.width as usize * c.height.max(1) as usize;
    if c.data.len() < n * step {
        return Err(CloudError::Malformed(format!("{} bytes of data for {n} points of {step} bytes", c.data.len())));
    }
    let (r, t) = if c.header.frame_id == LIDAR_FRAME { (lidar_rotation(), Vector3::from(LIDAR_MOUNT_B)) } else { (Rotation3::identity(), Vector3::zeros()) };
    let read = |at: usize| f32::from_le_bytes([c.data[at], c.data[at + 1], c.data[at + 2], c.data[at + 3]]);
    Ok((0..n)
        .filter_map(|i| {
            let b = i * step;
            let p = Vector3::new(read(b + ox) as f64, read(b + oy) as f64, read(b + oz) as f64);
            if !p.iter().all(|v| v.is_finite()) {
                return None;
            }
            let q = r * p + t;
            Some([q.x as f32, q.y as f32, q.z as f32])
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_cmd() -> robot::LowCmd {
        let mut cmd = robot::LowCmd::pd(crate::go2::STAND_POS, crate::go2::GAINS_STAND);
        cmd.enabled[11] = false;
        cmd
    }

    #[test]
    fn a_command_round_trips_and_is_sealed_as_the_sdk_seals_it() {
        let m = low_cmd_to_idl(&sample_cmd());
        assert_eq!(m.head, [0xFE, 0xEF]);
        assert_eq!(m.level_flag, 0xFF);
        assert_eq!(m.motor_cmd[0].mode, 0x01);
        assert_eq!(m.motor_cmd[0].kp, 50.0);
        assert_eq!(m.motor_cmd[11].mode, 0x00);
        for slot in &m.motor_cmd[12..] {
            assert_eq!((slot.q, slot.dq, slot.kp, slot.kd), (POS_STOP_F, VEL_STOP_F, 0.0, 0.0));
        }
        assert_eq!(m.crc, crc::low_cmd_crc(&m));
        let back = low_cmd_from_idl(&m).unwrap();
        assert!(back.enabled[..11].iter().all(|e| *e) && !back.enabled[11]);
        assert!((back.q[2] - crate::go2::STAND_POS[2]).abs() < 1e-6);
    }

    #[test]
    fn a_command_with_a_wrong_crc_or_head_is_refused() {
        let mut m = low_cmd_to_idl(&sample_cmd());
        m.motor_cmd[3].kp = 200.0;
        assert!(matches!(low_cmd_from_idl(&m), Err(FrameError::Crc { .. })));
        let mut m = low_cmd_to_idl(&sample_cmd());
        m.head = [0, 0];
        crc::seal_low_cmd(&mut m);
        assert_eq!(low_cmd_from_idl(&m), Err(FrameError::Head([0, 0])));
    }

    #[test]
    fn a_state_round_trips_and_a_corrupt_one_is_refused() {
        let s = robot::LowState {
            time_s: 0.0,
            imu: robot::Imu { quat_wxyz: [1.0, 0.0, 0.0, 0.0], gyro_b: [0.1, -0.2, 0.3], acc_b: [0.0, 0.0, 9.81] },
            q: crate::go2::STAND_POS,
            dq: [0.5; NUM_JOINTS],
            tau_est: [1.5; NUM_JOINTS],
            foot_force: [40.2, 41.0, 39.6, 0.0],
        };
        let m = low_state_to_idl(&s, 17);
        let back = low_state_from_idl(&m, 2.0).unwrap();
        assert_eq!(back.time_s, 2.0);
        assert_eq!(back.foot_force, [40.0, 41.0, 40.0, 0.0]);
        assert!((back.q[1] - s.q[1]).abs() < 1e-6 && (back.imu.gyro_b[2] - 0.3).abs() < 1e-6);
        let mut bad = m.clone();
        bad.motor_state[4].q = 9.0;
        assert!(matches!(low_state_from_idl(&bad, 0.0), Err(FrameError::Crc { .. })));
        let mut nan = m;
        nan.imu_state.accelerometer[0] = f32::NAN;
        crc::seal_low_state(&mut nan);
        assert_eq!(low_state_from_idl(&nan, 0.0), Err(FrameError::NonFinite("sensor reading")));
    }

    #[test]
    fn a_cloud_round_trips_through_the_lidar_frame() {
        let pts = vec![[1.0f32, 0.2, -0.3], [0.5, -0.5, 0.0]];
        let c = cloud_to_idl(&pts, 1.25);
        assert_eq!(c.header.frame_id, "utlidar_lidar");
        assert_eq!((c.width, c.point_step, c.data.len()), (2, 16, 32));
        let back = cloud_from_idl(&c).unwrap();
        for (a, b) in pts.iter().zip(&back) {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-5, "{a:?} vs {b:?}");
            }
        }
        // The mount itself is the lidar frame's origin.
        let origin = cloud_to_idl(&[[0.289, 0.0, -0.047]], 0.0);
        assert!(origin.data[..12].chunks(4).all(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]).abs() < 1e-6));
    }

    #[test]
    fn a_malformed_cloud_is_refused_not_read_out_of_bounds() {
        let mut c = cloud_to_idl(&[[1.0, 0.0, 0.0]; 4], 0.0);
        c.width = 5;
        assert!(cloud_from_idl(&c).is_err());
        let mut c = cloud_to_idl(&[[1.0, 0.0, 0.0]], 0.0);
        c.fields.retain(|f| f.name != "z");
        assert!(cloud_from_idl(&c).is_err());
        let mut c = cloud_to_idl(&[[1.0, 0.0, 0.0]], 0.0);
        c.point_step = 8;
        assert!(cloud_from_idl(&c).is_err());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

        /// Any cloud a peer can send is read or refused, never read out of bounds.
        #[test]
        fn any_cloud_is_read_or_refused(
            width in 0u32..64, height in 0u32..4, step in 0u32..40,
            offsets in proptest::collection::vec((0u32..48, 0u8..10), 0..5),
            data in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..2048),
            lidar_frame in proptest::prelude::any::<bool>(),
        ) {
            let names = ["x", "y", "z", "intensity", "x"];
            let fields = offsets.iter().enumerate().map(|(i, (o, t))| idl::PointField { name: names[i].into(), offset: *o, datatype: *t, count: 1 }).collect();
            let c = idl::PointCloud2 {
                header: idl::Header { stamp: idl::Time::default(), frame_id: if lidar_frame { LIDAR_FRAME.into() } else { "base".into() } },
                height, width, fields, is_bigendian: false, point_step: step, row_step: step * width, data, is_dense: true,
            };
            if let Ok(points) = cloud_from_idl(&c) {
                proptest::prop_assert!(points.len() <= (width as usize) * (height.max(1) as usize));
                proptest::prop_assert!(points.iter().all(|p| p.iter().all(|v| v.is_finite())));
            }
        }

        /// Any `LowState_` is refused or gives finite readings and a unit quaternion.
        #[test]
        fn any_low_state_is_refused_or_finite(
            floats in proptest::collection::vec(proptest::prelude::any::<f32>(), 13 + 12 * 3),
            forces in proptest::prelude::any::<[i16; 4]>(), seal in proptest::prelude::any::<bool>(),
        ) {
            let mut m = idl::LowState::default();
            m.imu_state.quaternion.copy_from_slice(&floats[0..4]);
            m.imu_state.gyroscope.copy_from_slice(&floats[4..7]);
            m.imu_state.accelerometer.copy_from_slice(&floats[7..10]);
            for j in 0..NUM_JOINTS {
                m.motor_state[j].q = floats[13 + 3 * j];
                m.motor_state[j].dq = floats[14 + 3 * j];
                m.motor_state[j].tau_est = floats[15 + 3 * j];
            }
            m.foot_force = forces;
            if seal {
                crc::seal_low_state(&mut m);
            }
            if let Ok(s) = low_state_from_idl(&m, 0.0) {
                let q = s.imu.quat_wxyz;
                proptest::prop_assert!(((q.iter().map(|v| v * v).sum::<f64>()).sqrt() - 1.0).abs() < 1e-9);
                proptest::prop_assert!(s.q.iter().chain(&s.dq).chain(&s.tau_est).chain(&s.imu.acc_b).chain(&s.imu.gyro_b).all(|v| v.is_finite()));
            }
        }
    }
}
