"""Writes the MCAP fixtures of identify/tests/log_mcap.rs with an independent writer.

Python's `mcap` 1.6 and `mcap-ros2-support` 0.6 (zstd-compressed chunks, their default;
the messages CDR-encoded by mcap-ros2-support's own serializer, little endian):

    python3 -m venv /tmp/mcapvenv
    /tmp/mcapvenv/bin/pip install "mcap==1.6.*" "mcap-ros2-support==0.6.*"
    /tmp/mcapvenv/bin/python identify/tests/data/make_mcap.py identify/tests/data

Every value is a dyadic rational (exact in binary), so the Rust test can compute the same
numbers and compare them exactly; the yaw goes through a quaternion (the test allows
1e-12). Message k of each topic holds (see the `value_*` functions):

- robot.mcap: /odom nav_msgs/msg/Odometry, /joint_states sensor_msgs/msg/JointState
  (names in the order left_wheel, right_wheel), /wheel_efforts
  std_msgs/msg/Float64MultiArray [right, left], /cmd_vel geometry_msgs/msg/Twist; 150
  messages each, log_time 1 s + 20 ms k (the header stamps equal it).
- stamped.mcap: /odom, /joint_states (with efforts) and /cmd_vel
  geometry_msgs/msg/TwistStamped, 120 messages, header stamps 5 s + 10 ms k, log_time 2, 3
  or 4 ms later (k mod 3): the stamps must be the time.
- two_odom.mcap: /odom and /odom_filtered, both nav_msgs/msg/Odometry, 100 messages.
- unknown.mcap: /chatter std_msgs/msg/String and /imu_temp std_msgs/msg/Float64 only.
- nan_odom.mcap: /odom, 100 messages, twist.twist.linear.x NaN in message k = 42 (the 43rd).
"""

import math
import sys
from pathlib import Path

from mcap_ros2.writer import Writer

SEP = "=" * 80 + "\n"

HEADER = (
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + SEP +
    "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
)
VECTOR3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
TWIST = (
    "MSG: geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"
)

ODOMETRY = (
    "std_msgs/Header header\nstring child_frame_id\n"
    "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n" + SEP +
    HEADER + SEP +
    "MSG: geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance\n"
    + SEP +
    "MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\n"
    "geometry_msgs/Quaternion orientation\n" + SEP +
    "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + SEP +
    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n" + SEP +
    "MSG: geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\n"
    "float64[36] covariance\n" + SEP + TWIST + SEP + VECTOR3
)
JOINT_STATE = (
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
    "float64[] effort\n" + SEP + HEADER
)
FLOAT64_MULTI_ARRAY = (
    "std_msgs/MultiArrayLayout layout\nfloat64[] data\n" + SEP +
    "MSG: std_msgs/MultiArrayLayout\nstd_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n"
    + SEP + "MSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride\n"
)
TWIST_TOP = "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n" + SEP + VECTOR3
TWIST_STAMPED = (
    "std_msgs/Header header\ngeometry_msgs/Twist twist\n" + SEP + HEADER + SEP + TWIST + SEP +
    VECTOR3
)


def value_odom(k, shift=0.0):
    """x, y, yaw (unwrapped; crosses pi near k = 103), v, w of odometry message k."""
    return (k / 16, -k / 32, 0.05 * k - 2.0, 0.25 + k / 256 + shift, -0.5 + k / 512)


def value_joints(k):
    """omega_r, omega_l, tau_r, tau_l of joint-state message k."""
    return (2 - k / 128, k / 128, k / 1024, -k / 1024)


def value_efforts(k):
    """[right, left] wheel efforts of message k."""
    return (1 + k / 64, -1 + k / 128)


def value_twist(k):
    """linear.x, angular.z of command message k."""
    return (k / 2048, -k / 4096)


def stamp(ns):
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def odometry(k, ns, shift=0.0):
    x, y, yaw, v, w = value_odom(k, shift)
    return {
        "header": {"stamp": stamp(ns), "frame_id": "odom"},
        "child_frame_id": "base_link",
        "pose": {
            "pose": {
                "position": {"x": x, "y": y, "z": 0.0},
                "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)},
            },
            "covariance": [0.0] * 36,
        },
        "twist": {
            "twist": {"linear": {"x": v, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": w}},
            "covariance": [0.0] * 36,
        },
    }


def joints(k, ns):
    omega_r, omega_l, tau_r, tau_l = value_joints(k)
    return {
        "header": {"stamp": stamp(ns), "frame_id": ""},
        "name": ["left_wheel", "right_wheel"],
        "position": [k / 4, k / 8],
        "velocity": [omega_l, omega_r],
        "effort": [tau_l, tau_r],
    }


def twist(k):
    lin, ang = value_twist(k)
    return {"linear": {"x": lin, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": ang}}


def efforts(k):
    layout = {"dim": [{"label": "wheels", "size": 2, "stride": 2}], "data_offset": 0}
    return {"layout": layout, "data": list(value_efforts(k))}


def nan_at_42(k, ns):
    msg = odometry(k, ns)
    if k == 42:
        msg["twist"]["twist"]["linear"]["x"] = math.nan
    return msg


def write_bag(path, schemas, n, messages):
    """`n` rounds of `messages(k)`, a list of (topic, schema name, message, log_time ns);
    `schemas` maps each schema name to its definition."""
    with open(path, "wb") as f:
        w = Writer(f)
        registered = {name: w.register_msgdef(name, text) for name, text in schemas.items()}
        for k in range(n):
            for topic, schema, message, log_time in messages(k):
                w.write_message(topic, registered[schema], message, log_time=log_time,
                                sequence=k)
        w.finish()


ODOM = "nav_msgs/msg/Odometry"
JS = "sensor_msgs/msg/JointState"
F64A = "std_msgs/msg/Float64MultiArray"
TW = "geometry_msgs/msg/Twist"
TWS = "geometry_msgs/msg/TwistStamped"


def robot(k):
    ns = 1_000_000_000 + 20_000_000 * k
    return [("/odom", ODOM, odometry(k, ns), ns), ("/joint_states", JS, joints(k, ns), ns),
            ("/wheel_efforts", F64A, efforts(k), ns), ("/cmd_vel", TW, twist(k), ns)]


def stamped(k):
    ns = 5_000_000_000 + 10_000_000 * k
    late = ns + (2 + k % 3) * 1_000_000
    command = {"header": {"stamp": stamp(ns), "frame_id": "base_link"}, "twist": twist(k)}
    return [("/odom", ODOM, odometry(k, ns), late),
            ("/joint_states", JS, joints(k, ns), late + 1000),
            ("/cmd_vel", TWS, command, late + 2000)]


def odometry_only(topics):
    """Message k of each of `topics` ({topic: message k at ns}), every 20 ms from 2 s."""
    def messages(k):
        ns = 2_000_000_000 + 20_000_000 * k
        return [(topic, ODOM, message(k, ns), ns) for topic, message in topics.items()]
    return messages


def unknown(k):
    ns = 1_000_000_000 * (k + 1)
    return [("/chatter", "std_msgs/msg/String", {"data": f"hello {k}"}, ns),
            ("/imu_temp", "std_msgs/msg/Float64", {"data": 20.0 + k}, ns)]


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    write_bag(out / "robot.mcap",
              {ODOM: ODOMETRY, JS: JOINT_STATE, F64A: FLOAT64_MULTI_ARRAY, TW: TWIST_TOP},
              150, robot)
    write_bag(out / "stamped.mcap", {ODOM: ODOMETRY, JS: JOINT_STATE, TWS: TWIST_STAMPED},
              120, stamped)
    write_bag(out / "two_odom.mcap", {ODOM: ODOMETRY}, 100,
              odometry_only({"/odom": odometry,
                             "/odom_filtered": lambda k, ns: odometry(k, ns, 1.0)}))
    write_bag(out / "unknown.mcap",
              {"std_msgs/msg/String": "string data\n", "std_msgs/msg/Float64": "float64 data\n"},
              5, unknown)
    write_bag(out / "nan_odom.mcap", {ODOM: ODOMETRY}, 100, odometry_only({"/odom": nan_at_42}))
