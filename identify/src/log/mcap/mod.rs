//! MCAP logs (the ROS 2 bag format): odometry, wheel states and the command topic.
//!
//! The file is read with the `mcap` crate (chunks compressed with zstd or lz4 included);
//! the messages, CDR-encoded ([`cdr`]), are decoded by [`messages`]. A topic is chosen by
//! its schema, for each of the [`TOPIC_KEYS`]:
//!
//! | key | schema | signals |
//! | --- | --- | --- |
//! | `odom` | `nav_msgs/msg/Odometry` | `x`, `y` (pose position), `phi` (the pose's yaw), `v` (`twist.linear.x`), `w` (`twist.angular.z`) |
//! | `joint_states` | `sensor_msgs/msg/JointState` | `omega_r`, `omega_l` (velocity), `tau_r`, `tau_l` (effort) of the joints named `right_wheel`, `left_wheel` |
//! | `effort` | `std_msgs/msg/Float64MultiArray` | `tau_r`, `tau_l` from `data = [right, left]` |
//! | `wheel_speeds` | `std_msgs/msg/Float64MultiArray` | `omega_r`, `omega_l` from `data = [right, left]` |
//! | `cmd_vel` | `geometry_msgs/msg/Twist` or `TwistStamped` | `v_cmd` (`linear.x`), `w_cmd` (`angular.z`) |
//!
//! A key the `--columns` map gives (`odom=/odom`) takes that topic; a key it does not give
//! takes the one topic of its schema that no other key took, and several such topics are
//! refused, naming them and the `--columns` entry that picks one (`wheel_speeds` is taken
//! only when named: a lone `Float64MultiArray` is the efforts). A joint state's empty
//! velocity or effort arrays give no signal; its efforts are not read when an `effort` topic
//! is taken (the command sent wins over the joints' report). Topics of other schemas are
//! not read (they are listed when nothing usable is found).
//!
//! Time: the header stamps when every taken topic's messages have a header and every stamp
//! is set (not zero); else every message's `log_time` (when the recorder received it);
//! counted (s) from the earliest of them, exactly (in integer nanoseconds) before the
//! conversion to seconds.
//! Messages of a topic are taken in `log_time` order and numbered from 1 in messages. The
//! base time is the odometry's (else the joint states'): the other topics are resampled onto
//! it by [`Log::from_samples`] (commands held, measurements interpolated).

pub mod cdr;
pub mod messages;

use crate::log::columns::{topic_keys, TIME_KEY, TOPIC_KEYS};
use crate::log::resample::{Column, Stream};
use crate::log::{ColumnMap, Log, LogError};
use crate::signal::Signal;
use cdr::Cdr;
use messages::Kind;
use std::io::Read;
use std::path::Path;

/// The bytes an MCAP file starts with.
const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Whether the file at `path` is an MCAP file: it starts with the MCAP magic bytes, or its
/// name ends in `.mcap`.
pub fn is_mcap(path: &Path) -> Result<bool, LogError> {
    let mut start = Vec::with_capacity(MAGIC.len());
    std::fs::File::open(path)
        .and_then(|f| f.take(MAGIC.len() as u64).read_to_end(&mut start))
        .map_err(|e| LogError::Io {
            source_name: wmr_core::error::printable(&path.display().to_string()),
            message: format!("cannot be read ({e}); check the path"),
        })?;
    Ok(start == MAGIC || path.extension().is_some_and(|e| e == "mcap"))
}

/// One topic of the file: its schema and its messages `(log_time ns, payload)`.
struct Topic {
    /// The topic's name.
    name: String,
    /// The schema's name (empty without a schema).
    schema: String,
    /// The message encoding (`cdr` for ROS 2).
    encoding: String,
    /// The messages in the file's order.
    messages: Vec<(u64, Vec<u8>)>,
}

impl Topic {
    /// `/odom (nav_msgs/msg/Odometry)`, for messages.
    fn shown(&self) -> String {
        format!("{} ({})", self.name, self.schema)
    }
}

/// The schemas each topic key takes.
fn kinds(key: &str) -> &'static [Kind] {
    match key {
        "odom" => &[Kind::Odometry],
        "joint_states" => &[Kind::JointState],
        "cmd_vel" => &[Kind::Twist, Kind::TwistStamped],
        _ => &[Kind::Float64MultiArray],
    }
}

/// The kind of a topic of schema `schema`, if `key` takes it.
fn taken(key: &str, schema: &str) -> Option<Kind> {
    Kind::of(schema).filter(|k| kinds(key).contains(k))
}

/// The schemas `key` takes, in words.
fn schemas(key: &str) -> String {
    kinds(key)
        .iter()
        .map(|k| k.name())
        .collect::<Vec<_>>()
        .join(" or ")
}

/// Reads the MCAP at `path`.
pub fn read(path: &Path, columns: &ColumnMap) -> Result<Log, LogError> {
    let source = wmr_core::error::printable(&path.display().to_string());
    let refused = |message: String| LogError::Columns {
        source_name: source.clone(),
        message,
    };
    if let Some((key, _)) = columns
        .entries()
        .iter()
        .find(|(k, _)| !crate::log::columns::is_topic_key(k))
    {
        let what = if key == TIME_KEY {
            "the time column"
        } else {
            "a column"
        };
        return Err(refused(format!(
            "--columns key `{key}` names {what} of a CSV, but this is an MCAP file; its keys \
             name topics: {}",
            topic_keys()
        )));
    }
    let topics = topics(path, &source)?;
    let chosen = choose(&topics, columns).map_err(&refused)?;
    if chosen.is_empty() {
        let list: Vec<String> = topics.iter().map(Topic::shown).collect();
        return Err(refused(format!(
            "has no topic of a schema read here (the topics: {}); record {} (see --columns \
             keys {})",
            if list.is_empty() {
                "none".to_string()
            } else {
                list.join(", ")
            },
            Kind::ALL.map(Kind::name).join(", "),
            topic_keys()
        )));
    }
    let Some(base) = ["odom", "joint_states"]
        .iter()
        .find_map(|b| chosen.iter().position(|(k, _, _)| k == b))
    else {
        return Err(refused(format!(
            "has no {} nor {} topic to give the time base and the velocities (taken: {}); \
             record the odometry",
            Kind::Odometry.name(),
            Kind::JointState.name(),
            chosen
                .iter()
                .map(|(_, t, _)| t.shown())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    let mut decoded = Vec::new();
    for (key, topic, kind) in &chosen {
        if topic.encoding != "cdr" {
            return Err(refused(format!(
                "topic {} is encoded as `{}`, not `cdr`: only ROS 2 bags are read; convert \
                 the bag to ROS 2",
                topic.shown(),
                topic.encoding
            )));
        }
        let efforts_taken = chosen.iter().any(|(k, _, _)| k == "effort");
        decoded.push(decode(&source, key, topic, *kind, efforts_taken)?);
    }
    let stamped = decoded.iter().all(|d| d.stamps.iter().all(Option::is_some));
    let times: Vec<Vec<i128>> = decoded
        .iter()
        .map(|d| {
            if stamped {
                d.stamps.iter().flatten().copied().collect()
            } else {
                d.log_times.iter().map(|&t| i128::from(t)).collect()
            }
        })
        .collect();
    let origin = times.iter().flatten().copied().min().unwrap_or(0);
    let mut streams: Vec<Stream> = decoded
        .into_iter()
        .zip(times)
        .map(|(d, time)| Stream {
            time: time.iter().map(|&t| (t - origin) as f64 * 1e-9).collect(),
            ..d.stream
        })
        .collect();
    streams.swap(0, base);
    Log::from_samples(&source, streams)
}

/// Every topic of the file with its messages, in `log_time` order.
fn topics(path: &Path, source: &str) -> Result<Vec<Topic>, LogError> {
    let io = |message: String| LogError::Io {
        source_name: source.into(),
        message,
    };
    let bytes =
        std::fs::read(path).map_err(|e| io(format!("cannot be read ({e}); check the path")))?;
    let unreadable = |e: ::mcap::McapError| {
        io(format!(
            "is not a readable MCAP file ({e}); check that the recording finished, or repair \
             it with `mcap recover`"
        ))
    };
    let mut topics: Vec<Topic> = Vec::new();
    for message in ::mcap::MessageStream::new(&bytes).map_err(unreadable)? {
        let message = message.map_err(unreadable)?;
        let channel = &message.channel;
        let at = match topics.iter().position(|t| t.name == channel.topic) {
            Some(i) => i,
            None => {
                topics.push(Topic {
                    name: channel.topic.clone(),
                    schema: channel
                        .schema
                        .as_ref()
                        .map_or(String::new(), |s| s.name.clone()),
                    encoding: channel.message_encoding.clone(),
                    messages: Vec::new(),
                });
                topics.len() - 1
            }
        };
        topics[at]
            .messages
            .push((message.log_time, message.data.into_owned()));
    }
    for t in &mut topics {
        t.messages.sort_by_key(|(log_time, _)| *log_time);
    }
    Ok(topics)
}

/// The topic each key takes (see the [module](self)), with its kind, in [`TOPIC_KEYS`]
/// order; refused (in words) for a named topic that is absent or of another schema, or
/// several topics a key could take.
fn choose<'t>(
    topics: &'t [Topic],
    map: &ColumnMap,
) -> Result<Vec<(String, &'t Topic, Kind)>, String> {
    let named: Vec<&str> = map.entries().iter().map(|(_, t)| t.as_str()).collect();
    let mut chosen = Vec::new();
    for (key, _) in TOPIC_KEYS {
        if let Some(name) = map.get(key) {
            let Some(topic) = topics.iter().find(|t| t.name == name) else {
                return Err(format!(
                    "--columns {key}={name} names a topic the file lacks; its topics: {}",
                    topics
                        .iter()
                        .map(Topic::shown)
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            };
            let Some(kind) = taken(key, &topic.schema) else {
                return Err(format!(
                    "--columns {key}={name}: the topic is {}, where `{key}` reads {}",
                    topic.shown(),
                    schemas(key)
                ));
            };
            chosen.push((key.to_string(), topic, kind));
        } else if key != "wheel_speeds" {
            let free: Vec<(&Topic, Kind)> = topics
                .iter()
                .filter(|t| !named.contains(&t.name.as_str()))
                .filter_map(|t| Some((t, taken(key, &t.schema)?)))
                .collect();
            match free.as_slice() {
                [] => {}
                [(one, kind)] => chosen.push((key.to_string(), *one, *kind)),
                several => {
                    return Err(format!(
                        "has {} {} topics ({}); pick one with --columns {key}={}",
                        several.len(),
                        schemas(key),
                        several
                            .iter()
                            .map(|(t, _)| t.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                        several[0].0.name
                    ))
                }
            }
        }
    }
    Ok(chosen)
}

/// A topic's samples, with both of its times: the header stamps (where set) and `log_time`.
struct Decoded {
    /// The samples (its `time` left empty).
    stream: Stream,
    /// Each message's header stamp (ns), `None` when unstamped or without a header.
    stamps: Vec<Option<i128>>,
    /// Each message's `log_time` (ns).
    log_times: Vec<u64>,
}

/// The signals read for `key`, each with its message field.
fn fields(key: &str) -> &'static [(Signal, &'static str)] {
    match key {
        "odom" => &[
            (Signal::X, "pose.pose.position.x"),
            (Signal::Y, "pose.pose.position.y"),
            (Signal::Phi, "pose.pose.orientation (yaw)"),
            (Signal::V, "twist.twist.linear.x"),
            (Signal::W, "twist.twist.angular.z"),
        ],
        "joint_states" => &[
            (Signal::OmegaR, "velocity[right_wheel]"),
            (Signal::OmegaL, "velocity[left_wheel]"),
            (Signal::TauR, "effort[right_wheel]"),
            (Signal::TauL, "effort[left_wheel]"),
        ],
        "effort" => &[
            (Signal::TauR, "data[0] (right)"),
            (Signal::TauL, "data[1] (left)"),
        ],
        "wheel_speeds" => &[
            (Signal::OmegaR, "data[0] (right)"),
            (Signal::OmegaL, "data[1] (left)"),
        ],
        _ => &[(Signal::VCmd, "linear.x"), (Signal::WCmd, "angular.z")],
    }
}

/// One message's stamp and the values of [`fields`]`(key)`; refused (in words) for a
/// payload that does not decode, a `Float64MultiArray` of other than two values, or a
/// joint state without the wheel joints. `has` says whether the joint states have
/// velocities and efforts (set from the first message; later ones must agree).
fn row(
    key: &str,
    kind: Kind,
    payload: &[u8],
    first: bool,
    has: &mut [bool; 2],
) -> Result<(Option<i128>, Vec<f64>), String> {
    let mut c = Cdr::new(payload)?;
    Ok(match kind {
        Kind::Odometry => {
            let o = messages::odometry(&mut c)?;
            (o.stamp, vec![o.x, o.y, o.yaw, o.v, o.w])
        }
        Kind::Twist => {
            let (v, w) = messages::twist(&mut c)?;
            (None, vec![v, w])
        }
        Kind::TwistStamped => {
            let (stamp, (v, w)) = messages::twist_stamped(&mut c)?;
            (stamp, vec![v, w])
        }
        Kind::Float64MultiArray => {
            let data = messages::float64_multi_array(&mut c)?;
            if data.len() != 2 {
                return Err(format!(
                    "has {} values in `data`; `{key}` reads [right, left]",
                    data.len()
                ));
            }
            (None, data)
        }
        Kind::JointState => {
            let j = messages::joint_state(&mut c)?;
            (j.stamp, wheels(&j, first, has)?)
        }
    })
}

/// The right and left wheels' velocity, then effort, of a joint state (zero where `has`
/// says the log has none).
fn wheels(j: &messages::JointState, first: bool, has: &mut [bool; 2]) -> Result<Vec<f64>, String> {
    let at = |wheel: &str| {
        j.name.iter().position(|n| n == wheel).ok_or_else(|| {
            format!(
                "names the joints [{}], without `{wheel}`; name the wheel joints right_wheel \
                 and left_wheel",
                j.name.join(", ")
            )
        })
    };
    let (r, l) = (at("right_wheel")?, at("left_wheel")?);
    let mut row = Vec::with_capacity(4);
    for (f, (array, what)) in [(&j.velocity, "velocity"), (&j.effort, "effort")]
        .into_iter()
        .enumerate()
    {
        if first {
            has[f] = !array.is_empty();
        }
        if has[f] == array.is_empty() {
            return Err(format!(
                "has {} `{what}` values where message 1 has {}; log the same fields in every \
                 message",
                array.len(),
                if has[f] { "them" } else { "none" }
            ));
        }
        if has[f] && array.len() != j.name.len() {
            return Err(format!(
                "has {} `{what}` values for {} joint names; give one per joint",
                array.len(),
                j.name.len()
            ));
        }
        row.extend(if has[f] {
            [array[r], array[l]]
        } else {
            [0.0; 2]
        });
    }
    Ok(row)
}

/// Decodes the messages of `topic`, of `kind`, taken for `key` (a joint state's efforts are
/// dropped when `efforts_taken`).
fn decode(
    source: &str,
    key: &str,
    topic: &Topic,
    kind: Kind,
    efforts_taken: bool,
) -> Result<Decoded, LogError> {
    let row_name = format!("`{}` message", topic.name);
    let fields = fields(key);
    let n = topic.messages.len();
    let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(n); fields.len()];
    let mut stamps = Vec::with_capacity(n);
    let mut has = [true, true];
    for (i, (_, payload)) in topic.messages.iter().enumerate() {
        let (stamp, row) =
            row(key, kind, payload, i == 0, &mut has).map_err(|message| LogError::Value {
                source_name: source.into(),
                place: format!("{row_name} {}", i + 1),
                column: topic.schema.clone(),
                message,
            })?;
        stamps.push(stamp);
        for (column, x) in values.iter_mut().zip(row) {
            column.push(x);
        }
    }
    let keep = |f: usize| match key {
        "joint_states" => has[f / 2] && !(f >= 2 && efforts_taken),
        _ => true,
    };
    let columns = fields
        .iter()
        .zip(values)
        .enumerate()
        .filter(|(f, _)| keep(*f))
        .map(|(_, (&(signal, field), values))| Column {
            signal,
            name: format!("{} {field}", topic.name),
            values,
        })
        .collect();
    Ok(Decoded {
        stream: Stream {
            row_name,
            rows: (1..=n).collect(),
            time: Vec::new(),
            columns,
        },
        stamps,
        log_times: topic.messages.iter().map(|(t, _)| *t).collect(),
    })
}
