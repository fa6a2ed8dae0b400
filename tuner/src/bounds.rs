//! The bound transformation of the search: each parameter maps `[low, high]` (linearly, or
//! linearly in its logarithm) to `[0, 1]`, and the optimizer's unbounded coordinate is folded
//! into `[0, 1]` by reflection (the identity inside), so every candidate lies within bounds.

use wmr_core::{Parameter, Scale};

/// A parameter's position in `[0, 1]` between its bounds: `(x - low) / (high - low)`, or
/// `ln(x / low) / ln(high / low)` on a log scale.
pub(crate) fn to_unit(p: &Parameter, x: f64) -> f64 {
    let u = match p.scale {
        Scale::Linear => (x - p.low) / (p.high - p.low),
        Scale::Log => (x / p.low).ln() / (p.high / p.low).ln(),
    };
    u.clamp(0.0, 1.0)
}

/// The optimizer's unbounded coordinate folded into `[0, 1]` (reflection), then mapped to the
/// parameter's bounds: `low + u (high - low)`, or `low (high / low)^u` on a log scale.
pub(crate) fn from_search(p: &Parameter, y: f64) -> f64 {
    let mut u = y.rem_euclid(2.0);
    if u > 1.0 {
        u = 2.0 - u;
    }
    let x = match p.scale {
        Scale::Linear => p.low + u * (p.high - p.low),
        Scale::Log => p.low * (p.high / p.low).powf(u),
    };
    x.clamp(p.low, p.high)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(low: f64, high: f64, scale: Scale) -> Parameter {
        Parameter {
            path: "x".into(),
            low,
            high,
            scale,
        }
    }

    #[test]
    fn coordinates_fold_into_the_bounds_and_map_back() {
        let lin = p(-2.0, 6.0, Scale::Linear);
        assert_eq!(from_search(&lin, 0.25), 0.0);
        // Reflection at both ends, period 2.
        assert_eq!(from_search(&lin, -0.25), 0.0);
        assert_eq!(from_search(&lin, 1.25), 4.0);
        assert_eq!(from_search(&lin, 2.25), 0.0);
        assert_eq!(to_unit(&lin, 4.0), 0.75);
        assert_eq!(to_unit(&lin, 100.0), 1.0);
        let log = p(1.0, 100.0, Scale::Log);
        assert!((from_search(&log, 0.5) - 10.0).abs() < 1e-12);
        assert!((to_unit(&log, 10.0) - 0.5).abs() < 1e-15);
        assert_eq!(from_search(&log, 7.0), 100.0);
    }
}
