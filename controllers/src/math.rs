//! The transcendental functions the laws use: through std when the `std` feature is on (the
//! simulator's build, so its results are std's bit for bit), through the `libm` crate
//! otherwise (`#![no_std]` firmware).

#[cfg(feature = "std")]
mod imp {
    /// `(sin x, cos x)`.
    #[inline]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    /// `cos x`.
    #[inline]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
    /// `atan x`.
    #[inline]
    pub fn atan(x: f64) -> f64 {
        x.atan()
    }
    /// `atan2(y, x)`, the angle of `(x, y)` in (-pi, pi].
    #[inline]
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    /// `sqrt x`.
    #[inline]
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    /// `sqrt(x^2 + y^2)` without undue overflow.
    #[inline]
    pub fn hypot(x: f64, y: f64) -> f64 {
        x.hypot(y)
    }
    /// The smallest integer >= `x`.
    #[inline]
    pub fn ceil(x: f64) -> f64 {
        x.ceil()
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    /// `(sin x, cos x)`.
    #[inline]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }
    /// `cos x`.
    #[inline]
    pub fn cos(x: f64) -> f64 {
        libm::cos(x)
    }
    /// `atan x`.
    #[inline]
    pub fn atan(x: f64) -> f64 {
        libm::atan(x)
    }
    /// `atan2(y, x)`, the angle of `(x, y)` in (-pi, pi].
    #[inline]
    pub fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    /// `sqrt x`.
    #[inline]
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    /// `sqrt(x^2 + y^2)` without undue overflow.
    #[inline]
    pub fn hypot(x: f64, y: f64) -> f64 {
        libm::hypot(x, y)
    }
    /// The smallest integer >= `x`.
    #[inline]
    pub fn ceil(x: f64) -> f64 {
        libm::ceil(x)
    }
}

pub use imp::*;
