"""A notebook session as a script: the paper's ASMDC run plotted with matplotlib, a Monte Carlo
histogram, and a law written in Python (computed torque) compared against ASMDC on the same
scenario. Run it with `python python/examples/notebook.py [OUT_DIR]` (default: out/notebook);
it writes two PNG figures and prints the comparison."""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import wmr  # noqa: E402


class ComputedTorque:
    """tau = E0^-1 (nu_c' + kp e_c + ki z), z' = e_c: computed torque with integral action."""

    def __init__(self, kp: float, ki: float):
        self.kp, self.ki = kp, ki

    def build(self, setup):
        self.h = setup.control_period
        self.m = setup.e0_inv.tolist()
        self.z = [0.0, 0.0]

    def control(self, t, nu, nu_c, nu_c_dot):
        e = [nu_c[i] - nu[i] for i in range(2)]
        a = [nu_c_dot[i] + self.kp * e[i] + self.ki * self.z[i] for i in range(2)]
        self.z = [self.z[i] + self.h * e[i] for i in range(2)]
        m = self.m
        return m[0][0] * a[0] + m[0][1] * a[1], m[1][0] * a[0] + m[1][1] * a[1]


def main(out: pathlib.Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    paper = wmr.Scenario.builtin("paper-asmdc")

    asmdc = wmr.run(paper)
    mine = wmr.run(paper, dynamic=ComputedTorque(kp=10.0, ki=25.0))
    fig, (path, err) = plt.subplots(1, 2, figsize=(11, 4))
    path.plot(asmdc.trace["xr"], asmdc.trace["yr"], "k--", label="reference")
    path.plot(asmdc.trace["x"], asmdc.trace["y"], label="ASMDC (Rust)")
    path.plot(mine.trace["x"], mine.trace["y"], label="computed torque (Python)")
    path.set(xlabel="x (m)", ylabel="y (m)", title="paths")
    path.legend()
    for run, label in [(asmdc, "ASMDC"), (mine, "computed torque")]:
        t = run.trace["t"]
        err.semilogy(t, (run.trace["e1"] ** 2 + run.trace["e2"] ** 2) ** 0.5, label=label)
    err.set(xlabel="t (s)", ylabel="position error (m)", title="tracking error")
    err.legend()
    fig.tight_layout()
    fig.savefig(out / "paper.png", dpi=100)

    mc = wmr.montecarlo(paper, runs=40, seed=1)
    post = mc.runs["post_max_position"][mc.runs["status"] == "complete"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(post * 1e3, bins=15)
    ax.axvline(mc.summary["threshold"] * 1e3, color="k", linestyle="--", label="threshold")
    ax.set(xlabel="max position error after the transient (mm)", ylabel="runs",
           title=f"{mc.summary['runs']} Monte Carlo runs of paper-asmdc")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "montecarlo.png", dpi=100)

    df = mc.to_pandas()
    print(df[["run", "status", "post_max_position"]].head())
    print(f"P(success) = {mc.summary['success_probability']:.3f}, 95% CI {mc.summary['ci95']}")
    for run, label in [(asmdc, "ASMDC (Rust)"), (mine, "computed torque (Python)")]:
        w = next(w for w in run.metrics["windows"] if w["name"] == "15-30s")
        print(f"{label:<26} {w['name']}: RMS position error {w['position']['rms'] * 1e3:.3f} mm, "
              f"torque TV {w['applied']['tv']:.2f}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/notebook"))
