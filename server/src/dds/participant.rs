//! One DDS participant on one network interface, and the Unitree topics on it (go2-facts.md §4.1).
//!
//! rustdds rather than dust_dds: both are pure Rust and speak DDSI-RTPS to CycloneDDS, but dust_dds
//! 0.16 sends every multicast datagram out of every interface whatever its configuration names,
//! while rustdds restricts multicast joins, multicast sends and the advertised unicast locators to
//! the addresses it is given (`with_only_networks`). The interface rule (nothing leaves `lo` unless
//! `--iface` names another) needs exactly that. On `lo`, which carries no multicast flag, peers on
//! the same host find each other by unicast SPDP to the well-known localhost ports (rustdds'
//! same-host discovery; a CycloneDDS peer on `lo` lists `127.0.0.1` as a peer, see
//! `docs/real-robot.md`).
//!
//! QoS as the SDK uses CycloneDDS' defaults: writers reliable, readers best effort (which matches
//! every writer), volatile, keep last 1 (a controller wants the newest sample, not a queue).

use std::net::IpAddr;

use rustdds::policy::{Durability, History, Reliability};
use rustdds::{DomainParticipant, DomainParticipantBuilder, QosPolicies, QosPolicyBuilder, Topic, TopicKind};
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::DdsError;

/// `rt/lowstate`.
pub const TOPIC_LOW_STATE: &str = "rt/lowstate";
/// `rt/lowcmd`.
pub const TOPIC_LOW_CMD: &str = "rt/lowcmd";
/// `rt/sportmodestate`.
pub const TOPIC_SPORT_MODE_STATE: &str = "rt/sportmodestate";
/// `rt/wirelesscontroller`.
pub const TOPIC_WIRELESS_CONTROLLER: &str = "rt/wirelesscontroller";
/// `rt/utlidar/cloud`.
pub const TOPIC_LIDAR_CLOUD: &str = "rt/utlidar/cloud";
/// `rt/api/sport/request` / `.../response`.
pub const TOPIC_SPORT_REQUEST: &str = "rt/api/sport/request";
/// The sport service's replies.
pub const TOPIC_SPORT_RESPONSE: &str = "rt/api/sport/response";
/// `rt/api/motion_switcher/request`.
pub const TOPIC_MOTION_SWITCHER_REQUEST: &str = "rt/api/motion_switcher/request";
/// The motion switcher's replies.
pub const TOPIC_MOTION_SWITCHER_RESPONSE: &str = "rt/api/motion_switcher/response";
/// Simulator truth (rock pose, contact forces): only metrics read it; a real robot has no such topic.
pub const TOPIC_TRUTH: &str = "felis/truth";

/// The interface every command uses unless `--iface` names another.
pub const DEFAULT_IFACE: &str = "lo";

/// Where a participant lives.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DdsConfig {
    /// DDS domain (the robot's is 0; unitree_mujoco's 1).
    pub domain: u16,
    /// Network interface name.
    pub iface: String,
}

impl Default for DdsConfig {
    fn default() -> Self {
        Self { domain: 0, iface: DEFAULT_IFACE.to_string() }
    }
}

/// The IPv4 addresses of interface `name`.
pub fn iface_addresses(name: &str) -> Result<Vec<IpAddr>, DdsError> {
    let ifaces = netdev::get_interfaces();
    let iface = ifaces.iter().find(|i| i.name == name).ok_or_else(|| {
        let known: Vec<&str> = ifaces.iter().map(|i| i.name.as_str()).collect();
        DdsError::Interface(format!("no interface named {name:?} (this machine has: {})", known.join(", ")))
    })?;
    let addrs: Vec<IpAddr> = iface.ipv4.iter().map(|n| IpAddr::V4(n.addr())).collect();
    if addrs.is_empty() {
        return Err(DdsError::Interface(format!("interface {name:?} has no IPv4 address")));
    }
    Ok(addrs)
}

/// A participant pinned to `cfg.iface`.
pub fn participant(cfg: &DdsConfig) -> Result<DomainParticipant, DdsError> {
    let addrs = iface_addresses(&cfg.iface)?;
    DomainParticipantBuilder::new(cfg.domain)
        .with_only_networks(addrs)
        .build()
        .map_err(|e| DdsError::Participant(format!("domain {} on {}: {e:?}", cfg.domain, cfg.iface)))
}

/// Writer QoS: reliable, keep last 1.
pub fn writer_qos() -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(Reliability::Reliable { max_blocking_time: rustdds::Duration::from_millis(10) })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 1 })
        .build()
}

/// Reader QoS: best effort, keep last `depth`.
pub fn reader_qos(depth: i32) -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
        .build()
}

/// A no-key topic `name` of DDS type `type_name`.
pub fn topic(dp: &DomainParticipant, name: &str, type_name: &str) -> Result<Topic, DdsError> {
    dp.create_topic(name.to_string(), type_name.to_string(), &writer_qos(), TopicKind::NoKey)
        .map_err(|e| DdsError::Participant(format!("topic {name}: {e:?}")))
}

/// A writer of `T` on topic `name`.
pub type Writer<T> = rustdds::no_key::DataWriter<T, rustdds::CDRSerializerAdapter<T>>;
/// A reader of `T` on topic `name`.
pub type Reader<T> = rustdds::no_key::DataReader<T, rustdds::CDRDeserializerAdapter<T>>;

/// A CDR writer of `T` on `name`.
pub fn writer<T: Serialize>(dp: &DomainParticipant, name: &str, type_name: &str) -> Result<Writer<T>, DdsError> {
    let t = topic(dp, name, type_name)?;
    let publisher = dp.create_publisher(&writer_qos()).map_err(|e| DdsError::Participant(format!("publisher: {e:?}")))?;
    publisher.create_datawriter_no_key_cdr::<T>(&t, None).map_err(|e| DdsError::Participant(format!("writer {name}: {e:?}")))
}

/// A CDR reader of `T` on `name`, keeping the newest `depth` samples.
pub fn reader<T: DeserializeOwned + 'static>(dp: &DomainParticipant, name: &str, type_name: &str, depth: i32) -> Result<Reader<T>, DdsError> {
    let t = topic(dp, name, type_name)?;
    let subscriber = dp.create_subscriber(&reader_qos(depth)).map_err(|e| DdsError::Participant(format!("subscriber: {e:?}")))?;
    subscriber
        .create_datareader_no_key_cdr::<T>(&t, Some(reader_qos(depth)))
        .map_err(|e| DdsError::Participant(format!("reader {name}: {e:?}")))
}

/// Takes every sample waiting on `reader`, calling `f` on each; returns how many were malformed
/// (dropped by the deserializer with an error rather than a sample).
pub fn drain<T: DeserializeOwned + 'static>(reader: &mut Reader<T>, mut f: impl FnMut(T)) -> usize {
    let mut malformed = 0;
    loop {
        match reader.take_next_sample() {
            Ok(Some(sample)) => f(sample.into_value()),
            Ok(None) => return malformed,
            Err(e) => {
                tracing::warn!("dropped a malformed sample: {e:?}");
                malformed += 1;
                if malformed > 1024 {
                    return malformed;
                }
            }
        }
    }
}
