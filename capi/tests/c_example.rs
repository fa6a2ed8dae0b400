//! examples/c/paper_loop.c builds with the system C compiler (`CC`, or `cc`) against
//! libwmr_capi.a, runs, shows a refused parameter and a refused NaN measurement (checked from
//! C: code, field, torque held), and prints the four numbers of the framework's own
//! `paper-asmdc` run (position-error RMS and max over 5-10 s and 15-30 s) to 1e-9 relative;
//! a C program steps the odometry and EKF estimators and gets the Rust runtime's estimates
//! bit for bit.
//!
//! Where the static library comes from: `cargo test` builds this package's library with all
//! its crate types (staticlib, cdylib, rlib) before it links this test against the rlib, and
//! rustc writes `libwmr_capi.a` into `<target>/<profile>/deps/`, the folder of this very
//! executable (staticlibs carry no hash in their name). `cargo build` also copies it one
//! folder up; `cargo test` does not, so on a fresh clone only `deps/` has it. The test uses
//! that file, built from the same sources in the same cargo invocation: no nested cargo, no
//! second build, nothing more for `cargo test --workspace --release` to do. Only if neither
//! file exists (the test binary run by another harness) does the test build the library with
//! a nested `cargo build -p wmr-capi --release` on a SEPARATE target directory, since a nested
//! cargo on the same target directory would wait forever on the outer one's lock.
//! `WMR_CAPI_NESTED_BUILD=1` forces that path.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const LIB: &str = "libwmr_capi.a";

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// `<target>/<profile>`: this executable lives in its `deps/`.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    exe.parent()
        .and_then(Path::parent)
        .expect("the test executable sits in <target>/<profile>/deps")
        .to_path_buf()
}

/// A private copy, in `dir`, of the staticlib this `cargo test` built (or one a nested cargo
/// built): another cargo sharing the target directory may rewrite the original meanwhile.
fn staticlib(dir: &Path) -> PathBuf {
    // Found (or built) once for both tests.
    static FOUND: OnceLock<PathBuf> = OnceLock::new();
    let lib = FOUND.get_or_init(find_staticlib);
    let copy = dir.join(LIB);
    std::fs::copy(lib, &copy).unwrap_or_else(|e| panic!("copy {}: {e}", lib.display()));
    copy
}

fn find_staticlib() -> PathBuf {
    if std::env::var_os("WMR_CAPI_NESTED_BUILD").is_none() {
        let dir = profile_dir();
        // deps/ first: rustc's own output for the library unit this test was built with.
        if let Some(lib) = [dir.join("deps").join(LIB), dir.join(LIB)]
            .into_iter()
            .find(|p| p.is_file())
        {
            return lib;
        }
    }
    nested_build()
}

fn nested_build() -> PathBuf {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    // Next to (not inside) the outer build's profile folder, so no lock is shared.
    let target = profile_dir()
        .parent()
        .map(|t| t.join("capi-c-example"))
        .unwrap_or_else(|| std::env::temp_dir().join("wmr-capi-c-example"));
    eprintln!(
        "{LIB} not found next to the test executable; building it with a nested cargo into {}",
        target.display()
    );
    let status = Command::new(&cargo)
        .current_dir(repo_root())
        .args([
            "build",
            "-p",
            "wmr-capi",
            "--release",
            "--lib",
            "--target-dir",
        ])
        .arg(&target)
        .status()
        .unwrap_or_else(|e| panic!("cannot run {cargo:?}: {e}"));
    assert!(
        status.success(),
        "the nested `cargo build -p wmr-capi` failed"
    );
    let lib = target.join("release").join(LIB);
    assert!(lib.exists(), "{} was not built", lib.display());
    lib
}

fn compiler(var: &str, default: &str) -> String {
    let cc = std::env::var(var).unwrap_or_else(|_| default.to_string());
    match Command::new(&cc).arg("--version").output() {
        Ok(o) if o.status.success() => cc,
        _ => panic!(
            "no C compiler: `{cc}` (from ${var}, or `{default}`) does not run; install one \
             (e.g. `apt-get install gcc g++`) or point ${var} at it"
        ),
    }
}

/// The framework's own numbers: `paper-asmdc` run by wmr-core with the metrics observer.
fn framework_numbers() -> Vec<(String, f64, f64)> {
    let scenario = wmr_studies::builtin::builtin("paper-asmdc").expect("a built-in scenario");
    let mut metrics = wmr_core::Metrics::new(&scenario.windows);
    scenario.run(&mut metrics).expect("paper-asmdc runs");
    ["5-10s", "15-30s"]
        .iter()
        .map(|w| {
            let m = metrics.window(w).expect("the paper's windows");
            (w.to_string(), m.position.rms, m.position.max)
        })
        .collect()
}

fn parse_windows(stdout: &str) -> Vec<(String, f64, f64)> {
    stdout
        .lines()
        .filter(|l| l.starts_with("window "))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            assert!(
                f.len() == 6 && f[2] == "rms" && f[4] == "max",
                "unexpected line {l:?}"
            );
            (
                f[1].to_string(),
                f[3].parse().unwrap_or_else(|e| panic!("{l:?}: {e}")),
                f[5].parse().unwrap_or_else(|e| panic!("{l:?}: {e}")),
            )
        })
        .collect()
}

#[test]
fn c_example_reproduces_the_frameworks_paper_asmdc_numbers() {
    let cc = compiler("CC", "cc");
    let root = repo_root();
    let dir = tempfile::tempdir().unwrap();
    let lib = staticlib(dir.path());
    let exe = dir.path().join("paper_loop");
    let out = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-ffp-contract=off",
        ])
        .arg("-I")
        .arg(root.join("capi/include"))
        .arg(root.join("examples/c/paper_loop.c"))
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cc}: {e}"));
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "{cc} does not build examples/c/paper_loop.c cleanly against {}:\n{}",
        lib.display(),
        String::from_utf8_lossy(&out.stderr)
    );

    let run = Command::new(&exe).output().expect("the C example runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "paper_loop failed: {}\n{stdout}",
        String::from_utf8_lossy(&run.stderr)
    );
    // The error path is shown: the refused rho[1] with BuildError's sentence.
    assert!(
        stdout.lines().any(|l| l.starts_with("refused code 1 field rho[1] message `rho[1]`: the adaptation gain rho of eq 24 must be > 0, got -50.0; give a positive value")),
        "{stdout}"
    );

    // A NaN velocity is refused from C with the new code, the field named, the torque held;
    // the numbers below, equal to the framework's, show that it left the state untouched.
    assert!(
        stdout.lines().any(|l| l.starts_with(
            "refused step code 6 field input.nu[0] message `input.nu[0]` is NaN: a step needs \
             finite inputs"
        )),
        "{stdout}"
    );

    let c = parse_windows(&stdout);
    let rust = framework_numbers();
    assert_eq!(
        c.iter().map(|w| &w.0).collect::<Vec<_>>(),
        rust.iter().map(|w| &w.0).collect::<Vec<_>>(),
        "{stdout}"
    );
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
    let mut worst: f64 = 0.0;
    for ((name, c_rms, c_max), (_, r_rms, r_max)) in c.iter().zip(&rust) {
        for (what, cv, rv) in [("rms", c_rms, r_rms), ("max", c_max, r_max)] {
            let e = rel(*cv, *rv);
            eprintln!("window {name} {what}: C {cv:.17e}, Rust {rv:.17e}, relative {e:.3e}");
            assert!(
                e <= 1e-9,
                "window {name} {what}: the C loop gives {cv:e}, the framework {rv:e} \
                 (relative {e:e} > 1e-9)"
            );
            worst = worst.max(e);
        }
    }
    eprintln!("largest relative difference C vs Rust: {worst:e}");
}

#[test]
fn cpp_program_links_and_runs_against_the_staticlib() {
    // The header's extern "C" block (cpp_compat) is what lets C++ link these symbols.
    let cxx = compiler("CXX", "c++");
    let dir = tempfile::tempdir().unwrap();
    let lib = staticlib(dir.path());
    let (src, exe) = (dir.path().join("use.cpp"), dir.path().join("use"));
    std::fs::write(
        &src,
        r#"#include <cstdio>
#include "wmr.h"
int main() {
    const WmrSetup s = {1e-3, 4.0, 3.75, 0.03, 0.15};
    const WmrAsmdcParams p = {5.0, {0.05, 0.05}, {50.0, 50.0}, {0, 0}, {0, 0}, {0, 0}};
    WmrError e;
    WmrDynamic *d = wmr_asmdc_new(&s, &p, &e);
    if (d == nullptr) { std::puts(e.message); return 1; }
    const WmrDynamicInput in = {0.0, {0.0, 0.0}, {0.2, 0.0}, {0.0, 0.0}};
    WmrDynamicOutput out;
    int rc = wmr_dynamic_step(d, &in, &out);
    std::printf("%s %.17g %.17g\n", wmr_dynamic_channel_name(d, 2), out.tau[0], out.tau[1]);
    wmr_dynamic_free(d);
    return rc;
}
"#,
    )
    .unwrap();
    let out = Command::new(&cxx)
        .args(["-std=c++17", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(repo_root().join("capi/include"))
        .arg(&src)
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cxx}: {e}"));
    assert!(
        out.status.success(),
        "a C++ program using capi/include/wmr.h does not build:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("the C++ program runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}");
    // e_c = (0.2, 0), s = e_c, gamma_hat = 0: tau = E0^-1 (beta e_c) = 0.06 * 1.0 per wheel.
    let f: Vec<&str> = stdout.split_whitespace().collect();
    assert_eq!(f[0], "gamma1", "{stdout}");
    let tau: Vec<f64> = f[1..].iter().map(|x| x.parse().unwrap()).collect();
    assert!(
        (tau[0] - 0.06).abs() < 1e-15 && (tau[1] - 0.06).abs() < 1e-15,
        "{stdout}"
    );
}

/// A C program's estimator loop: the EKF and odometry with the gyro, stepped from C over a
/// polynomial sequence (no transcendental on the C side, so both languages compute the same
/// inputs), equal bit for bit to the Rust runtime on the same sequence; a NaN gyro refused
/// from C with its code and field, the estimate held.
#[test]
fn c_program_steps_the_estimators_like_rust() {
    use wmr_controllers::{Ekf, Estimator, Geometry, Measurements, Odometry, Pose, PoseFix, Vec2};
    let cc = compiler("CC", "cc");
    let dir = tempfile::tempdir().unwrap();
    let lib = staticlib(dir.path());
    let (src, exe) = (dir.path().join("est.c"), dir.path().join("est"));
    std::fs::write(
        &src,
        r#"#include <stdio.h>
#include "wmr.h"
static WmrMeasurements sample(int k) {
    WmrMeasurements m = {0};
    double t = 0.01 * k;
    m.has_wheel_angles = 1;
    m.wheel_angles[0] = 10.0 * t + 0.5 * t * t;
    m.wheel_angles[1] = 10.0 * t - 0.25 * t * t;
    m.has_gyro = 1;
    m.gyro = 0.075 * t;
    if (k % 10 == 9) {
        m.has_pose_fix = 1;
        m.pose_fix.x = 0.3 * t; m.pose_fix.y = 0.01 * t; m.pose_fix.phi = 0.04 * t * t;
        m.pose_fix_age = 0.02;
    }
    return m;
}
int main(void) {
    const WmrEstimatorSetup s = {0.01, 0.03, 0.15, {0.0, 0.0, 0.0}, {0.0, 0.0}};
    const WmrOdometryParams o = {1};
    const WmrEkfParams p = {0.0017716927, 0.01, 1e-3, {0.01, 0.01, 0.02}, {1.0, 2.0},
                            {0.01, 0.01, 0.01, 0.05, 0.05, 0.01}, {0.005, 0.01}};
    WmrError err;
    WmrEstimator *est[2] = {wmr_odometry_new(&s, &o, &err), wmr_ekf_new(&s, &p, &err)};
    if (!est[0] || !est[1]) { puts(err.message); return 1; }
    for (int i = 0; i < 2; i++) {
        WmrEstimate e = {0};
        for (int k = 0; k < 300; k++) {
            WmrMeasurements m = sample(k);
            if (wmr_estimator_step(est[i], 0.01 * k, &m, &e) != WMR_OK) return 2;
        }
        printf("estimate %d %.17g %.17g %.17g %.17g %.17g %.17g\n", i, e.pose.x, e.pose.y,
               e.pose.phi, e.nu[0], e.nu[1], e.pose_covariance[0][0]);
        WmrMeasurements bad = sample(300);
        bad.gyro = 0.0 / 0.0;
        WmrEstimate held = e;
        int rc = wmr_estimator_step(est[i], 3.0, &bad, &e);
        wmr_estimator_step_error(est[i], &err);
        printf("refused %d code %d field %s held %d\n", i, rc, err.field,
               e.pose.x == held.pose.x);
        wmr_estimator_free(est[i]);
    }
    return 0;
}
"#,
    )
    .unwrap();
    let out = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-ffp-contract=off",
            "-I",
        ])
        .arg(repo_root().join("capi/include"))
        .arg(&src)
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cc}: {e}"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe)
        .output()
        .expect("the C estimator program runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}");

    // The same sequence in Rust, on the runtime directly.
    let sample = |k: usize| {
        let t = 0.01 * k as f64;
        Measurements {
            state: None,
            wheel_angles: Some(Vec2::new(10.0 * t + 0.5 * t * t, 10.0 * t - 0.25 * t * t)),
            gyro: Some(0.075 * t),
            pose_fix: (k % 10 == 9).then(|| PoseFix {
                pose: Pose::new(0.3 * t, 0.01 * t, 0.04 * t * t),
                age: 0.02,
            }),
        }
    };
    let g = Geometry {
        wheel_radius: 0.03,
        half_track: 0.15,
    };
    let (p0, v0) = (Pose::default(), Vec2::zeros());
    let ekf = Ekf {
        encoder_std: 0.0017716927,
        ..Ekf::default()
    };
    let mut rust: [Box<dyn Estimator>; 2] = [
        Box::new(Odometry { use_gyro: true }.build(0.01, g, p0, v0).unwrap()),
        Box::new(ekf.build(0.01, g, p0, v0).unwrap()),
    ];
    for (i, r) in rust.iter_mut().enumerate() {
        let mut e = r.estimate(0.0, &sample(0));
        for k in 1..300 {
            e = r.estimate(0.01 * k as f64, &sample(k));
        }
        let c00 = e.pose_covariance.map_or(0.0, |c| c[0][0]);
        let want = format!(
            "estimate {i} {:?} {:?} {:?} {:?} {:?} {:?}",
            e.pose.x, e.pose.y, e.pose.phi, e.nu[0], e.nu[1], c00
        );
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("estimate {i} ")))
            .unwrap_or_else(|| panic!("{stdout}"));
        let got: Vec<f64> = line
            .split_whitespace()
            .skip(2)
            .map(|x| x.parse().unwrap())
            .collect();
        let want: Vec<f64> = want
            .split_whitespace()
            .skip(2)
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(got, want, "estimator {i}: C {line:?}");
        assert!(got[0] > 0.5, "it drove about 0.9 m: {got:?}");
        assert!(
            stdout.contains(&format!(
                "refused {i} code 6 field measurements.gyro held 1"
            )),
            "{stdout}"
        );
    }
}
