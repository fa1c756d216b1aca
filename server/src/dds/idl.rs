//! The Unitree SDK2 message types as they travel over DDS (go2-facts.md §4.2): `unitree_go`'s
//! `LowCmd_`, `LowState_`, `SportModeState_`, `WirelessController_`, `unitree_api`'s `Request_` /
//! `Response_` and `sensor_msgs`' `PointCloud2_`, field for field as the SDK's IDL declares them.
//! All are `@final` structs, so their wire form is plain little-endian CDR (XCDR1), which serde
//! writes through rustdds' CDR adapters: fixed arrays without a length, sequences and strings with
//! one. [`TYPE_NAMES`] are the names CycloneDDS matches topics by.

use serde::{Deserialize, Serialize};
use serde_big_array::BigArray;

/// `unitree_go::msg::dds_::LowCmd_`.
pub const LOW_CMD: &str = "unitree_go::msg::dds_::LowCmd_";
/// `unitree_go::msg::dds_::LowState_`.
pub const LOW_STATE: &str = "unitree_go::msg::dds_::LowState_";
/// `unitree_go::msg::dds_::SportModeState_`.
pub const SPORT_MODE_STATE: &str = "unitree_go::msg::dds_::SportModeState_";
/// `unitree_go::msg::dds_::WirelessController_`.
pub const WIRELESS_CONTROLLER: &str = "unitree_go::msg::dds_::WirelessController_";
/// `unitree_api::msg::dds_::Request_`.
pub const REQUEST: &str = "unitree_api::msg::dds_::Request_";
/// `unitree_api::msg::dds_::Response_`.
pub const RESPONSE: &str = "unitree_api::msg::dds_::Response_";
/// `sensor_msgs::msg::dds_::PointCloud2_`.
pub const POINT_CLOUD2: &str = "sensor_msgs::msg::dds_::PointCloud2_";
/// Every type name above.
pub const TYPE_NAMES: [&str; 7] = [LOW_CMD, LOW_STATE, SPORT_MODE_STATE, WIRELESS_CONTROLLER, REQUEST, RESPONSE, POINT_CLOUD2];

/// Motor slots in `LowCmd_` / `LowState_` (12 used on the Go2).
pub const MOTOR_SLOTS: usize = 20;

/// `unitree_go::msg::dds_::MotorCmd_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MotorCmd {
    pub mode: u8,
    pub q: f32,
    pub dq: f32,
    pub tau: f32,
    pub kp: f32,
    pub kd: f32,
    pub reserve: [u32; 3],
}

/// `unitree_go::msg::dds_::BmsCmd_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BmsCmd {
    pub off: u8,
    pub reserve: [u8; 3],
}

/// `unitree_go::msg::dds_::LowCmd_`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowCmd {
    pub head: [u8; 2],
    pub level_flag: u8,
    pub frame_reserve: u8,
    pub sn: [u32; 2],
    pub version: [u32; 2],
    pub bandwidth: u16,
    pub motor_cmd: [MotorCmd; MOTOR_SLOTS],
    pub bms_cmd: BmsCmd,
    #[serde(with = "BigArray")]
    pub wireless_remote: [u8; 40],
    pub led: [u8; 12],
    pub fan: [u8; 2],
    pub gpio: u8,
    pub reserve: u32,
    pub crc: u32,
}

impl Default for LowCmd {
    fn default() -> Self {
        Self {
            head: [0; 2],
            level_flag: 0,
            frame_reserve: 0,
            sn: [0; 2],
            version: [0; 2],
            bandwidth: 0,
            motor_cmd: [MotorCmd::default(); MOTOR_SLOTS],
            bms_cmd: BmsCmd::default(),
            wireless_remote: [0; 40],
            led: [0; 12],
            fan: [0; 2],
            gpio: 0,
            reserve: 0,
            crc: 0,
        }
    }
}

/// `unitree_go::msg::dds_::IMUState_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ImuState {
    /// Orientation, (w, x, y, z).
    pub quaternion: [f32; 4],
    pub gyroscope: [f32; 3],
    pub accelerometer: [f32; 3],
    pub rpy: [f32; 3],
    pub temperature: u8,
}

/// `unitree_go::msg::dds_::MotorState_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MotorState {
    pub mode: u8,
    pub q: f32,
    pub dq: f32,
    pub ddq: f32,
    pub tau_est: f32,
    pub q_raw: f32,
    pub dq_raw: f32,
    pub ddq_raw: f32,
    pub temperature: u8,
    pub lost: u32,
    pub reserve: [u32; 2],
}

/// `unitree_go::msg::dds_::BmsState_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BmsState {
    pub version_high: u8,
    pub version_low: u8,
    pub status: u8,
    pub soc: u8,
    pub current: i32,
    pub cycle: u16,
    pub bq_ntc: [u8; 2],
    pub mcu_ntc: [u8; 2],
    pub cell_vol: [u16; 15],
}

/// `unitree_go::msg::dds_::LowState_`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowState {
    pub head: [u8; 2],
    pub level_flag: u8,
    pub frame_reserve: u8,
    pub sn: [u32; 2],
    pub version: [u32; 2],
    pub bandwidth: u16,
    pub imu_state: ImuState,
    pub motor_state: [MotorState; MOTOR_SLOTS],
    pub bms_state: BmsState,
    /// Raw foot-force sensor readings (FR, FL, RR, RL).
    pub foot_force: [i16; 4],
    pub foot_force_est: [i16; 4],
    pub tick: u32,
    #[serde(with = "BigArray")]
    pub wireless_remote: [u8; 40],
    pub bit_flag: u8,
    pub adc_reel: f32,
    pub temperature_ntc1: u8,
    pub temperature_ntc2: u8,
    pub power_v: f32,
    pub power_a: f32,
    pub fan_frequency: [u16; 4],
    pub reserve: u32,
    pub crc: u32,
}

impl Default for LowState {
    fn default() -> Self {
        Self {
            head: [0; 2],
            level_flag: 0,
            frame_reserve: 0,
            sn: [0; 2],
            version: [0; 2],
            bandwidth: 0,
            imu_state: ImuState::default(),
            motor_state: [MotorState::default(); MOTOR_SLOTS],
            bms_state: BmsState::default(),
            foot_force: [0; 4],
            foot_force_est: [0; 4],
            tick: 0,
            wireless_remote: [0; 40],
            bit_flag: 0,
            adc_reel: 0.0,
            temperature_ntc1: 0,
            temperature_ntc2: 0,
            power_v: 0.0,
            power_a: 0.0,
            fan_frequency: [0; 4],
            reserve: 0,
            crc: 0,
        }
    }
}

/// `unitree_go::msg::dds_::TimeSpec_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TimeSpec {
    pub sec: i32,
    pub nanosec: u32,
}

/// `unitree_go::msg::dds_::PathPoint_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PathPoint {
    pub t_from_start: f32,
    pub x: f32,
    pub y: f32,
    pub yaw: f32,
    pub vx: f32,
    pub vy: f32,
    pub vyaw: f32,
}

/// `unitree_go::msg::dds_::SportModeState_`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SportModeState {
    pub stamp: TimeSpec,
    pub error_code: u32,
    pub imu_state: ImuState,
    pub mode: u8,
    pub progress: f32,
    pub gait_type: u8,
    pub foot_raise_height: f32,
    pub position: [f32; 3],
    pub body_height: f32,
    pub velocity: [f32; 3],
    pub yaw_speed: f32,
    pub range_obstacle: [f32; 4],
    pub foot_force: [i16; 4],
    pub foot_position_body: [f32; 12],
    pub foot_speed_body: [f32; 12],
    pub path_point: [PathPoint; 10],
}

/// `unitree_go::msg::dds_::WirelessController_`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WirelessController {
    pub lx: f32,
    pub ly: f32,
    pub rx: f32,
    pub ry: f32,
    pub keys: u16,
}

/// `unitree_api::msg::dds_::RequestIdentity_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RequestIdentity {
    pub id: i64,
    pub api_id: i64,
}

/// `unitree_api::msg::dds_::RequestLease_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RequestLease {
    pub id: i64,
}

/// `unitree_api::msg::dds_::RequestPolicy_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RequestPolicy {
    pub priority: i32,
    pub noreply: bool,
}

/// `unitree_api::msg::dds_::RequestHeader_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RequestHeader {
    pub identity: RequestIdentity,
    pub lease: RequestLease,
    pub policy: RequestPolicy,
}

/// `unitree_api::msg::dds_::Request_`: one call of a service API (`api_id`, JSON `parameter`).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Request {
    pub header: RequestHeader,
    pub parameter: String,
    pub binary: Vec<u8>,
}

/// `unitree_api::msg::dds_::ResponseStatus_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ResponseStatus {
    pub code: i32,
}

/// `unitree_api::msg::dds_::ResponseHeader_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ResponseHeader {
    pub identity: RequestIdentity,
    pub status: ResponseStatus,
}

/// `unitree_api::msg::dds_::Response_`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Response {
    pub header: ResponseHeader,
    pub data: String,
    pub binary: Vec<u8>,
}

/// `builtin_interfaces::msg::dds_::Time_`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

/// `std_msgs::msg::dds_::Header_`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// `sensor_msgs::msg::dds_::PointField_`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct PointField {
    pub name: String,
    pub offset: u32,
    /// `PointField` datatype constant (7 = FLOAT32).
    pub datatype: u8,
    pub count: u32,
}

/// `PointField` FLOAT32.
pub const POINT_FIELD_FLOAT32: u8 = 7;

/// `sensor_msgs::msg::dds_::PointCloud2_`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct PointCloud2 {
    pub header: Header,
    pub height: u32,
    pub width: u32,
    pub fields: Vec<PointField>,
    pub is_bigendian: bool,
    pub point_step: u32,
    pub row_step: u32,
    pub data: Vec<u8>,
    pub is_dense: bool,
}
