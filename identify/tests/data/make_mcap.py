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
- stamped.mcap: /odom and /joint_states (with efforts) only, 120 messages, header stamps
  5 s + 10 ms k, log_time 2, 3 or 4 ms later (k mod 3): the stamps must be the time.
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


def robot(path):
    with open(path, "wb") as f:
        w = Writer(f)
        s_odom = w.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY)
        s_js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE)
        s_eff = w.register_msgdef("std_msgs/msg/Float64MultiArray", FLOAT64_MULTI_ARRAY)
        s_tw = w.register_msgdef("geometry_msgs/msg/Twist", TWIST_TOP)
        for k in range(150):
            ns = 1_000_000_000 + 20_000_000 * k
            w.write_message("/odom", s_odom, odometry(k, ns), log_time=ns, sequence=k)
            w.write_message("/joint_states", s_js, joints(k, ns), log_time=ns, sequence=k)
            right, left = value_efforts(k)
            layout = {"dim": [{"label": "wheels", "size": 2, "stride": 2}], "data_offset": 0}
            w.write_message("/wheel_efforts", s_eff, {"layout": layout, "data": [right, left]},
                            log_time=ns, sequence=k)
            lin, ang = value_twist(k)
            w.write_message("/cmd_vel", s_tw,
                            {"linear": {"x": lin, "y": 0.0, "z": 0.0},
                             "angular": {"x": 0.0, "y": 0.0, "z": ang}},
                            log_time=ns, sequence=k)
        w.finish()


def stamped(path):
    with open(path, "wb") as f:
        w = Writer(f)
        s_odom = w.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY)
        s_js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE)
        for k in range(120):
            ns = 5_000_000_000 + 10_000_000 * k
            late = ns + (2 + k % 3) * 1_000_000
            w.write_message("/odom", s_odom, odometry(k, ns), log_time=late, sequence=k)
            w.write_message("/joint_states", s_js, joints(k, ns), log_time=late + 1000,
                            sequence=k)
        w.finish()


def two_odom(path):
    with open(path, "wb") as f:
        w = Writer(f)
        s_odom = w.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY)
        for k in range(100):
            ns = 2_000_000_000 + 20_000_000 * k
            w.write_message("/odom", s_odom, odometry(k, ns), log_time=ns)
            w.write_message("/odom_filtered", s_odom, odometry(k, ns, shift=1.0), log_time=ns)
        w.finish()


def unknown(path):
    with open(path, "wb") as f:
        w = Writer(f)
        s_str = w.register_msgdef("std_msgs/msg/String", "string data\n")
        s_f = w.register_msgdef("std_msgs/msg/Float64", "float64 data\n")
        for k in range(5):
            ns = 1_000_000_000 * (k + 1)
            w.write_message("/chatter", s_str, {"data": f"hello {k}"}, log_time=ns)
            w.write_message("/imu_temp", s_f, {"data": 20.0 + k}, log_time=ns)
        w.finish()


def nan_odom(path):
    with open(path, "wb") as f:
        w = Writer(f)
        s_odom = w.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY)
        for k in range(100):
            ns = 1_000_000_000 + 20_000_000 * k
            msg = odometry(k, ns)
            if k == 42:
                msg["twist"]["twist"]["linear"]["x"] = math.nan
            w.write_message("/odom", s_odom, msg, log_time=ns)
        w.finish()


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    robot(out / "robot.mcap")
    stamped(out / "stamped.mcap")
    two_odom(out / "two_odom.mcap")
    unknown(out / "unknown.mcap")
    nan_odom(out / "nan_odom.mcap")
