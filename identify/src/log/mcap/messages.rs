//! The ROS 2 messages read from an MCAP, decoded from CDR ([`Cdr`]) field by field in the
//! order of their `.msg` definitions (ROS 2 `common_interfaces`: nav_msgs, sensor_msgs,
//! std_msgs, geometry_msgs; builtin_interfaces/Time).

use super::cdr::Cdr;

/// The message types read, by schema name (`nav_msgs/msg/Odometry`; the older form without
/// `/msg/` is accepted too).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `nav_msgs/msg/Odometry`.
    Odometry,
    /// `sensor_msgs/msg/JointState`.
    JointState,
    /// `std_msgs/msg/Float64MultiArray`.
    Float64MultiArray,
    /// `geometry_msgs/msg/Twist`.
    Twist,
    /// `geometry_msgs/msg/TwistStamped`.
    TwistStamped,
}

impl Kind {
    /// Every kind read.
    pub const ALL: [Kind; 5] = [
        Kind::Odometry,
        Kind::JointState,
        Kind::Float64MultiArray,
        Kind::Twist,
        Kind::TwistStamped,
    ];

    /// The schema name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Odometry => "nav_msgs/msg/Odometry",
            Kind::JointState => "sensor_msgs/msg/JointState",
            Kind::Float64MultiArray => "std_msgs/msg/Float64MultiArray",
            Kind::Twist => "geometry_msgs/msg/Twist",
            Kind::TwistStamped => "geometry_msgs/msg/TwistStamped",
        }
    }

    /// The kind of schema `name`, if it is read.
    pub fn of(name: &str) -> Option<Kind> {
        Kind::ALL
            .into_iter()
            .find(|k| k.name() == name || k.name().replacen("/msg/", "/", 1) == name)
    }
}

/// A `std_msgs/Header`'s stamp (ns), `None` when zero (unstamped).
fn header(c: &mut Cdr) -> Result<Option<i128>, String> {
    let sec = c.i32("header.stamp.sec")?;
    let nanosec = c.u32("header.stamp.nanosec")?;
    c.string("header.frame_id")?;
    Ok((sec != 0 || nanosec != 0).then(|| i128::from(sec) * 1_000_000_000 + i128::from(nanosec)))
}

/// What is read of a `nav_msgs/msg/Odometry`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometry {
    /// `header.stamp` (ns), if stamped.
    pub stamp: Option<i128>,
    /// `pose.pose.position.x`, `.y` (m).
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// The yaw of `pose.pose.orientation` (rad, in (-pi, pi]).
    pub yaw: f64,
    /// `twist.twist.linear.x` (m/s).
    pub v: f64,
    /// `twist.twist.angular.z` (rad/s).
    pub w: f64,
}

/// Decodes a `nav_msgs/msg/Odometry`.
pub fn odometry(c: &mut Cdr) -> Result<Odometry, String> {
    let stamp = header(c)?;
    c.string("child_frame_id")?;
    let x = c.f64("pose.pose.position.x")?;
    let y = c.f64("pose.pose.position.y")?;
    c.f64("pose.pose.position.z")?;
    let q: Vec<f64> = ["x", "y", "z", "w"]
        .iter()
        .map(|a| c.f64(&format!("pose.pose.orientation.{a}")))
        .collect::<Result<_, _>>()?;
    c.skip_f64s(36, "pose.covariance")?;
    let v = c.f64("twist.twist.linear.x")?;
    c.skip_f64s(4, "twist.twist")?;
    let w = c.f64("twist.twist.angular.z")?;
    Ok(Odometry {
        stamp,
        x,
        y,
        yaw: yaw(q[0], q[1], q[2], q[3]),
        v,
        w,
    })
}

/// The yaw (rotation about z, rad) of the unit quaternion `(x, y, z, w)`: the first angle
/// of its z-y-x Euler decomposition, `atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))` (as tf2's
/// `getYaw`).
pub fn yaw(x: f64, y: f64, z: f64, w: f64) -> f64 {
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

/// What is read of a `sensor_msgs/msg/JointState`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointState {
    /// `header.stamp` (ns), if stamped.
    pub stamp: Option<i128>,
    /// `name`.
    pub name: Vec<String>,
    /// `velocity` (rad/s), one per name or empty.
    pub velocity: Vec<f64>,
    /// `effort` (N m), one per name or empty.
    pub effort: Vec<f64>,
}

/// Decodes a `sensor_msgs/msg/JointState`.
pub fn joint_state(c: &mut Cdr) -> Result<JointState, String> {
    let stamp = header(c)?;
    let name = c.string_seq("name")?;
    c.f64_seq("position")?;
    let velocity = c.f64_seq("velocity")?;
    let effort = c.f64_seq("effort")?;
    Ok(JointState {
        stamp,
        name,
        velocity,
        effort,
    })
}

/// Decodes a `std_msgs/msg/Float64MultiArray`'s `data` (its layout skipped).
pub fn float64_multi_array(c: &mut Cdr) -> Result<Vec<f64>, String> {
    let dims = c.u32("layout.dim")?;
    for _ in 0..dims {
        c.string("layout.dim.label")?;
        c.u32("layout.dim.size")?;
        c.u32("layout.dim.stride")?;
    }
    c.u32("layout.data_offset")?;
    c.f64_seq("data")
}

/// Decodes a `geometry_msgs/msg/Twist`: `(linear.x, angular.z)`.
pub fn twist(c: &mut Cdr) -> Result<(f64, f64), String> {
    let v = c.f64("linear.x")?;
    c.skip_f64s(4, "linear")?;
    let w = c.f64("angular.z")?;
    Ok((v, w))
}

/// Decodes a `geometry_msgs/msg/TwistStamped`: its stamp and `(twist.linear.x,
/// twist.angular.z)`.
pub fn twist_stamped(c: &mut Cdr) -> Result<(Option<i128>, (f64, f64)), String> {
    Ok((header(c)?, twist(c)?))
}
