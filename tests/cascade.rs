//! The cascade a scenario builds: every pair of built-in laws is fused into one monomorphized
//! controller, and a fused cascade runs and refuses exactly as the two laws built apart do
//! (the second implementation here is the boxed pair, each law behind its own trait object).

use wmr::core::cascade::{self, BoxedPair};
use wmr::core::catalog::{self, Kind};
use wmr::laws::cascade::fuse;
use wmr::laws::{Asmdc, Backstepping, Law, LtvMpc, QpSolver, TorqueQp};
use wmr::studies::builtin;
use wmr::{
    CascadeController, DynamicLaw, InputKind, KinematicInput, KinematicLaw, Observer, Sample, Setup,
};

/// Every sample of the paper-asmdc run (30 s at 1 kHz, disturbance from 10 s).
fn recording() -> Vec<Sample<'static>> {
    struct Keep(Vec<Sample<'static>>);
    impl Observer for Keep {
        fn observe(&mut self, s: &Sample) {
            self.0.push(s.rigid());
        }
    }
    let mut keep = Keep(Vec::new());
    builtin::builtin("paper-asmdc")
        .unwrap()
        .run(&mut keep)
        .unwrap();
    keep.0
}

/// The paper's torque setup, and a velocity-input plant's (for `passthrough`).
fn setups() -> [Setup; 2] {
    let torque = builtin::builtin("paper-asmdc").unwrap().setup();
    let velocity = Setup {
        input: InputKind::Velocity,
        nominal: None,
        ..torque
    };
    [torque, velocity]
}

fn input<'a>(s: &'a Sample<'_>) -> KinematicInput<'a> {
    KinematicInput {
        t: s.t,
        pose: s.state.pose,
        nu: s.state.nu,
        reference: &s.reference,
        error: s.error,
    }
}

/// A pair of the catalog's examples, `kinematic+dynamic`, and a setup both build for.
type Pair = (String, Box<dyn KinematicLaw>, Box<dyn DynamicLaw>, Setup);

/// Every pair of the catalog's examples, with the first setup both laws build for.
fn catalog_pairs() -> Vec<Pair> {
    let kinematic = catalog::examples::<Box<dyn KinematicLaw>>(Kind::KinematicLaw).unwrap();
    let dynamic = catalog::examples::<Box<dyn DynamicLaw>>(Kind::DynamicLaw).unwrap();
    let mut pairs = Vec::new();
    for (kname, k) in &kinematic {
        for (dname, d) in &dynamic {
            if let Some(setup) = setups()
                .into_iter()
                .find(|s| cascade::pair(&**k, &**d, s).is_ok())
            {
                pairs.push((format!("{kname}+{dname}"), k.clone(), d.clone(), setup));
            }
        }
    }
    pairs
}

#[test]
fn every_built_in_pair_is_fused_except_those_the_table_names() {
    let pairs = catalog_pairs();
    assert!(pairs.len() >= 15, "{} pairs", pairs.len());
    for (name, k, d, setup) in &pairs {
        // ltv_mpc is a law of wmr-laws with its own controller type (and takes microseconds a
        // step: one indirect call more is noise).
        let expected = !name.starts_with("ltv_mpc");
        assert_eq!(
            fuse(&**k, &**d, setup).is_some(),
            expected,
            "{name}: a built-in law missing from (or wrongly in) laws/src/cascade.rs"
        );
    }
    // The torque-limited law with clarabel builds another controller type: left apart.
    let setup = &setups()[0];
    let qp = TorqueQp {
        solver: QpSolver::Clarabel,
        ..TorqueQp::default()
    };
    let (k, d) = (Law(Backstepping::PAPER), Law(qp));
    assert!(fuse(&k, &d, setup).is_none());
    assert!(cascade::build(&k, &d, setup).is_ok());
    assert!(fuse(&LtvMpc::default(), &Law(Asmdc::PAPER), setup).is_none());
}

#[test]
fn a_fused_cascade_runs_bit_for_bit_as_the_two_laws_apart() {
    let samples = recording();
    assert_eq!(samples.len(), 30_001);
    for (name, k, d, setup) in catalog_pairs() {
        let mut fused = cascade::build(&*k, &*d, &setup).unwrap();
        let mut apart: BoxedPair = cascade::pair(&*k, &*d, &setup).unwrap();
        for s in &samples {
            let (f, a) = (fused.control(&input(s)), apart.control(&input(s)));
            // Bits, so that a NaN in both counts as equal and -0.0 differs from 0.0.
            let bits = |o: &wmr::CascadeOutput| {
                let (c, u) = (o.kinematic.command, o.dynamic.u);
                let mut v: Vec<u64> = [
                    c.nu_c[0],
                    c.nu_c[1],
                    c.nu_c_dot[0],
                    c.nu_c_dot[1],
                    u[0],
                    u[1],
                ]
                .iter()
                .chain(o.kinematic.channels.values())
                .chain(o.dynamic.channels.values())
                .map(|x| x.to_bits())
                .collect();
                v.push(o.kinematic.channels.names().len() as u64);
                v
            };
            assert_eq!(bits(&f), bits(&a), "{name} at t = {}", s.t);
            assert_eq!(
                (f.kinematic.channels.names(), f.dynamic.channels.names()),
                (a.kinematic.channels.names(), a.dynamic.channels.names())
            );
        }
        assert_eq!(fused.fallbacks(), apart.fallbacks(), "{name}");
    }
}

#[test]
fn a_fused_cascade_refuses_as_the_two_laws_apart_naming_the_section() {
    let setup = &setups()[0];
    let bad_dynamic = Law(Asmdc {
        rho: [50.0, -1.0],
        ..Asmdc::PAPER
    });
    let bad_kinematic = Law(Backstepping {
        k2: -2.0,
        ..Backstepping::PAPER
    });
    for (k, d, field) in [
        (&Law(Backstepping::PAPER), &bad_dynamic, "dynamic.rho[1]"),
        (&bad_kinematic, &Law(Asmdc::PAPER), "kinematic.k2"),
        (&bad_kinematic, &bad_dynamic, "kinematic.k2"),
    ] {
        assert!(fuse(k, d, setup).is_some());
        let fused = cascade::build(k, d, setup).err().unwrap();
        let apart = cascade::pair(k, d, setup).err().unwrap();
        assert_eq!(fused, apart);
        assert_eq!(fused.field(), field);
    }
    // A torque law on a velocity plant: refused by the law, fused or not.
    let velocity = &setups()[1];
    let fused = cascade::build(&Law(Backstepping::PAPER), &Law(Asmdc::PAPER), velocity);
    let apart = cascade::pair(&Law(Backstepping::PAPER), &Law(Asmdc::PAPER), velocity);
    assert_eq!(fused.err().unwrap(), apart.err().unwrap());
}
