//! The sampled-control simulator against closed forms and invariants, and plug-ins defined
//! outside the workspace's crates (here, in this test crate) run from a scenario file.

use serde::{Deserialize, Serialize};
use wmr::controllers::Asmdc;
use wmr::error::ConfigError;
use wmr::studies::builtin;
use wmr::{
    Channels, DynamicController, DynamicInput, DynamicLaw, DynamicOutput, Harmonic, Level,
    RunError, Scenario, Setup, SimError, Trace, Vec2,
};

#[path = "support/constant_command.rs"]
mod constant_command;

/// A user's dynamic law: constant wheel torques, NaN from `nan_after` on.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct ConstantTorque {
    tau: [f64; 2],
    nan_after: f64,
}

impl DynamicController for ConstantTorque {
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let k = if input.t >= self.nan_after {
            f64::NAN
        } else {
            1.0
        };
        DynamicOutput {
            u: Vec2::from(self.tau) * k,
            channels: Channels::NONE,
        }
    }
}

#[typetag::serde(name = "constant_torque")]
impl DynamicLaw for ConstantTorque {
    fn build(&self, _setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
        Ok(Box::new(self.clone()))
    }
}

/// A faulty user law: its number of diagnostic channels changes during the run.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Fickle {}

impl DynamicController for Fickle {
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let channels = if input.t < 0.5 {
            Channels::new(&["a"], [1.0])
        } else {
            Channels::new(&["a", "b"], [1.0, 2.0])
        };
        DynamicOutput {
            u: Vec2::zeros(),
            channels,
        }
    }
}

#[typetag::serde(name = "fickle")]
impl DynamicLaw for Fickle {
    fn build(&self, _setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
        Ok(Box::new(self.clone()))
    }
}

fn from_file(
    plant: &str,
    kinematic: &str,
    dynamic: &str,
    t_end: f64,
    dt: f64,
    every: u32,
) -> Scenario {
    let text = format!(
        "name = \"user\"\n[sim]\nt_end = {t_end}\ndt = {dt}\ncontrol_every = {every}\nmax_position_error = 100.0\n\
         [plant]\n{plant}\n[reference]\ntype = \"line\"\nstart = [0.0, 0.0]\nheading = 0.0\nspeed = 0.1\n\
         [kinematic]\n{kinematic}\n[dynamic]\n{dynamic}\n"
    );
    Scenario::from_toml(&text, "user.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn trace(s: &Scenario) -> (Trace, Result<wmr::RunInfo, RunError>) {
    let mut t = Trace::new();
    let r = s.run(&mut t);
    (t, r)
}

#[test]
fn unicycle_under_a_constant_command_draws_the_exact_arc() {
    let s = from_file(
        "type = \"unicycle\"",
        "type = \"constant_command\"\nv = 0.5\nw = 0.25",
        "type = \"passthrough\"",
        8.0,
        0.01,
        5,
    );
    let (t, r) = trace(&s);
    r.unwrap();
    assert_eq!(
        t.len(),
        161,
        "8 s at a 50 ms control period: samples k = 0..160"
    );
    let last = t.row(t.len() - 1);
    let (radius, th): (f64, f64) = (0.5 / 0.25, 0.25 * 8.0);
    assert!((last[0] - 8.0).abs() < 1e-12);
    assert!(
        (last[1] - radius * th.sin()).abs() < 1e-9,
        "x = {}",
        last[1]
    );
    assert!(
        (last[2] - radius * (1.0 - th.cos())).abs() < 1e-9,
        "y = {}",
        last[2]
    );
    assert!((last[3] - th).abs() < 1e-12, "phi = {}", last[3]);
}

#[test]
fn constant_torque_from_rest_gives_the_closed_form_motion() {
    // Equal torques: v(t) = 2 tau t / (r m), x(t) = tau t^2 / (r m); RK4 is exact on these
    // polynomials.
    let plant = "type = \"differential_drive\"\n[plant.nominal]\nmass = 4.0\ninertia = 3.75\nwheel_radius = 0.03\nhalf_track = 0.15\n\
                 [plant.actual]\nmass = 6.0\ninertia = 5.0\nwheel_radius = 0.03\nhalf_track = 0.15";
    let s = from_file(
        plant,
        "type = \"backstepping\"\nk1 = 1.0\nk2 = 1.0\nk3 = 1.0",
        "type = \"constant_torque\"\ntau = [0.09, 0.09]\nnan_after = 1e9",
        2.0,
        0.001,
        1,
    );
    let (t, r) = trace(&s);
    r.unwrap();
    let last = t.row(t.len() - 1);
    let rm = 0.03 * 6.0;
    assert!(
        (last[10] - 2.0 * 0.09 * 2.0 / rm).abs() < 1e-12,
        "v = {}",
        last[10]
    );
    assert!((last[1] - 0.09 * 4.0 / rm).abs() < 1e-12, "x = {}", last[1]);
    assert_eq!(last[11], 0.0, "no turning");
}

#[test]
fn non_finite_output_stops_the_run_naming_time_and_quantity_and_keeps_the_trace() {
    let s = from_file(
        "type = \"differential_drive\"\n[plant.nominal]\nmass = 4.0\ninertia = 3.75\nwheel_radius = 0.03\nhalf_track = 0.15\n[plant.actual]\nmass = 4.0\ninertia = 3.75\nwheel_radius = 0.03\nhalf_track = 0.15",
        "type = \"backstepping\"\nk1 = 1.0\nk2 = 1.0\nk3 = 1.0",
        "type = \"constant_torque\"\ntau = [0.01, 0.0]\nnan_after = 0.5",
        2.0,
        0.001,
        1,
    );
    let (t, r) = trace(&s);
    match r {
        Err(RunError::Diverged(SimError::NonFinite {
            t: at, quantity, ..
        })) => {
            assert_eq!(at, 0.5);
            assert_eq!(quantity, "u[0]");
        }
        other => panic!("expected a non-finite stop, got {other:?}"),
    }
    assert_eq!(
        t.len(),
        501,
        "rows up to and including the offending sample"
    );
}

#[test]
fn leaving_the_error_bound_stops_the_run_and_keeps_the_trace() {
    let mut s = builtin::builtin("paper-smdc").unwrap();
    s.sim.max_position_error = Some(1.0);
    s.disturbances.push(Box::new(Harmonic {
        onset: 12.0,
        bias: [40.0, 0.0],
        omega: [0.0; 2],
        sin: [0.0; 2],
        cos: [0.0; 2],
        level: Level::Acceleration,
    }));
    let (t, r) = trace(&s);
    let at = match r {
        Err(RunError::Diverged(SimError::ErrorBound { t, value, bound })) => {
            assert!(value > bound && bound == 1.0);
            t
        }
        other => panic!("expected an error-bound stop, got {other:?}"),
    };
    assert!(
        at > 12.0 && at < 30.0,
        "stops after the extra disturbance starts, at {at}"
    );
    let last = t.row(t.len() - 1);
    assert_eq!(last[0], at, "the offending sample is the trace's last row");
    assert!(last[7].hypot(last[8]) > 1.0);
}

#[test]
fn torque_level_disturbance_equals_its_acceleration_image() {
    // With constant actual parameters, tau_d = E^-1 delta at torque level is the same plant input
    // as delta at acceleration level (eq 19 vs nu' = E (tau + tau_d)).
    let accel = builtin::builtin("paper-asmdc").unwrap();
    let mut torque = accel.clone();
    let (m, i, r, b) = (6.0, 5.0, 0.03, 0.15);
    let c = r / (2.0 * b);
    // E^-1 (2 sin 3t, 2 cos 3t): tau_r = c (b m 2 sin + I 2 cos), tau_l = c (b m 2 sin - I 2 cos).
    torque.disturbances = vec![Box::new(Harmonic {
        level: Level::Torque,
        onset: 10.0,
        omega: [3.0, 3.0],
        sin: [2.0 * c * b * m, 2.0 * c * b * m],
        cos: [2.0 * c * i, -2.0 * c * i],
        bias: [0.0, 0.0],
    })];
    let ((ta, ra), (tt, rt)) = (trace(&accel), trace(&torque));
    ra.unwrap();
    rt.unwrap();
    assert_eq!(ta.len(), tt.len());
    for k in (0..ta.len()).step_by(7) {
        for (a, b) in ta.row(k).iter().zip(tt.row(k)) {
            assert!(
                (a - b).abs() < 1e-9 * (1.0 + a.abs()),
                "row {k}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn law_states_advance_by_forward_euler_after_the_output_at_the_control_period() {
    // 10 ms control on a 1 ms plant: z_{k+1} = z_k + h e_c,k and
    // gamma_{k+1} = gamma_k + h rho s_k o(s_k), with h = 10 ms, read back from the trace.
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.sim.control_every = 10;
    let law = Asmdc::PAPER;
    let (t, r) = trace(&s);
    r.unwrap();
    assert_eq!(t.len(), 3001);
    let h = 0.01;
    let col = |n: &str| t.column(n).unwrap();
    let (v, w, vc, wc, s1, s2, g1, g2) = (
        col("v"),
        col("w"),
        col("vc"),
        col("wc"),
        col("s1"),
        col("s2"),
        col("gamma1"),
        col("gamma2"),
    );
    for k in 0..t.len() - 1 {
        assert!((t.row(k + 1)[0] - t.row(k)[0] - h).abs() < 1e-9);
        let ec = [vc[k] - v[k], wc[k] - w[k]];
        let ec_next = [vc[k + 1] - v[k + 1], wc[k + 1] - w[k + 1]];
        let (s, s_next, g, g_next) = (
            [s1[k], s2[k]],
            [s1[k + 1], s2[k + 1]],
            [g1[k], g2[k]],
            [g1[k + 1], g2[k + 1]],
        );
        for i in 0..2 {
            // s - e_c = beta z
            let z = (s[i] - ec[i]) / law.beta;
            let z_next = (s_next[i] - ec_next[i]) / law.beta;
            assert!(
                (z_next - z - h * ec[i]).abs() < 1e-9 * (1.0 + ec[i].abs()),
                "z at row {k}"
            );
            let o = std::f64::consts::FRAC_2_PI * (s[i] / law.eps[i]).atan();
            assert!(
                (g_next[i] - g[i] - h * law.rho[i] * s[i] * o).abs() < 1e-9 * (1.0 + g[i]),
                "gamma at row {k}"
            );
        }
    }
}

#[test]
fn same_scenario_same_trace() {
    let s = builtin::builtin("paper-smdc").unwrap();
    let (a, b) = (trace(&s).0, trace(&s).0);
    assert!(a == b);
}

#[test]
fn a_controller_whose_channels_change_stops_the_run_naming_it() {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.dynamic = Box::new(Fickle {});
    let (t, r) = trace(&s);
    match r {
        Err(RunError::Diverged(SimError::Channels {
            t: at,
            side,
            expected,
            got,
        })) => {
            assert_eq!((at, side, expected, got), (0.5, "dynamic", 1, 2));
        }
        other => panic!("expected a channel error, got {other:?}"),
    }
    assert_eq!(t.len(), 500, "rows up to the sample before the change");
    assert_eq!(&t.columns()[16..], &["a", "L1"]);
}
