"""``wmr.Estimator``: a scenario's ``[estimator]`` stepped from Python is the simulator's own
estimator: a Python loop over a run's encoder readings (the trace's true wheel angles,
floored to whole counts as the ``encoders`` sensor does) gives the run's ``x_hat`` ...
``w_hat`` columns bit for bit; the EKF's covariance is a symmetric positive 3x3 that a pose
fix shrinks; reset starts over; bad measurements and a scenario without an estimator are
refused by name."""

import math

import pytest

import wmr


def quantize(theta: float, counts: int = 1024) -> float:
    """The angle of the whole counts below ``theta`` (the encoders' rule, written again)."""
    q = 2.0 * math.pi / counts
    n = math.floor(theta / q)
    if n * q > theta:
        n -= 1
    if (n + 1) * q <= theta:
        n += 1
    return n * q


def with_odometry(t_end: float = 1.0) -> wmr.Scenario:
    s = wmr.Scenario.builtin("realistic-asmdc")
    s["sim.t_end"] = t_end
    s["windows"] = []
    s["montecarlo.transient"] = 0.5
    # The sensors stay (the Monte Carlo set names them); odometry reads the encoders only.
    assert s["sensors"][0] == {"type": "encoders", "counts_per_revolution": 1024}
    s["estimator"] = {"type": "odometry"}
    return s


def test_a_python_loop_reproduces_the_runs_estimate_bit_for_bit():
    s = with_odometry()
    tr = wmr.run(s).trace
    e = wmr.Estimator(s)
    for pass_ in range(2):
        for k, t in enumerate(tr["t"]):
            angles = (quantize(tr["theta_r"][k]), quantize(tr["theta_l"][k]))
            (x, y, phi), (v, w) = e.step(float(t), wheel_angles=angles)
            got = (x, y, phi, v, w)
            want = tuple(float(tr[c][k]) for c in ("x_hat", "y_hat", "phi_hat", "v_hat", "w_hat"))
            assert got == want, (pass_, k, got, want)
        assert e.pose_covariance is None
        e.reset()
    # Not a frozen estimate: the robot drove.
    assert math.hypot(tr["x_hat"][-1] - 0.3, tr["y_hat"][-1] - 0.5) > 0.01


def test_the_ekf_keeps_a_covariance_that_a_fix_shrinks():
    s = wmr.Scenario.builtin("realistic-asmdc")
    e = wmr.Estimator(s)
    h = 0.001
    (x0, y0, _), _ = e.step(0.0, wheel_angles=(0.0, 0.0), gyro=0.0)
    for k in range(1, 200):
        e.step(k * h, wheel_angles=(0.0, 0.0), gyro=0.0)
    before = e.pose_covariance
    assert len(before) == 3 and all(len(r) == 3 for r in before)
    assert all(before[i][j] == before[j][i] for i in range(3) for j in range(3))
    assert all(before[i][i] > 0 for i in range(3))
    e.step(0.2, wheel_angles=(0.0, 0.0), gyro=0.0, pose_fix=(x0, y0, 0.6658), pose_fix_age=0.02)
    after = e.pose_covariance
    assert all(after[i][i] < before[i][i] for i in range(3)), (before, after)
    e.reset()
    assert e.pose_covariance is None


def test_a_scenario_without_an_estimator_is_refused_with_the_fix():
    with pytest.raises(ValueError, match=r"no \[estimator\].*s\[\"estimator\"\]") as info:
        wmr.Estimator(wmr.Scenario.builtin("paper-asmdc"))
    assert info.value.field == "estimator"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"t": math.nan}, "t"),
        ({"wheel_angles": (0.0, math.inf)}, "wheel_angles"),
        ({"gyro": -math.inf}, "gyro"),
        ({"pose_fix": (0.0, math.nan, 0.0)}, "pose_fix"),
        ({"pose_fix": (0.0, 0.0, 0.0), "pose_fix_age": -0.01}, "pose_fix_age"),
        ({"pose_fix": (0.0, 0.0, 0.0), "pose_fix_age": math.nan}, "pose_fix_age"),
        ({"state": ((0.0, 0.0, 0.0), (math.nan, 0.0))}, "state"),
    ],
)
def test_a_bad_measurement_is_refused_by_name_and_changes_nothing(kwargs, field):
    s = wmr.Scenario.builtin("realistic-asmdc")
    a, b = wmr.Estimator(s), wmr.Estimator(s)
    good = {"wheel_angles": (0.01, 0.02), "gyro": 0.1}
    a.step(0.0, **good)
    b.step(0.0, **good)
    args = {"t": 0.001, **kwargs}
    with pytest.raises(wmr.ConfigError) as info:
        a.step(args.pop("t"), **args)
    assert info.value.field == field
    assert "refused" in str(info.value)
    assert a.step(0.001, **good) == b.step(0.001, **good)
    assert a.pose_covariance == b.pose_covariance


def test_the_guides_estimator_example_runs_as_written():
    from pathlib import Path

    text = (Path(__file__).parents[2] / "docs" / "python.md").read_text()
    section = text[text.index("**An estimator from Python.**") :]
    start = section.index("```python\n") + 10
    example = section[start : section.index("```\n", start)]
    scope: dict = {"wmr": wmr}
    exec(example, scope)
    assert scope["est"].pose_covariance is None  # after its reset
    assert scope["phi"] == 0.6658
