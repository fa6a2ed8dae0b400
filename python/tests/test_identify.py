"""`wmr.identify`: a log of `wmr.run`'s trace (the paper robot, true mass 6 kg and inertia
5 kg m^2, velocity noise added here) identifies them within 2%, given as numpy arrays, a
DataFrame, a 2-D array, a CSV file (with and without a column map) and an MCAP file written
by an independent writer (Python's `mcap-ros2-support`); refusals name the argument."""

import json
import math

import numpy as np
import pandas
import pytest
import wmr

TRUTH = {"mass": 6.0, "inertia": 5.0}
SIGNALS = ["t", "v", "w", "tau_r", "tau_l"]


@pytest.fixture(scope="module")
def log() -> dict[str, np.ndarray]:
    """20 s of the paper robot without the disturbance (`wmr.run`'s trace: the true v, w and
    the torques), v and w with seeded white noise (5 mm/s, 0.01 rad/s) as a sensor adds."""
    s = wmr.Scenario.builtin("paper-asmdc")
    s["disturbances"] = []
    s["sim.t_end"] = 20.0
    s["windows"] = []
    trace = wmr.run(s).trace
    rng = np.random.default_rng(22)
    out = {name: trace[name].copy() for name in SIGNALS}
    out["v"] += rng.normal(0.0, 5e-3, out["v"].size)
    out["w"] += rng.normal(0.0, 1e-2, out["w"].size)
    out["x"], out["y"], out["phi"] = trace["x"], trace["y"], trace["phi"]
    return out


@pytest.fixture(scope="module")
def arrays(log) -> wmr.Identification:
    return wmr.identify({k: log[k] for k in SIGNALS})


def estimates(ident: wmr.Identification) -> dict[str, float]:
    return {p["name"]: p["estimate"] for p in ident.report["parameters"]}


def test_numpy_arrays_identify_mass_and_inertia_within_2_percent(arrays):
    got = estimates(arrays)
    for name, truth in TRUTH.items():
        assert abs(got[name] - truth) / truth < 0.02, (name, got[name])
    frame = arrays.to_pandas()
    assert list(frame.columns) == ["estimate", "std_error", "low", "high", "unit"]
    assert list(frame.index) == [p["name"] for p in arrays.report["parameters"]]
    for name in TRUTH:
        row = frame.loc[name]
        assert row["estimate"] == got[name]
        assert row["low"] < row["estimate"] < row["high"]
        assert row["std_error"] > 0
    assert frame.loc["mass", "unit"] == "kg"
    assert arrays.report["model"] == "rigid"
    assert arrays.report["confidence"] == 0.95


def test_the_identified_scenario_believes_the_estimates(arrays):
    got = estimates(arrays)
    s = arrays.scenario
    for name in TRUTH:
        assert s[f"plant.nominal.{name}"] == got[name]
        assert s[f"plant.actual.{name}"] == got[name]
    # The geometry is the base's, taken as known.
    assert s["plant.nominal.wheel_radius"] == 0.03
    assert wmr.Scenario.from_toml(arrays.toml) == s
    assert s.name == "paper-asmdc-identified"
    # The uncertainty set: the intervals as factors on the estimates.
    for name in TRUTH:
        low, high = arrays.report["uncertainty_set"][name]
        interval = frame_interval(arrays, name)
        assert math.isclose(low * got[name], interval[0], rel_tol=1e-12)
        assert math.isclose(high * got[name], interval[1], rel_tol=1e-12)
        assert s[f"montecarlo.parameters.{name}"] == {"uniform": [low, high]}


def frame_interval(ident: wmr.Identification, name: str) -> list[float]:
    return next(p["interval"] for p in ident.report["parameters"] if p["name"] == name)


def test_fits_are_the_reports_residuals(arrays):
    fits = arrays.fits
    n = fits["t"].size
    assert n > 10000
    for out in ("v", "w"):
        measured, simulated = fits[f"{out}_measured"], fits[f"{out}_simulated"]
        assert measured.size == simulated.size == n
        rms = float(np.sqrt(np.mean((measured - simulated) ** 2)))
        assert math.isclose(rms, arrays.report["residual_rms"][out], rel_tol=1e-9)
    # The noise added was 5 mm/s on v: the model's residual is that noise.
    assert 4e-3 < arrays.report["residual_rms"]["v"] < 6e-3


def test_a_dataframe_and_a_2d_array_give_the_same_estimates(log, arrays):
    frame = pandas.DataFrame({k: log[k] for k in SIGNALS})
    assert estimates(wmr.identify(frame)) == estimates(arrays)
    matrix = np.column_stack([log[k] for k in SIGNALS])
    assert estimates(wmr.identify(matrix, columns=SIGNALS)) == estimates(arrays)


def test_a_csv_path_and_a_column_map_give_the_same_estimates(log, arrays, tmp_path):
    plain = tmp_path / "trace.csv"
    frame = pandas.DataFrame({k: log[k] for k in SIGNALS})
    frame.to_csv(plain, index=False, float_format="%.17g")
    assert estimates(wmr.identify(plain)) == estimates(arrays)
    assert estimates(wmr.identify(str(plain), "paper-asmdc")) == estimates(arrays)
    renamed = tmp_path / "robot.csv"
    names = {"t": "time", "v": "odom_v", "w": "odom_w", "tau_r": "effort_r", "tau_l": "effort_l"}
    frame.rename(columns=names).to_csv(renamed, index=False, float_format="%.17g")
    assert estimates(wmr.identify(renamed, columns=names)) == estimates(arrays)
    text = ",".join(f"{k}={v}" for k, v in names.items())
    assert estimates(wmr.identify(renamed, columns=text)) == estimates(arrays)
    # The same map renames the columns of arrays in memory.
    renamed_arrays = {names[k]: log[k] for k in SIGNALS}
    assert estimates(wmr.identify(renamed_arrays, columns=names)) == estimates(arrays)


SEP = "=" * 80 + "\n"
VECTOR3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
ODOMETRY = (
    "std_msgs/Header header\nstring child_frame_id\n"
    "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n"
    + SEP
    + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    + SEP
    + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
    + SEP
    + "MSG: geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance\n"
    + SEP
    + "MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\n"
    + "geometry_msgs/Quaternion orientation\n"
    + SEP
    + "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n"
    + SEP
    + "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
    + SEP
    + "MSG: geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\n"
    + "float64[36] covariance\n"
    + SEP
    + "MSG: geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"
    + SEP
    + VECTOR3
)
FLOAT64_MULTI_ARRAY = (
    "std_msgs/MultiArrayLayout layout\nfloat64[] data\n"
    + SEP
    + "MSG: std_msgs/MultiArrayLayout\nstd_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n"
    + SEP
    + "MSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride\n"
)


def test_an_mcap_of_ros2_messages_identifies_as_the_arrays(log, arrays, tmp_path):
    """An MCAP written by `mcap-ros2-support` (zstd chunks, CDR): nav_msgs/Odometry on /odom
    and the wheel efforts [right, left] as std_msgs/Float64MultiArray on /wheel_efforts, each
    sample at its time (log_time; the efforts carry no header)."""
    from mcap_ros2.writer import Writer

    path = tmp_path / "robot.mcap"
    with open(path, "wb") as f:
        writer = Writer(f)
        odom = writer.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY)
        effort = writer.register_msgdef("std_msgs/msg/Float64MultiArray", FLOAT64_MULTI_ARRAY)
        layout = {"dim": [{"label": "wheels", "size": 2, "stride": 2}], "data_offset": 0}
        for k in range(log["t"].size):
            ns = 1_000_000 * k  # the trace's t = k ms
            phi = float(log["phi"][k])
            message = {
                "header": {
                    "stamp": {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000},
                    "frame_id": "odom",
                },
                "child_frame_id": "base_link",
                "pose": {
                    "pose": {
                        "position": {"x": float(log["x"][k]), "y": float(log["y"][k]), "z": 0.0},
                        "orientation": {
                            "x": 0.0,
                            "y": 0.0,
                            "z": math.sin(phi / 2),
                            "w": math.cos(phi / 2),
                        },
                    },
                    "covariance": [0.0] * 36,
                },
                "twist": {
                    "twist": {
                        "linear": {"x": float(log["v"][k]), "y": 0.0, "z": 0.0},
                        "angular": {"x": 0.0, "y": 0.0, "z": float(log["w"][k])},
                    },
                    "covariance": [0.0] * 36,
                },
            }
            writer.write_message("/odom", odom, message, log_time=ns, publish_time=ns)
            data = [float(log["tau_r"][k]), float(log["tau_l"][k])]
            writer.write_message(
                "/wheel_efforts",
                effort,
                {"layout": layout, "data": data},
                log_time=ns,
                publish_time=ns,
            )
        writer.finish()
    got = estimates(wmr.identify(path))
    for name, value in estimates(arrays).items():
        assert math.isclose(got[name], value, rel_tol=1e-6, abs_tol=1e-9), name
    for name, truth in TRUTH.items():
        assert abs(got[name] - truth) / truth < 0.02


def refused(call, field: str, *words: str) -> str:
    with pytest.raises(wmr.ConfigError) as e:
        call()
    assert e.value.field == field, str(e.value)
    message = str(e.value)
    assert message.startswith(f"wmr.identify: {field}: "), message
    for w in words:
        assert w in message, (w, message)
    return message


def test_refusals_name_the_argument_the_row_and_the_column(log):
    base = {k: log[k].copy() for k in SIGNALS}
    nan = {k: v.copy() for k, v in base.items()}
    nan["v"][1234] = math.nan
    refused(lambda: wmr.identify(nan), "log", "index 1234", "`v`")
    backwards = {k: v.copy() for k, v in base.items()}
    backwards["t"][500] = backwards["t"][498]
    refused(lambda: wmr.identify(backwards), "log", "index 500", "time")
    no_torque = {k: v for k, v in base.items() if k != "tau_l"}
    refused(lambda: wmr.identify(no_torque), "log", "tau_l")
    short = {k: v[:20] for k, v in base.items()}
    refused(lambda: wmr.identify(short), "log", "20 samples")
    no_time = {k: v for k, v in base.items() if k != "t"}
    refused(lambda: wmr.identify(no_time), "log", "`t`")
    refused(lambda: wmr.identify(base, columns={"v": "odom_v"}), "columns", "odom_v")
    refused(lambda: wmr.identify(base, columns="v"), "columns", "`v`")
    refused(lambda: wmr.identify(base, model="elastic"), "model", "elastic", "rigid")
    refused(lambda: wmr.identify(base, confidence=1.5), "confidence", "1.5")
    refused(lambda: wmr.identify(base, fix="friction"), "fix", "friction", "mass")
    refused(lambda: wmr.identify(np.zeros(10)), "log", "2-D")
    with pytest.raises(TypeError, match="columns"):
        wmr.identify(np.zeros((200, 5)))
    with pytest.raises(TypeError, match="log"):
        wmr.identify(42)
    with pytest.raises(TypeError, match="`v`"):
        wmr.identify({**base, "v": np.array(["a"] * base["t"].size)})
    with pytest.raises(OSError, match="no-such-log.csv"):
        wmr.identify("no-such-log.csv")


def test_a_plant_without_a_model_is_refused_naming_the_scenario(log):
    with pytest.raises(wmr.ConfigError) as e:
        wmr.identify({k: log[k] for k in SIGNALS}, "skid-steer-asmdc")
    assert e.value.field == "scenario"
    assert "skid-steer-asmdc" in str(e.value)


def test_the_report_is_json_of_report_json(arrays):
    assert json.loads(json.dumps(arrays.report)) == arrays.report
    assert set(arrays.report) >= {
        "model",
        "parameters",
        "residual_rms",
        "diagnostics",
        "uncertainty_set",
    }
