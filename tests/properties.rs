//! Properties over the bounded uncertainty sets of `wmr::core::proptest` and
//! `wmr::plants::proptest`. Case counts are CI-sized; `PROPTEST_CASES=N` runs N per property.
//! A failing case prints its scenario as TOML, so `wmr run case.toml` reproduces it.

#[path = "support/proptest_config.rs"]
mod proptest_config;

use proptest::prelude::*;
use proptest_config::config;
use wmr::core::proptest as ps;
use wmr::laws::{
    Asmdc, Backstepping, ComputedTorque, Inner, Law, Passthrough, PurePursuit, Smdc, SuperTwisting,
    Switching, TorqueQp,
};
use wmr::plants::proptest as pp;
use wmr::plants::Unicycle;
use wmr::studies::builtin;
use wmr::{
    Disturbance, DynamicLaw, KinematicLaw, MonteCarlo, Plant, Reference, RunError, Scenario, Trace,
    Window,
};

/// The paper's scenario (30 s at 1 kHz, backstepping with k = (10, 25, 10)) with the drawn
/// plant, reference, disturbances and initial error, and the given torque law.
fn tracking(
    plant: Box<dyn Plant>,
    reference: Box<dyn Reference>,
    disturbances: Vec<Box<dyn Disturbance>>,
    offset: ps::PoseOffset,
    dynamic: Box<dyn DynamicLaw>,
) -> Scenario {
    let mut s = builtin::paper("property", "a drawn case", dynamic);
    s.initial = offset.initial(&*reference);
    s.plant = plant;
    s.reference = reference;
    s.disturbances = disturbances;
    s.windows = vec![Window::new("after-transient", TRANSIENT, 30.0)];
    s
}

/// The transient after which properties 1 and 3 hold (s).
const TRANSIENT: f64 = 15.0;

fn run(s: &Scenario) -> (Trace, Result<wmr::RunInfo, RunError>) {
    let mut t = Trace::new();
    let r = s.run(&mut t);
    (t, r)
}

fn col(t: &Trace, name: &str) -> Vec<f64> {
    t.column(name)
        .unwrap_or_else(|| panic!("trace has no column {name}"))
}

proptest! {
    #![proptest_config(config(64))]

    /// Property 1. Backstepping + ASMDC on any robot of the set (mass and inertia off by up
    /// to 50%), any reference family (0.1 to 0.5 m/s, curvature up to 2 /m), up to two
    /// acceleration disturbances of up to 3 m/s^2 at up to 5 rad/s, and initial errors up
    /// to 0.5 m and pi/2: after 15 s the position error stays below 1 cm. (Measured over
    /// 600 cases: at most 2.6 mm.)
    #[test]
    fn asmdc_error_is_bounded_after_the_transient(
        plant in pp::mismatched(0.5),
        reference in ps::reference(),
        disturbances in ps::disturbances(),
        offset in ps::initial_error(),
    ) {
        let s = tracking(Box::new(plant), reference, disturbances, offset, Box::new(Law(Asmdc::PAPER)));
        let (t, r) = run(&s);
        prop_assert!(r.is_ok(), "run failed: {:?}\n{}", r.err(), s.to_toml());
        let (time, e1, e2) = (col(&t, "t"), col(&t, "e1"), col(&t, "e2"));
        let worst = (0..t.len())
            .filter(|&k| time[k] >= TRANSIENT)
            .map(|k| e1[k].hypot(e2[k]))
            .fold(0.0, f64::max);
        prop_assert!(worst < 0.01, "max position error after {TRANSIENT} s is {worst} m\n{}", s.to_toml());
    }

    /// Property 3. Along the same cases, gamma_hat stays finite and never decreases (its
    /// law, eq 25, is gamma' = rho s o(s) >= 0), and each sliding variable enters the band
    /// |s| < 0.15 and stays inside it after the transient. (Measured: |s| <= 0.06.)
    #[test]
    fn asmdc_gain_is_finite_and_sliding_variable_stays_in_band(
        plant in pp::mismatched(0.5),
        reference in ps::reference(),
        disturbances in ps::disturbances(),
        offset in ps::initial_error(),
    ) {
        const BAND: f64 = 0.15;
        let s = tracking(Box::new(plant), reference, disturbances, offset, Box::new(Law(Asmdc::PAPER)));
        let (t, r) = run(&s);
        prop_assert!(r.is_ok(), "run failed: {:?}\n{}", r.err(), s.to_toml());
        let time = col(&t, "t");
        for i in 1..=2 {
            let (g, sv) = (col(&t, &format!("gamma{i}")), col(&t, &format!("s{i}")));
            for k in 1..g.len() {
                prop_assert!(g[k].is_finite() && g[k] >= g[k - 1],
                    "gamma{i} at t = {}: {} -> {}\n{}", time[k], g[k - 1], g[k], s.to_toml());
            }
            let entered = sv.iter().position(|v| v.abs() < BAND);
            prop_assert!(entered.is_some(), "s{i} never entered the band\n{}", s.to_toml());
            for k in (0..sv.len()).filter(|&k| time[k] >= TRANSIENT) {
                prop_assert!(sv[k].abs() < BAND,
                    "s{i} = {} at t = {} after the transient\n{}", sv[k], time[k], s.to_toml());
            }
        }
    }

    /// Property 2. With perfect velocity tracking (the kinematic unicycle fed the command
    /// directly) and v_r >= 0, backstepping's L1 (eq 28) never increases, for any gains in
    /// the stable range and any initial error of the set: eq 30 gives
    /// L1' = -k1 e1^2 - (k3/k2) v_r sin^2 e3 <= 0. Holding the command over a sample moves
    /// the robot off the continuous-time path by O(dt^2 |a_r|) ~ 1e-6 m per step, which can
    /// raise L1 by ~1e-12 once the error is that small; the tolerance is that floor (1e-10,
    /// errors of ~10 um) plus 1e-6 relative.
    #[test]
    fn lyapunov_l1_never_increases_on_the_kinematic_plant(
        reference in ps::reference(),
        offset in ps::initial_error(),
        k1 in 0.5..20.0f64,
        k2 in 1.0..50.0f64,
        k3 in 0.5..20.0f64,
    ) {
        let mut s = tracking(Box::new(Unicycle {}), reference, vec![], offset, Box::new(Law(Passthrough {})));
        s.kinematic = Box::new(Law(Backstepping { k1, k2, k3 }));
        s.sim.t_end = 10.0;
        s.windows.clear();
        let (t, r) = run(&s);
        prop_assert!(r.is_ok(), "run failed: {:?}\n{}", r.err(), s.to_toml());
        const L1_FLOOR: f64 = 1e-10;
        let l1 = col(&t, "L1");
        for k in 1..l1.len() {
            prop_assert!(l1[k] <= l1[k - 1] * (1.0 + 1e-6) + L1_FLOOR,
                "L1 rose at row {k}: {} -> {}\n{}", l1[k - 1], l1[k], s.to_toml());
        }
    }

    /// Property 4. The torque-limited law never commands more than its limit, whatever the
    /// robot, reference, disturbances, initial error, inner law and limit of the sets.
    #[test]
    fn torque_limited_law_never_exceeds_its_limit(
        plant in pp::mismatched(0.5),
        reference in ps::reference(),
        disturbances in ps::disturbances(),
        offset in ps::initial_error(),
        tau_max in 0.2..5.0f64,
        adaptive in any::<bool>(),
    ) {
        let inner = if adaptive { Inner::Asmdc(Asmdc::PAPER) } else { Inner::Smdc(Smdc::PAPER) };
        let mut s = tracking(Box::new(plant), reference, disturbances, offset,
            Box::new(Law(TorqueQp::new(inner, tau_max))));
        s.sim.t_end = 10.0;
        s.windows.clear();
        let (t, _) = run(&s);
        let (tr, tl) = (col(&t, "tau_r"), col(&t, "tau_l"));
        for k in 0..t.len() {
            prop_assert!(tr[k].abs() <= tau_max && tl[k].abs() <= tau_max,
                "row {k}: ({}, {}) beyond {tau_max}\n{}", tr[k], tl[k], s.to_toml());
        }
    }

    /// Property 5. Every valid scenario (any plant, reference, law pair, gains,
    /// disturbances, step and controller rate of the sets below) either completes or stops
    /// with a divergence error, never records a non-finite value, and its TOML reads back
    /// to the same scenario, which runs to the bit-identical trace.
    #[test]
    fn every_valid_scenario_runs_clean_and_round_trips(s in scenario()) {
        let text = s.to_toml();
        let back = Scenario::from_toml(&text, "drawn.toml");
        prop_assert!(back.is_ok(), "refused its own TOML: {}\n{text}", back.err().map(|e| e.to_string()).unwrap_or_default());
        let back = back.unwrap();
        prop_assert_eq!(back.to_toml(), text.clone());
        let (t, r) = run(&s);
        match &r {
            Ok(_) | Err(RunError::Diverged(_)) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}\n{text}"),
        }
        for k in 0..t.len() {
            prop_assert!(t.row(k).iter().all(|v| v.is_finite()), "row {k} is not finite\n{text}");
        }
        let (t2, r2) = run(&back);
        prop_assert_eq!(r.is_ok(), r2.is_ok());
        prop_assert!(same_bits(&t, &t2), "the read-back scenario ran differently\n{text}");
    }

    /// Property 6. A Monte Carlo draw (random parameters, disturbances and initial pose) is
    /// a function of (seed, run) only: drawing twice gives the same scenario and running it
    /// twice gives bit-identical traces.
    #[test]
    fn the_same_seed_gives_a_bit_identical_trace(seed in any::<u64>(), index in 0u64..1_000_000) {
        let mut base = builtin::builtin("paper-asmdc").unwrap();
        base.sim.t_end = 3.0;
        base.windows.clear();
        let spec = MonteCarlo { seed, transient: 1.0, ..MonteCarlo::default() };
        let (a, b) = (base.draw(&spec, index).unwrap(), base.draw(&spec, index).unwrap());
        prop_assert_eq!(a.scenario.to_toml(), b.scenario.to_toml());
        prop_assert_eq!(&a.values, &b.values);
        let (ta, _) = run(&a.scenario);
        let (tb, _) = run(&b.scenario);
        prop_assert!(same_bits(&ta, &tb), "same draw, different traces\n{}", a.scenario.to_toml());
        let other = base.draw(&spec, index ^ 1).unwrap();
        prop_assert_ne!(&a.values, &other.values, "another run draws other values");
    }
}

fn same_bits(a: &Trace, b: &Trace) -> bool {
    a.columns() == b.columns()
        && a.len() == b.len()
        && (0..a.len()).all(|k| {
            a.row(k)
                .iter()
                .zip(b.row(k))
                .all(|(x, y)| x.to_bits() == y.to_bits())
        })
}

/// A kinematic law with gains in backstepping's stable range (all positive).
fn kinematic() -> impl Strategy<Value = Box<dyn KinematicLaw>> {
    prop_oneof![
        (0.1..30.0f64, 0.1..60.0f64, 0.1..30.0f64)
            .prop_map(
                |(k1, k2, k3)| Box::new(Law(Backstepping { k1, k2, k3 })) as Box<dyn KinematicLaw>
            ),
        (0.05..1.0f64, 0.0..5.0f64).prop_map(|(lookahead, k_s)| Box::new(Law(PurePursuit {
            lookahead,
            k_s
        }))
            as Box<dyn KinematicLaw>),
    ]
}

/// A torque law of the library with valid parameters.
fn torque_law() -> impl Strategy<Value = Box<dyn DynamicLaw>> {
    let gains = [0.1..10.0f64, 0.1..10.0f64];
    let eps = [0.005..0.5f64, 0.005..0.5f64];
    prop_oneof![
        (0.1..20.0f64, gains.clone()).prop_map(|(beta, k)| Box::new(Law(Smdc {
            beta,
            k,
            switching: Switching::Sgn
        })) as Box<dyn DynamicLaw>),
        (0.1..20.0f64, gains.clone(), eps.clone()).prop_map(|(beta, k, eps)| {
            Box::new(Law(Smdc {
                beta,
                k,
                switching: Switching::Atan { eps },
            })) as Box<dyn DynamicLaw>
        }),
        (
            0.1..20.0f64,
            eps,
            [0.1..200.0f64, 0.1..200.0f64],
            gains.clone()
        )
            .prop_map(|(beta, eps, rho, gamma0)| {
                Box::new(Law(Asmdc {
                    beta,
                    eps,
                    rho,
                    gamma0,
                    ..Asmdc::PAPER
                })) as Box<dyn DynamicLaw>
            }),
        (gains.clone(), gains.clone())
            .prop_map(|(kp, ki)| Box::new(Law(ComputedTorque { kp, ki })) as Box<dyn DynamicLaw>),
        (0.1..20.0f64, 1.0..100.0f64).prop_map(|(beta, l)| {
            // k1 = 1.5 sqrt(L) > sqrt(k2) = sqrt(1.1 L): the condition holds.
            Box::new(Law(SuperTwisting {
                beta,
                k1: [1.5 * l.sqrt(); 2],
                k2: [1.1 * l; 2],
            })) as Box<dyn DynamicLaw>
        }),
        (0.1..10.0f64, gains, any::<bool>()).prop_map(|(tau_max, k, adaptive)| {
            let inner = if adaptive {
                Inner::Asmdc(Asmdc::PAPER)
            } else {
                Inner::Smdc(Smdc { k, ..Smdc::PAPER })
            };
            Box::new(Law(TorqueQp::new(inner, tau_max))) as Box<dyn DynamicLaw>
        }),
    ]
}

/// A whole scenario: the differential drive with any law pair and disturbances, or the
/// kinematic unicycle with the passthrough; 4 s at dt in {0.5, 1, 2} ms, control every 1 to
/// 5 steps.
fn scenario() -> impl Strategy<Value = Scenario> {
    let dynamic_case = (pp::mismatched(0.5), torque_law(), ps::disturbances())
        .prop_map(|(p, d, dist)| (Box::new(p) as Box<dyn Plant>, d, dist));
    let kinematic_case = Just((
        Box::new(Unicycle {}) as Box<dyn Plant>,
        Box::new(Law(Passthrough {})) as Box<dyn DynamicLaw>,
        Vec::new(),
    ));
    (
        prop_oneof![3 => dynamic_case, 1 => kinematic_case],
        ps::reference(),
        ps::initial_error(),
        kinematic(),
        prop::sample::select(vec![5e-4, 1e-3, 2e-3]),
        1u32..=5,
    )
        .prop_map(
            |((plant, dynamic, dist), reference, offset, kin, dt, every)| {
                let mut s = tracking(plant, reference, dist, offset, dynamic);
                s.kinematic = kin;
                s.sim.dt = dt;
                s.sim.control_every = every;
                let period = every as f64 * dt;
                s.sim.t_end = (4.0 / period).round() * period;
                s.windows = vec![Window::new("second-half", 2.0, s.sim.t_end)];
                s
            },
        )
}
