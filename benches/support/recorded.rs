//! What the pair benches feed the controllers: a recorded stretch of the paper run, and the
//! same samples as the hand-inlined loop of `tests/support/straight_line.rs` takes them.

use crate::straight_line;
use wmr::studies::builtin;
use wmr::{KinematicInput, Observer, PoseError, Sample};

/// A recorded stretch of the paper-asmdc run: the (true) state and reference of 1000
/// consecutive samples from t = 12 s (disturbance on).
pub fn recording() -> Vec<Sample<'static>> {
    struct Keep(Vec<Sample<'static>>);
    impl Observer for Keep {
        fn observe(&mut self, s: &Sample) {
            if s.t >= 12.0 && self.0.len() < 1000 {
                self.0.push(s.rigid());
            }
        }
    }
    let mut keep = Keep(Vec::with_capacity(1000));
    builtin::builtin("paper-asmdc")
        .unwrap()
        .run(&mut keep)
        .unwrap();
    keep.0
}

/// The kinematic controller's input at a sample, the error of eq 5 computed as the simulator
/// computes it.
pub fn kinematic_input<'a>(s: &'a Sample<'_>) -> KinematicInput<'a> {
    KinematicInput {
        t: s.t,
        pose: s.state.pose,
        nu: s.state.nu,
        reference: &s.reference,
        error: PoseError::between(&s.reference.pose, &s.state.pose),
    }
}

/// The plant state `(x, y, phi, v, w)` of a sample.
pub fn pose(s: &Sample) -> [f64; 5] {
    let (p, nu) = (&s.state.pose, &s.state.nu);
    [p.x, p.y, p.phi, nu[0], nu[1]]
}

/// The reference `(x_r, y_r, phi_r, v_r, w_r, v_r', w_r')` of a sample.
pub fn reference(s: &Sample) -> [f64; 7] {
    let r = &s.reference;
    [
        r.pose.x,
        r.pose.y,
        r.pose.phi,
        r.nu[0],
        r.nu[1],
        r.nu_dot[0],
        r.nu_dot[1],
    ]
}

/// One step of the hand-inlined paper pair at a sample (it computes the error itself).
#[inline]
pub fn hand_step(l: &mut straight_line::Loop, s: &Sample) -> straight_line::Row {
    l.q = pose(s);
    let r = reference(s);
    l.control(
        s.t,
        &straight_line::Ref {
            xr: r[0],
            yr: r[1],
            phir: r[2],
            vr: r[3],
            wr: r[4],
            vr_dot: r[5],
            wr_dot: r[6],
        },
    )
}
