"""Laws written in Python: re-implementations of the paper's backstepping (eq 7) and SMDC with
the atan boundary layer (eqs 21-23), written here from the equations, reproduce the Rust
laws' trace; a law's exception stops the run and re-raises with the time of the step."""

import math

import numpy as np
import pytest

import wmr


class Backstepping:
    """Eq 7 and its derivative."""

    def __init__(self, k1, k2, k3):
        self.k1, self.k2, self.k3 = k1, k2, k3

    def command(self, t, pose, nu, ref, error):
        e1, e2, e3 = error
        (_, _, _), (vr, wr), (vr_dot, wr_dot) = ref
        v, w = nu
        s3, c3 = math.sin(e3), math.cos(e3)
        e1_dot = -v + w * e2 + vr * c3
        e2_dot = -w * e1 + vr * s3
        e3_dot = wr - w
        nu_c = (vr * c3 + self.k1 * e1, wr + self.k2 * vr * e2 + self.k3 * vr * s3)
        nu_c_dot = (
            vr_dot * c3 - vr * s3 * e3_dot + self.k1 * e1_dot,
            wr_dot
            + self.k2 * (vr_dot * e2 + vr * e2_dot)
            + self.k3 * (vr_dot * s3 + vr * c3 * e3_dot),
        )
        return nu_c, nu_c_dot


class SmdcAtan:
    """s = e_c + beta z, z' = e_c; tau = E0^-1 (nu_c' + beta e_c + K (2/pi) atan(s / eps))."""

    def __init__(self, beta, k, eps):
        self.beta, self.k, self.eps = beta, k, eps

    def build(self, setup):
        self.h = setup.control_period
        self.m = setup.e0_inv.tolist()
        self.z = [0.0, 0.0]

    def control(self, t, nu, nu_c, nu_c_dot):
        e = [nu_c[0] - nu[0], nu_c[1] - nu[1]]
        a = []
        for i in range(2):
            s = e[i] + self.z[i] * self.beta
            o = 2.0 / math.pi * math.atan(s / self.eps[i])
            a.append(nu_c_dot[i] + e[i] * self.beta + self.k[i] * o)
        self.z = [self.z[i] + e[i] * self.h for i in range(2)]
        m = self.m
        return m[0][0] * a[0] + m[0][1] * a[1], m[1][0] * a[0] + m[1][1] * a[1]


def assert_same_motion(got, rust):
    """Every column the Python run traces (the laws' channels aside) equals the Rust run's."""
    assert len(got.trace["t"]) == len(rust.trace["t"]) == 30001
    for name, column in got.trace.items():
        scale = max(1.0, float(np.max(np.abs(rust.trace[name]))))
        assert np.max(np.abs(column - rust.trace[name])) <= 1e-12 * scale, name


def test_python_backstepping_reproduces_the_rust_law():
    s = wmr.Scenario.builtin("paper-smdc-atan")
    k = s["kinematic"]
    law = Backstepping(k["k1"], k["k2"], k["k3"])
    got = wmr.run(s, kinematic=law)
    assert got.status == "complete"
    assert "L1" not in got.trace
    assert_same_motion(got, wmr.run(s))


def test_python_smdc_reproduces_the_rust_law():
    s = wmr.Scenario.builtin("paper-smdc-atan")
    d = s["dynamic"]
    law = SmdcAtan(d["beta"], d["k"], d["switching"]["eps"])
    got = wmr.run(s, dynamic=law)
    assert_same_motion(got, wmr.run(s))
    assert got.metrics["windows"][1]["position"]["rms"] == pytest.approx(
        wmr.run(s).metrics["windows"][1]["position"]["rms"], rel=1e-9
    )


def test_both_laws_in_python_reproduce_the_rust_cascade():
    s = wmr.Scenario.builtin("paper-smdc-atan")
    k, d = s["kinematic"], s["dynamic"]
    got = wmr.run(
        s,
        kinematic=Backstepping(k["k1"], k["k2"], k["k3"]),
        dynamic=SmdcAtan(d["beta"], d["k"], d["switching"]["eps"]),
    )
    assert_same_motion(got, wmr.run(s))


def test_build_sees_the_nominal_model_of_eq_11():
    seen = {}

    class Spy(SmdcAtan):
        def build(self, setup):
            seen["setup"] = setup
            super().build(setup)

    s = wmr.Scenario.builtin("paper-smdc-atan")
    s["sim.t_end"] = 0.01
    s["windows"] = []
    wmr.run(s, dynamic=Spy(5.0, [2.0, 2.0], [0.05, 0.05]))
    setup = seen["setup"]
    m, inertia, r, b = 4.0, 3.75, 0.03, 0.15  # the paper's nominal parameters
    e0 = np.array([[1 / m, 1 / m], [b / inertia, -b / inertia]]) / r
    assert setup.control_period == 1e-3
    assert setup.input == "torque"
    assert setup.e0.shape == (2, 2)
    np.testing.assert_allclose(setup.e0, e0, rtol=1e-15)
    np.testing.assert_allclose(setup.e0_inv @ e0, np.eye(2), atol=1e-12)


def test_an_exception_in_a_law_stops_the_run_and_names_the_time():
    calls = []

    class Fails:
        def control(self, t, nu, nu_c, nu_c_dot):
            calls.append(t)
            if t >= 0.25:
                raise ZeroDivisionError("the law's own error")
            return 0.0, 0.0

    s = wmr.Scenario.builtin("paper-smdc")
    with pytest.raises(ZeroDivisionError, match="the law's own error") as info:
        wmr.run(s, dynamic=Fails())
    assert any("t = 0.25 s" in n and "dynamic" in n for n in info.value.__notes__)
    assert len(calls) == 251  # t = 0, 0.001, ..., 0.25: no call after the failure


def test_a_kinematic_law_returning_the_wrong_shape_is_a_type_error_with_the_time():
    class Wrong:
        def command(self, t, pose, nu, ref, error):
            return 1.0, 2.0

    with pytest.raises(TypeError, match="nu_c") as info:
        wmr.run(wmr.Scenario.builtin("paper-smdc"), kinematic=Wrong())
    assert any("t = 0 s" in n for n in info.value.__notes__)


def test_an_object_without_the_method_is_refused_before_the_run():
    with pytest.raises(TypeError, match="control"):
        wmr.run(wmr.Scenario.builtin("paper-smdc"), dynamic=object())
