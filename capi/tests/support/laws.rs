//! The laws of the C ABI as the tests drive them: the fixtures (a setup, parameters, random
//! inputs) and thin safe wrappers over the constructors and the steps.

// Each test crate that includes this module uses a part of it.
#![allow(dead_code)]

use std::ffi::CStr;
use wmr_capi::*;
// The catalog's examples name the parameter types of wmr-controllers.
use wmr_controllers::*;

// ---------------------------------------------------------------------------------------------
// Fixtures
// ---------------------------------------------------------------------------------------------

pub const SETUP: WmrSetup = WmrSetup {
    control_period: 1e-3,
    mass: 4.0,
    inertia: 3.75,
    wheel_radius: 0.03,
    half_track: 0.15,
};

pub const ASMDC: WmrAsmdcParams = WmrAsmdcParams {
    beta: 5.0,
    eps: [0.05, 0.05],
    rho: [50.0, 50.0],
    gamma0: [0.0, 0.0],
    sigma: [0.0, 0.0],
    dead_zone: [0.0, 0.0],
};

pub const SMDC_ATAN: WmrSmdcParams = WmrSmdcParams {
    beta: 5.0,
    k: [2.0, 2.0],
    switching: WMR_SWITCHING_ATAN,
    eps: [0.05, 0.05],
};

pub fn qp(inner: u32) -> WmrTorqueQpParams {
    WmrTorqueQpParams {
        inner,
        smdc: SMDC_ATAN,
        asmdc: ASMDC,
        tau_max: 1.0,
        motor: WmrMotorParams {
            enabled: 0,
            stall_torque: 0.0,
            free_speed: 0.0,
        },
        weights: [1.0, 1.0],
        lambda: 0.0,
        solver: WMR_QP_SOLVER_EXACT,
    }
}

/// A deterministic generator (splitmix64): the same inputs on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[-a, a]`.
    pub fn sym(&mut self, a: f64) -> f64 {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        a * (2.0 * u - 1.0)
    }
}

pub fn kinematic_input(rng: &mut Rng, k: usize) -> WmrKinematicInput {
    let mut p = || WmrPose {
        x: rng.sym(2.0),
        y: rng.sym(2.0),
        // Beyond +-pi now and then, so that the error's wrap is exercised.
        phi: rng.sym(7.0),
    };
    let (pose, ref_pose) = (p(), p());
    WmrKinematicInput {
        t: k as f64 * 1e-3,
        pose,
        nu: [rng.sym(1.0), rng.sym(2.0)],
        reference: WmrReference {
            pose: ref_pose,
            nu: [rng.sym(0.5).abs(), rng.sym(1.0)],
            nu_dot: [rng.sym(0.5), rng.sym(1.0)],
        },
    }
}

pub fn dynamic_input(rng: &mut Rng, k: usize) -> WmrDynamicInput {
    WmrDynamicInput {
        t: k as f64 * 1e-3,
        nu: [rng.sym(1.0), rng.sym(2.0)],
        nu_c: [rng.sym(1.0), rng.sym(2.0)],
        nu_c_dot: [rng.sym(5.0), rng.sym(10.0)],
    }
}

pub fn rust_setup() -> Setup {
    Setup {
        control_period: 1e-3,
        input: InputKind::Torque,
        nominal: Some(NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15)),
    }
}

/// One step on the next random input: (the input as floats, the outputs as floats).
pub type Stepper = Box<dyn FnMut(&mut Rng, usize) -> (Vec<f64>, Vec<f64>)>;

pub fn kin_stepper<C: KinematicController + 'static>(mut c: C) -> Stepper {
    Box::new(move |rng, k| {
        let i = kinematic_input(rng, k);
        let reference = RefSample {
            pose: Pose::new(i.reference.pose.x, i.reference.pose.y, i.reference.pose.phi),
            nu: Vec2::from(i.reference.nu),
            nu_dot: Vec2::from(i.reference.nu_dot),
        };
        let pose = Pose::new(i.pose.x, i.pose.y, i.pose.phi);
        let error = PoseError::between(&reference.pose, &pose);
        let out = c.command(&KinematicInput {
            t: i.t,
            pose,
            nu: Vec2::from(i.nu),
            reference: &reference,
            error,
        });
        let mut v = vec![
            out.command.nu_c[0],
            out.command.nu_c[1],
            out.command.nu_c_dot[0],
            out.command.nu_c_dot[1],
            error.e1,
            error.e2,
            error.e3,
        ];
        v.extend_from_slice(out.channels.values());
        (kin_floats(&i), v)
    })
}

pub fn dyn_stepper<C: DynamicController + 'static>(mut c: C) -> Stepper {
    Box::new(move |rng, k| {
        let i = dynamic_input(rng, k);
        let out = c.control(&DynamicInput {
            t: i.t,
            nu: Vec2::from(i.nu),
            command: VelocityCommand {
                nu_c: Vec2::from(i.nu_c),
                nu_c_dot: Vec2::from(i.nu_c_dot),
            },
        });
        let mut v = vec![out.u[0], out.u[1]];
        v.extend_from_slice(out.channels.values());
        (dyn_floats(&i), v)
    })
}

pub fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

pub fn new_error() -> WmrError {
    // Garbage, so that the tests see what the call writes.
    WmrError {
        code: -7,
        field: [b'x' as _; 64],
        message: [b'y' as _; 256],
    }
}

// ---------------------------------------------------------------------------------------------
// Thin safe wrappers over the ABI, for the tests
// ---------------------------------------------------------------------------------------------

/// The laws of the C ABI ([`Law`], one variant per C parameter struct of the list, named by
/// it), and [`examples`]: the catalog's examples of the listed laws whose configuration is
/// their parameters (`built`), each turned into its C struct by the conversion the mirror
/// gives (or as it is, for a law exposed directly), with the Rust controller it must equal.
macro_rules! c_laws {
    (kinematic { $($kt:literal : $kp:ty, $kplugin:ident,
                   c { $($kc:ident $(: $kr:ident(C))?, $kf:ident, $kw:literal)? }, $ks:literal, $ke:tt;)* }
     dynamic { $($dt:literal : $dp:ty, $dplugin:ident,
                 c { $($dc:ident $(: $dr:ident(C))?, $df:ident, $dw:literal)? }, $ds:literal, $de:tt;)* }) => {
        /// The parameters of one law of the C ABI, by its C struct.
        #[allow(clippy::enum_variant_names)]
        pub enum Law {
            $($($kc($kc),)?)*
            $($($dc($dc),)?)*
        }

        impl Law {
            pub fn create(&self, setup: &WmrSetup, err: &mut WmrError) -> Option<Handle> {
                // SAFETY: valid pointers to live structs.
                let h = unsafe {
                    match self {
                        $($(Law::$kc(p) => Handle::Kin($kf(setup, p, err)),)?)*
                        $($(Law::$dc(p) => Handle::Dyn($df(setup, p, err)),)?)*
                    }
                };
                let null = match h {
                    Handle::Kin(p) => p.is_null(),
                    Handle::Dyn(p) => p.is_null(),
                };
                (!null).then_some(h)
            }

            /// The constructor of the ABI that creates it.
            pub fn constructor(&self) -> &'static str {
                match self {
                    $($(Law::$kc(_) => stringify!($kf),)?)*
                    $($(Law::$dc(_) => stringify!($df),)?)*
                }
            }

            /// Whether it is a kinematic law.
            pub fn is_kinematic(&self) -> bool {
                match self {
                    $($(Law::$kc(_) => true,)?)*
                    $($(Law::$dc(_) => false,)?)*
                }
            }
        }

        /// The catalog's examples of the listed `built` laws with a C handle: (name, C
        /// parameters, the Rust controller of the example itself).
        pub fn examples() -> Vec<(&'static str, Law, Stepper)> {
            let mut all: Vec<(&'static str, Law, Stepper)> = Vec::new();
            $($(c_laws!(@examples all, kin_stepper, $kplugin, $kc, $kp, $ke);)?)*
            $($(c_laws!(@examples all, dyn_stepper, $dplugin, $dc, $dp, $de);)?)*
            all
        }
    };
    (@examples $all:ident, $stepper:ident, own, $c:ident, $p:ty, $e:tt) => {};
    (@examples $all:ident, $stepper:ident, built, $c:ident, $p:ty,
     { $($name:literal => $example:expr $(; tune [$($t:tt)*])?),+ }) => {
        $({
            let p: $p = $example;
            let rust = $stepper(p.build(&rust_setup()).unwrap());
            $all.push((concat!("catalog ", $name), Law::$c(<$c>::from(p)), rust));
        })+
    };
}

wmr_controllers::builtin_laws!(c_laws);

pub enum Handle {
    Kin(*mut WmrKinematic),
    Dyn(*mut WmrDynamic),
}

impl Law {
    pub fn handle(&self) -> Handle {
        let mut err = new_error();
        self.create(&SETUP, &mut err)
            .unwrap_or_else(|| panic!("refused: {}", err.message_str()))
    }
}

pub fn kin_floats(i: &WmrKinematicInput) -> Vec<f64> {
    let r = &i.reference;
    vec![
        i.t,
        i.pose.x,
        i.pose.y,
        i.pose.phi,
        i.nu[0],
        i.nu[1],
        r.pose.x,
        r.pose.y,
        r.pose.phi,
        r.nu[0],
        r.nu[1],
        r.nu_dot[0],
        r.nu_dot[1],
    ]
}

pub fn dyn_floats(i: &WmrDynamicInput) -> Vec<f64> {
    vec![
        i.t,
        i.nu[0],
        i.nu[1],
        i.nu_c[0],
        i.nu_c[1],
        i.nu_c_dot[0],
        i.nu_c_dot[1],
    ]
}

impl Handle {
    /// One step through the ABI on the next random input; (input as floats, outputs).
    pub fn step(&self, rng: &mut Rng, k: usize) -> (Vec<f64>, Vec<f64>) {
        match *self {
            Handle::Kin(h) => {
                let i = kinematic_input(rng, k);
                let mut o = WmrKinematicOutput::default();
                // SAFETY: a live handle and valid pointers.
                assert_eq!(unsafe { wmr_kinematic_step(h, &i, &mut o) }, WMR_OK);
                let mut v = vec![o.nu_c[0], o.nu_c[1], o.nu_c_dot[0], o.nu_c_dot[1]];
                v.extend_from_slice(&o.error);
                v.extend_from_slice(&o.channels[..o.n_channels as usize]);
                (kin_floats(&i), v)
            }
            Handle::Dyn(h) => {
                let i = dynamic_input(rng, k);
                let mut o = WmrDynamicOutput::default();
                // SAFETY: a live handle and valid pointers.
                assert_eq!(unsafe { wmr_dynamic_step(h, &i, &mut o) }, WMR_OK);
                let mut v = vec![o.tau[0], o.tau[1]];
                v.extend_from_slice(&o.channels[..o.n_channels as usize]);
                (dyn_floats(&i), v)
            }
        }
    }

    pub fn reset(&self) {
        // SAFETY: a live handle.
        let code = unsafe {
            match *self {
                Handle::Kin(h) => wmr_kinematic_reset(h),
                Handle::Dyn(h) => wmr_dynamic_reset(h),
            }
        };
        assert_eq!(code, WMR_OK);
    }

    pub fn channel_names(&self) -> Vec<String> {
        (0..)
            .map_while(|i| {
                // SAFETY: a live handle; the result is NULL or a static C string.
                let p = unsafe {
                    match *self {
                        Handle::Kin(h) => wmr_kinematic_channel_name(h, i),
                        Handle::Dyn(h) => wmr_dynamic_channel_name(h, i),
                    }
                };
                // SAFETY: non-NULL results are NUL-terminated static strings.
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned())
            })
            .collect()
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: each handle is freed once, here.
        unsafe {
            match *self {
                Handle::Kin(h) => wmr_kinematic_free(h),
                Handle::Dyn(h) => wmr_dynamic_free(h),
            }
        }
    }
}

/// Every law of the ABI: the hand-written cases and the catalog's [`examples`].
pub fn every_law() -> Vec<(&'static str, Law)> {
    let examples = examples().into_iter().map(|(name, law, _)| (name, law));
    hand_cases().into_iter().chain(examples).collect()
}

/// One of each law, with options on (sgn and atan SMDC, ASMDC with leakage and dead zone,
/// torque QP on either inner law, with a motor line and regularization).
pub fn hand_cases() -> Vec<(&'static str, Law)> {
    let mut qp_motor = qp(WMR_INNER_ASMDC);
    qp_motor.motor = WmrMotorParams {
        enabled: 1,
        stall_torque: 1.5,
        free_speed: 40.0,
    };
    qp_motor.lambda = 1e-3;
    qp_motor.weights = [1.0, 0.5];
    vec![
        (
            "backstepping",
            Law::WmrBacksteppingParams(WmrBacksteppingParams {
                k1: 10.0,
                k2: 25.0,
                k3: 10.0,
            }),
        ),
        (
            "pure_pursuit",
            Law::WmrPurePursuitParams(WmrPurePursuitParams {
                lookahead: 0.3,
                k_s: 2.0,
            }),
        ),
        (
            "smdc_sgn",
            Law::WmrSmdcParams(WmrSmdcParams {
                switching: WMR_SWITCHING_SGN,
                eps: [0.0, 0.0],
                ..SMDC_ATAN
            }),
        ),
        ("smdc_atan", Law::WmrSmdcParams(SMDC_ATAN)),
        ("asmdc", Law::WmrAsmdcParams(ASMDC)),
        (
            "asmdc_leak_dead_zone",
            Law::WmrAsmdcParams(WmrAsmdcParams {
                gamma0: [1.0, 2.0],
                sigma: [0.5, 0.1],
                dead_zone: [0.2, 0.3],
                ..ASMDC
            }),
        ),
        (
            "super_twisting",
            Law::WmrSuperTwistingParams(WmrSuperTwistingParams {
                beta: 5.0,
                k1: [9.5, 9.5],
                k2: [44.0, 44.0],
            }),
        ),
        (
            "computed_torque",
            Law::WmrComputedTorqueParams(WmrComputedTorqueParams {
                kp: [10.0, 10.0],
                ki: [25.0, 25.0],
            }),
        ),
        ("torque_qp_smdc", Law::WmrTorqueQpParams(qp(WMR_INNER_SMDC))),
        (
            "torque_qp_asmdc",
            Law::WmrTorqueQpParams(qp(WMR_INNER_ASMDC)),
        ),
        ("torque_qp_motor", Law::WmrTorqueQpParams(qp_motor)),
    ]
}
