"""Times a run from Python against the `wmr` program and a law written in Python against the
same law in Rust (PERFORMANCE.md quotes the figures). `python python/examples/overhead.py
[WMR_BIN]`; every figure is the best of a few repetitions, interleaved."""

import subprocess
import sys
import time

import wmr

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from notebook import ComputedTorque  # noqa: E402


class Constant:
    """The cheapest law: the same torques at every step (the adapter's own cost)."""

    def control(self, t, nu, nu_c, nu_c_dot):
        return 0.1, 0.1


def best(f, repeat=7):
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        f()
        times.append(time.perf_counter() - started)
    return min(times)


def main(wmr_bin: str) -> None:
    paper = wmr.Scenario.builtin("paper-asmdc")
    steps = len(wmr.run(paper).trace["t"])
    rust_ct = paper.copy()
    rust_ct["dynamic"] = {"type": "computed_torque", "kp": [10.0, 10.0], "ki": [25.0, 25.0]}
    loose = paper.copy()
    loose["sim.max_position_error"] = 1e6
    figures = {
        "wmr.run(paper-asmdc), trace into numpy": best(lambda: wmr.run(paper)),
        "`wmr run paper-asmdc --no-trace`, whole process": best(
            lambda: subprocess.run([wmr_bin, "run", "paper-asmdc", "--no-trace", "--out",
                                    "/tmp/wmr-overhead"], check=True, capture_output=True)),
        "`wmr run paper-asmdc`, whole process, trace.csv": best(
            lambda: subprocess.run([wmr_bin, "run", "paper-asmdc", "--out", "/tmp/wmr-overhead"],
                                   check=True, capture_output=True)),
        "computed torque in Rust": best(lambda: wmr.run(rust_ct)),
        "computed torque in Python": best(
            lambda: wmr.run(paper, dynamic=ComputedTorque(10.0, 25.0))),
        "Rust ASMDC, no divergence bound": best(lambda: wmr.run(loose)),
        "constant torques in Python, no divergence bound": best(
            lambda: wmr.run(loose, dynamic=Constant())),
    }
    for name, seconds in figures.items():
        print(f"{name:<52} {seconds * 1e3:8.1f} ms")
    per_step = (figures["computed torque in Python"] - figures["computed torque in Rust"]) / steps
    floor = (figures["constant torques in Python, no divergence bound"]
             - figures["Rust ASMDC, no divergence bound"]) / steps
    print(f"Python computed torque, extra per step: {per_step * 1e6:.2f} us ({steps} steps)")
    print(f"a constant Python law, extra per step:  {floor * 1e6:.2f} us")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "target/release/wmr")
