//! The `--columns` map: which of a file's columns (CSV) or topics (MCAP) holds each signal.
//!
//! A map is `key=name` entries separated by commas. For a CSV the keys are `t` (the time
//! column) and the [`Signal`] names (`v=odom_v` reads the column `odom_v` as `v`); for an
//! MCAP the keys are the [`TOPIC_KEYS`] (`odom=/odom` reads the topic `/odom` as the
//! odometry). A reader refuses the keys of the other kind of file.

use crate::log::LogError;
use crate::signal::Signal;

/// The key of the time column of a CSV.
pub const TIME_KEY: &str = "t";

/// The keys that name an MCAP topic, each with the message type it must carry and what is
/// read from it (see [`crate::log::mcap`]).
pub const TOPIC_KEYS: [(&str, &str); 5] = [
    ("odom", "nav_msgs/msg/Odometry: x, y, phi, v, w"),
    (
        "joint_states",
        "sensor_msgs/msg/JointState: omega_r, omega_l (velocity), tau_r, tau_l (effort)",
    ),
    (
        "effort",
        "std_msgs/msg/Float64MultiArray [right, left] wheel efforts: tau_r, tau_l",
    ),
    (
        "wheel_speeds",
        "std_msgs/msg/Float64MultiArray [right, left] wheel speeds: omega_r, omega_l",
    ),
    (
        "cmd_vel",
        "geometry_msgs/msg/Twist or TwistStamped: v_cmd, w_cmd",
    ),
];

/// `key=name` pairs as the user wrote them (`t=time,v=odom_v,...`; for an MCAP
/// `odom=/odom,effort=/wheel_efforts`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ColumnMap {
    entries: Vec<(String, String)>,
}

impl ColumnMap {
    /// Parses `key=name,key=name` (spaces around keys and names are dropped; an empty text
    /// is the empty map); refused (naming the entry) when an entry has no `=` or no name,
    /// or a key repeats or is unknown.
    pub fn parse(text: &str) -> Result<ColumnMap, LogError> {
        let mut entries: Vec<(String, String)> = Vec::new();
        if text.trim().is_empty() {
            return Ok(ColumnMap { entries });
        }
        for entry in text.split(',') {
            let shown = wmr_core::error::printable(entry.trim());
            let Some((key, name)) = entry.split_once('=') else {
                return Err(refused(format!(
                    "entry `{shown}` has no `=`; write each entry as key=name, e.g. t=time"
                )));
            };
            let (key, name) = (key.trim(), name.trim());
            if !is_key(key) {
                return Err(refused(format!(
                    "entry `{shown}`: unknown key `{}`; the keys are {} (CSV columns) and {} \
                     (MCAP topics)",
                    wmr_core::error::printable(key),
                    csv_keys(),
                    topic_keys()
                )));
            }
            if name.is_empty() {
                return Err(refused(format!(
                    "entry `{shown}` names nothing after `=`; give the column or topic, e.g. \
                     {key}=name"
                )));
            }
            if entries.iter().any(|(k, _)| k == key) {
                return Err(refused(format!(
                    "entry `{shown}`: the key `{key}` is given twice; give each key once"
                )));
            }
            entries.push((key.to_string(), name.to_string()));
        }
        Ok(ColumnMap { entries })
    }

    /// The pairs, in the user's order.
    pub fn entries(&self) -> &[(String, String)] {
        &self.entries
    }

    /// The name the map gives `key`, if any.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.entries
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, n)| n.as_str())
    }

    /// Whether the map is empty.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// Whether `key` may stand left of `=`.
fn is_key(key: &str) -> bool {
    key == TIME_KEY || Signal::from_name(key).is_some() || is_topic_key(key)
}

/// Whether `key` names an MCAP topic.
pub fn is_topic_key(key: &str) -> bool {
    TOPIC_KEYS.iter().any(|(k, _)| *k == key)
}

/// The CSV keys, comma separated (for messages).
pub fn csv_keys() -> String {
    std::iter::once(TIME_KEY)
        .chain(Signal::ALL.iter().map(|s| s.name()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The MCAP topic keys, comma separated (for messages).
pub fn topic_keys() -> String {
    TOPIC_KEYS
        .iter()
        .map(|(k, _)| *k)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A refusal of the `--columns` text.
fn refused(message: String) -> LogError {
    LogError::Columns {
        source_name: "--columns".into(),
        message,
    }
}
