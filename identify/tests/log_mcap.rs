//! MCAP logs: fixtures written by an independent writer (Python's `mcap` and
//! `mcap-ros2-support`, zstd-compressed; tests/data/make_mcap.py) read back against the
//! values the script wrote, the topic choice and its refusals, and the CDR decoder on
//! hand-encoded big- and little-endian payloads.

use std::path::{Path, PathBuf};
use wmr_identify::log::columns::ColumnMap;
use wmr_identify::log::mcap::cdr::Cdr;
use wmr_identify::log::mcap::messages;
use wmr_identify::{Log, LogError, Signal};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn read(name: &str, columns: &str) -> Result<Log, LogError> {
    Log::read(&data(name), &ColumnMap::parse(columns).unwrap())
}

fn refusal(name: &str, columns: &str) -> String {
    match read(name, columns) {
        Ok(_) => panic!("{name} with `{columns}`: accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "`{message}` does not name `{p}`");
    }
}

/// The values make_mcap.py's `value_*` functions give message `k`.
fn odom(k: usize) -> [f64; 5] {
    let k = k as f64;
    [
        k / 16.0,
        -k / 32.0,
        0.05 * k - 2.0,
        0.25 + k / 256.0,
        -0.5 + k / 512.0,
    ]
}

fn joints(k: usize) -> [f64; 4] {
    let k = k as f64;
    [2.0 - k / 128.0, k / 128.0, k / 1024.0, -k / 1024.0]
}

/// A signal and its value at message `k`.
type Expect = (Signal, fn(usize) -> f64);

/// Checks that each signal's sample `k` is exactly `f(k)`.
fn columns(log: &Log, expect: &[Expect]) {
    for &(signal, f) in expect {
        let got = log.get(signal).unwrap_or_else(|| panic!("no {signal}"));
        let want: Vec<f64> = (0..log.len()).map(f).collect();
        assert_eq!(got, want.as_slice(), "{signal}");
    }
}

#[test]
fn the_fixtures_are_zstd_compressed() {
    for name in ["robot.mcap", "stamped.mcap", "two_odom.mcap"] {
        let bytes = std::fs::read(data(name)).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        assert!(!summary.chunk_indexes.is_empty(), "{name}");
        for c in &summary.chunk_indexes {
            assert_eq!(c.compression, "zstd", "{name}");
        }
    }
}

/// What `robot.mcap` holds: Twist and Float64MultiArray have no header, so every topic is
/// on log_time; the efforts come from /wheel_efforts [right, left], not the joint states'
/// report; the joints are named left_wheel, right_wheel in that order.
const ROBOT: &[Expect] = &[
    (Signal::X, |k| odom(k)[0]),
    (Signal::Y, |k| odom(k)[1]),
    (Signal::V, |k| odom(k)[3]),
    (Signal::W, |k| odom(k)[4]),
    (Signal::TauR, |k| 1.0 + k as f64 / 64.0),
    (Signal::TauL, |k| -1.0 + k as f64 / 128.0),
    (Signal::OmegaR, |k| joints(k)[0]),
    (Signal::OmegaL, |k| joints(k)[1]),
    (Signal::VCmd, |k| k as f64 / 2048.0),
    (Signal::WCmd, |k| -(k as f64) / 4096.0),
];

/// What `stamped.mcap` holds: log_time is 2-4 ms after each header stamp (the odometry's,
/// the joint states', the TwistStamped commands'), so read on it the samples would be
/// resampled and differ from the values written; with no effort topic, the joint states'
/// efforts are read.
const STAMPED: &[Expect] = &[
    (Signal::V, |k| odom(k)[3]),
    (Signal::TauR, |k| joints(k)[2]),
    (Signal::TauL, |k| joints(k)[3]),
    (Signal::OmegaR, |k| joints(k)[0]),
    (Signal::VCmd, |k| k as f64 / 2048.0),
    (Signal::WCmd, |k| -(k as f64) / 4096.0),
];

#[test]
fn the_bags_read_back_exactly_on_their_time() {
    let bags = [
        (
            "robot.mcap",
            150,
            0.02,
            "x, y, phi, v, w, tau_r, tau_l, omega_r, omega_l, v_cmd, w_cmd",
            ROBOT,
        ),
        (
            "stamped.mcap",
            120,
            0.01,
            "x, y, phi, v, w, tau_r, tau_l, omega_r, omega_l, v_cmd, w_cmd",
            STAMPED,
        ),
    ];
    for (name, len, dt, signals, expect) in bags {
        let log = read(name, "").unwrap();
        assert_eq!(log.len(), len, "{name}");
        assert_eq!(log.time(0), 0.0, "{name}");
        assert!((log.dt() - dt).abs() < 1e-15, "{name}: dt {}", log.dt());
        assert_eq!(log.signal_list(), signals, "{name}");
        columns(&log, expect);
        // The yaw through its quaternion, unwrapped past pi (k = 103 in robot.mcap).
        let phi = log.get(Signal::Phi).unwrap();
        for (k, p) in phi.iter().enumerate() {
            assert!((p - odom(k)[2]).abs() < 1e-12, "{name}: phi at {k}: {p}");
        }
    }
}

#[test]
fn two_odometry_topics_are_refused_naming_both_and_the_map_that_picks_one() {
    let m = refusal("two_odom.mcap", "");
    assert_names(
        &m,
        &[
            "two_odom.mcap",
            "2 nav_msgs/msg/Odometry topics",
            "/odom,",
            "/odom_filtered",
            "--columns odom=/odom",
        ],
    );
    let log = read("two_odom.mcap", "odom=/odom_filtered").unwrap();
    columns(&log, &[(Signal::V, |k| odom(k)[3] + 1.0)]);
    let log = read("two_odom.mcap", "odom=/odom").unwrap();
    columns(&log, &[(Signal::V, |k| odom(k)[3])]);
}

#[test]
fn a_map_naming_a_missing_or_mistyped_topic_is_refused() {
    let m = refusal("robot.mcap", "odom=/odometry");
    assert_names(
        &m,
        &[
            "robot.mcap",
            "odom=/odometry",
            "lacks",
            "/odom (nav_msgs/msg/Odometry)",
            "/cmd_vel (geometry_msgs/msg/Twist)",
        ],
    );
    let m = refusal("robot.mcap", "cmd_vel=/odom");
    assert_names(
        &m,
        &[
            "cmd_vel=/odom",
            "nav_msgs/msg/Odometry",
            "geometry_msgs/msg/Twist",
        ],
    );
    let m = refusal("robot.mcap", "v=odom_v");
    assert_names(&m, &["robot.mcap", "`v`", "MCAP", "odom, joint_states"]);
}

#[test]
fn wheel_speeds_from_a_float64_array_clash_with_the_joint_velocities() {
    // /wheel_efforts read as wheel speeds: omega_r, omega_l come from both topics.
    let m = refusal("robot.mcap", "wheel_speeds=/wheel_efforts");
    assert_names(
        &m,
        &[
            "`omega_r`",
            "/joint_states velocity[right_wheel]",
            "/wheel_efforts",
        ],
    );
}

#[test]
fn a_bag_without_a_schema_read_here_is_refused_listing_its_topics() {
    let m = refusal("unknown.mcap", "");
    assert_names(
        &m,
        &[
            "unknown.mcap",
            "/chatter (std_msgs/msg/String)",
            "/imu_temp (std_msgs/msg/Float64)",
            "nav_msgs/msg/Odometry",
        ],
    );
}

#[test]
fn a_nan_in_a_message_is_refused_naming_the_topic_message_and_field() {
    let m = refusal("nan_odom.mcap", "");
    assert_names(
        &m,
        &[
            "nan_odom.mcap",
            "`/odom` message 43",
            "twist.twist.linear.x",
            "NaN",
        ],
    );
}

#[test]
fn a_truncated_file_is_refused_naming_it() {
    let bytes = std::fs::read(data("robot.mcap")).unwrap();
    let path = std::env::temp_dir().join(format!("wmr-identify-cut-{}.mcap", std::process::id()));
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let e = Log::read(&path, &ColumnMap::default()).unwrap_err();
    std::fs::remove_file(&path).unwrap();
    assert!(matches!(e, LogError::Io { .. }), "{e}");
    assert_names(
        &e.to_string(),
        &["wmr-identify-cut-", "not a readable MCAP"],
    );
}

/// A payload: the encapsulation header, then `body`.
fn payload(header: [u8; 4], body: &[u8]) -> Vec<u8> {
    [header.as_slice(), body].concat()
}

#[test]
fn cdr_reads_big_and_little_endian_by_the_encapsulation_header() {
    // A Twist: six float64, linear.x = 1.5 and angular.z = -0.25, the rest 0.
    let values = [1.5f64, 0.0, 0.0, 0.0, 0.0, -0.25];
    let be: Vec<u8> = values.iter().flat_map(|x| x.to_be_bytes()).collect();
    let le: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
    for p in [payload([0, 0, 0, 0], &be), payload([0, 1, 0, 0], &le)] {
        let mut c = Cdr::new(&p).unwrap();
        assert_eq!(messages::twist(&mut c).unwrap(), (1.5, -0.25));
    }
}

#[test]
fn cdr_aligns_from_the_payload_start_after_the_header() {
    // A big-endian Float64MultiArray: dim count 1 (bytes 0-3 after the header), label
    // "ab" (length 3 with its NUL: bytes 4-10), size and stride (aligned to 12: 12-19),
    // data_offset (20-23), data count 2 (24-27), then the float64s aligned to 8: 32-47.
    let mut body = Vec::new();
    body.extend(1u32.to_be_bytes());
    body.extend(3u32.to_be_bytes());
    body.extend(b"ab\0");
    body.push(0); // padding to 12
    body.extend(2u32.to_be_bytes());
    body.extend(1u32.to_be_bytes());
    body.extend(0u32.to_be_bytes());
    body.extend(2u32.to_be_bytes());
    body.extend([0; 4]); // padding to 32
    body.extend(0.75f64.to_be_bytes());
    body.extend((-2.0f64).to_be_bytes());
    let p = payload([0, 0, 0, 0], &body);
    let mut c = Cdr::new(&p).unwrap();
    assert_eq!(
        messages::float64_multi_array(&mut c).unwrap(),
        vec![0.75, -2.0]
    );
}

#[test]
fn cdr_refuses_other_encapsulations_and_short_payloads() {
    let e = Cdr::new(&[0, 7, 0, 0]).err().unwrap();
    assert_names(&e, &["0x0007", "plain CDR"]);
    assert!(Cdr::new(&[0, 1]).is_err());
    let p = payload([0, 1, 0, 0], &1.0f64.to_le_bytes());
    let mut c = Cdr::new(&p).unwrap();
    let e = messages::twist(&mut c).unwrap_err();
    assert_names(&e, &["`linear`", "does not match"]);
    // A sequence count larger than the payload is refused before allocating.
    let p = payload([0, 1, 0, 0], &[0xff, 0xff, 0xff, 0x7f]);
    let mut c = Cdr::new(&p).unwrap();
    assert!(c.f64_seq("data").is_err());
}

#[test]
fn yaw_of_a_quaternion_matches_its_angle() {
    for k in -30..=30 {
        let a = 0.1 * k as f64;
        let (s, c) = (0.5 * a).sin_cos();
        let yaw = messages::yaw(0.0, 0.0, s, c);
        let want = a.sin().atan2(a.cos());
        assert!((yaw - want).abs() < 1e-14, "{a}: {yaw}");
    }
    // A quaternion rolled by 90 degrees about x, then turned by 0.5 rad about z.
    let (sz, cz) = 0.25f64.sin_cos();
    let (sx, cx) = (std::f64::consts::FRAC_PI_4).sin_cos();
    // q = q_z * q_x
    let (x, y, z, w) = (cz * sx, sz * sx, sz * cx, cz * cx);
    assert!((messages::yaw(x, y, z, w) - 0.5).abs() < 1e-14);
}

/// A second CDR writer (XCDR1 little endian, by the rules in `cdr`'s documentation), for
/// the bags of the refusal tests.
#[derive(Default)]
struct Enc(Vec<u8>);

impl Enc {
    fn pad(&mut self, n: usize) {
        while !self.0.len().is_multiple_of(n) {
            self.0.push(0);
        }
    }
    fn u32(mut self, x: u32) -> Self {
        self.pad(4);
        self.0.extend(x.to_le_bytes());
        self
    }
    fn f64(mut self, x: f64) -> Self {
        self.pad(8);
        self.0.extend(x.to_le_bytes());
        self
    }
    fn string(self, s: &str) -> Self {
        let mut e = self.u32(s.len() as u32 + 1);
        e.0.extend(s.as_bytes());
        e.0.push(0);
        e
    }
    fn f64s(self, xs: &[f64]) -> Self {
        xs.iter().fold(self, |e, &x| e.f64(x))
    }
    fn header(self, stamp_ns: u64) -> Self {
        self.u32((stamp_ns / 1_000_000_000) as u32)
            .u32((stamp_ns % 1_000_000_000) as u32)
            .string("odom")
    }
    fn payload(self) -> Vec<u8> {
        [vec![0, 1, 0, 0], self.0].concat()
    }
}

/// An odometry at `stamp_ns` with forward speed `v`, the rest zero (the quaternion 1).
fn odometry_cdr(stamp_ns: u64, v: f64) -> Vec<u8> {
    let pose = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    Enc::default()
        .header(stamp_ns)
        .string("base_link")
        .f64s(&pose)
        .f64s(&[0.0; 36])
        .f64s(&[v, 0.0, 0.0, 0.0, 0.0, 0.0])
        .f64s(&[0.0; 36])
        .payload()
}

fn joint_state_cdr(stamp_ns: u64, names: &[&str], velocity: &[f64]) -> Vec<u8> {
    let e = names.iter().fold(
        Enc::default().header(stamp_ns).u32(names.len() as u32),
        |e, n| e.string(n),
    );
    e.u32(0)
        .u32(velocity.len() as u32)
        .f64s(velocity)
        .u32(0)
        .payload()
}

/// A topic of a test bag: name, schema, message encoding, messages (log_time ns, payload).
type TestTopic = (
    &'static str,
    &'static str,
    &'static str,
    Vec<(u64, Vec<u8>)>,
);

/// A bag `name` in a folder of this test process, written by the `mcap` crate's writer.
fn bag(name: &str, topics: Vec<TestTopic>) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wmr-identify-log-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let mut w = mcap::Writer::new(std::io::BufWriter::new(
        std::fs::File::create(&path).unwrap(),
    ))
    .unwrap();
    for (topic, schema, encoding, messages) in topics {
        let s = w.add_schema(schema, "ros2msg", b"").unwrap();
        let channel_id = w
            .add_channel(s, topic, encoding, &Default::default())
            .unwrap();
        for (sequence, (log_time, data)) in messages.iter().enumerate() {
            let header = mcap::records::MessageHeader {
                channel_id,
                sequence: sequence as u32,
                log_time: *log_time,
                publish_time: *log_time,
            };
            w.write_to_known_channel(&header, data).unwrap();
        }
    }
    w.finish().unwrap();
    path
}

/// `n` odometry messages every 10 ms from 1 s, message `k` stamped at `stamp(k)` (ns).
fn odometry_topic(n: usize, stamp: impl Fn(u64) -> u64) -> TestTopic {
    let messages = (0..n as u64)
        .map(|k| {
            (
                1_000_000_000 + 10_000_000 * k,
                odometry_cdr(stamp(k), k as f64),
            )
        })
        .collect();
    ("/odom", "nav_msgs/msg/Odometry", "cdr", messages)
}

fn joint_topic(n: usize, message: impl Fn(u64, u64) -> Vec<u8>) -> TestTopic {
    let messages = (0..n as u64)
        .map(|k| {
            let ns = 1_000_000_000 + 10_000_000 * k;
            (ns, message(k, ns))
        })
        .collect();
    (
        "/joint_states",
        "sensor_msgs/msg/JointState",
        "cdr",
        messages,
    )
}

fn bag_refusal(name: &str, topics: Vec<TestTopic>) -> String {
    match Log::read(&bag(name, topics), &ColumnMap::default()) {
        Ok(_) => panic!("{name}: accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_stamps_are_refused_naming_the_topic_and_message() {
    let stamp = |k: u64| 1_000_000_000 + 10_000_000 * k;
    let m = bag_refusal(
        "gap.mcap",
        vec![odometry_topic(150, |k| {
            stamp(k) + if k >= 119 { 1_000_000_000 } else { 0 }
        })],
    );
    assert_names(
        &m,
        &[
            "gap.mcap",
            "`/odom` message 120",
            "gap",
            "`/odom` message 119",
        ],
    );
    let m = bag_refusal(
        "back.mcap",
        vec![odometry_topic(150, |k| {
            if k == 49 {
                stamp(40)
            } else {
                stamp(k)
            }
        })],
    );
    assert_names(&m, &["back.mcap", "`/odom` message 50", "not after"]);
    let m = bag_refusal("few.mcap", vec![odometry_topic(50, stamp)]);
    assert_names(&m, &["few.mcap", "50 samples", "at least 100"]);
}

#[test]
fn unstamped_odometry_is_read_on_log_time() {
    let path = bag("unstamped.mcap", vec![odometry_topic(150, |_| 0)]);
    let log = Log::read(&path, &ColumnMap::default()).unwrap();
    assert_eq!(log.len(), 150);
    assert!((log.dt() - 0.01).abs() < 1e-15, "dt {}", log.dt());
    columns(&log, &[(Signal::V, |k| k as f64)]);
}

#[test]
fn bad_messages_are_refused_naming_the_topic_message_and_the_fix() {
    let stamp = |k: u64| 1_000_000_000 + 10_000_000 * k;
    let odometry = || odometry_topic(150, stamp);
    let m = bag_refusal(
        "names.mcap",
        vec![
            odometry(),
            joint_topic(150, |_, ns| {
                joint_state_cdr(ns, &["left", "right"], &[1.0, 2.0])
            }),
        ],
    );
    assert_names(
        &m,
        &[
            "names.mcap",
            "`/joint_states` message 1",
            "[left, right]",
            "right_wheel",
        ],
    );
    let m = bag_refusal(
        "missing_velocity.mcap",
        vec![
            odometry(),
            joint_topic(150, |k, ns| {
                let v: &[f64] = if k == 6 { &[] } else { &[1.0, 2.0] };
                joint_state_cdr(ns, &["right_wheel", "left_wheel"], v)
            }),
        ],
    );
    assert_names(
        &m,
        &["`/joint_states` message 7", "`velocity`", "every message"],
    );
    let three = Enc::default()
        .u32(0)
        .u32(0)
        .u32(3)
        .f64s(&[1.0, 2.0, 3.0])
        .payload();
    let m = bag_refusal(
        "three.mcap",
        vec![
            odometry(),
            (
                "/efforts",
                "std_msgs/msg/Float64MultiArray",
                "cdr",
                vec![(1_000_000_000, three)],
            ),
        ],
    );
    assert_names(
        &m,
        &[
            "three.mcap",
            "`/efforts` message 1",
            "3 values",
            "[right, left]",
        ],
    );
    let two = Enc::default()
        .u32(0)
        .u32(0)
        .u32(2)
        .f64s(&[1.0, 2.0])
        .payload();
    let m = bag_refusal(
        "one_effort.mcap",
        vec![
            odometry(),
            (
                "/efforts",
                "std_msgs/msg/Float64MultiArray",
                "cdr",
                vec![(1_000_000_000, two)],
            ),
        ],
    );
    assert_names(
        &m,
        &["one_effort.mcap", "`/efforts` messages: 1", "at least 2"],
    );
    let (topic, schema, _, messages) = odometry();
    let m = bag_refusal("ros1.mcap", vec![(topic, schema, "ros1", messages)]);
    assert_names(&m, &["ros1.mcap", "/odom", "`ros1`", "not `cdr`"]);
}
