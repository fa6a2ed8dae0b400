//! Reference trajectories (eq 4): the reference robot's pose, body velocity and its time
//! derivative at any time, all in closed form.
//!
//! Every built-in reference is a plane curve `p(t) = (x_r(t), y_r(t))` given with its first
//! three time derivatives; [`RefSample::from_curve`] turns those into the reference robot's
//! state (eq 4): `v_r = |p'|`, `phi_r = atan2(y_r', x_r')`,
//! `w_r = (x_r' y_r'' - y_r' x_r'') / v_r^2` and their derivatives.

mod circle;
#[cfg(test)]
mod derivatives;
mod lemniscate;
mod line;
mod sinusoid;
mod trajectory;

pub use circle::Circle;
pub use lemniscate::Lemniscate;
pub use line::Line;
pub use sinusoid::Sinusoid;
pub use trajectory::Reference;
pub use wmr_controllers::{CurvePoint, RefSample};
