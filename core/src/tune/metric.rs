//! The numbers a tuning objective or constraint may name ([`Metric`]), spelled in a `[tune]`
//! table as they are here (`rms_position`, `success_probability`, ...).

use crate::metrics::WindowMetrics;

/// One number a tuning reads per draw: a statistic of one window's metrics (the APPLIED input
/// for the input metrics), or, for a constraint only, the fraction of draws that succeed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Metric {
    /// RMS of the position error `||e_xy||` over the window.
    RmsPosition,
    /// Largest position error over the window.
    MaxPosition,
    /// RMS of the heading error over the window.
    RmsHeading,
    /// Largest heading error over the window.
    MaxHeading,
    /// Total variation of the applied torques over the window, `sum_k |u_k - u_{k-1}|`.
    TorqueTv,
    /// Largest applied torque over the window, `max_k max_i |u_i|`.
    PeakTorque,
    /// Energy of the applied torques over the window, `sum_k |u_k|^2 h`.
    Energy,
    /// The fraction of draws that succeed ([`crate::MonteCarlo`] threshold and transient); a
    /// constraint may bound it, an objective may not weigh it.
    SuccessProbability,
}

impl Metric {
    /// Every metric in column order: [`Metric::WINDOW`], then [`Metric::SuccessProbability`].
    pub const ALL: [Metric; 8] = [
        Metric::RmsPosition,
        Metric::MaxPosition,
        Metric::RmsHeading,
        Metric::MaxHeading,
        Metric::TorqueTv,
        Metric::PeakTorque,
        Metric::Energy,
        Metric::SuccessProbability,
    ];

    /// The metrics of one window, which an objective may weigh, in column order: all but
    /// [`Metric::SuccessProbability`].
    pub const WINDOW: [Metric; 7] = {
        let mut window = [Metric::RmsPosition; 7];
        let mut i = 0;
        while i < window.len() {
            window[i] = Metric::ALL[i];
            i += 1;
        }
        window
    };

    /// The metric's name in a `[tune]` table and in result columns.
    pub fn name(self) -> &'static str {
        match self {
            Metric::RmsPosition => "rms_position",
            Metric::MaxPosition => "max_position",
            Metric::RmsHeading => "rms_heading",
            Metric::MaxHeading => "max_heading",
            Metric::TorqueTv => "torque_tv",
            Metric::PeakTorque => "peak_torque",
            Metric::Energy => "energy",
            Metric::SuccessProbability => "success_probability",
        }
    }

    /// The metric called `name`, if one is.
    pub fn named(name: &str) -> Option<Metric> {
        Metric::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The metric's value over window `w`; `None` for [`Metric::SuccessProbability`], which
    /// is a property of the set of draws, not of one window.
    pub fn of(self, w: &WindowMetrics) -> Option<f64> {
        Some(match self {
            Metric::RmsPosition => w.position.rms,
            Metric::MaxPosition => w.position.max,
            Metric::RmsHeading => w.heading.rms,
            Metric::MaxHeading => w.heading.max,
            Metric::TorqueTv => w.applied.tv,
            Metric::PeakTorque => w.applied.peak,
            Metric::Energy => w.applied.energy,
            Metric::SuccessProbability => return None,
        })
    }

    /// The names of `metrics` quoted and joined, as error messages list them.
    pub fn listed(metrics: &[Metric]) -> String {
        metrics
            .iter()
            .map(|m| format!("`{}`", m.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back_and_unknown_names_are_none() {
        for m in Metric::ALL {
            assert_eq!(Metric::named(m.name()), Some(m));
        }
        assert_eq!(Metric::named("succes_probability"), None);
        assert_eq!(Metric::named(""), None);
        assert_eq!(&Metric::ALL[..7], &Metric::WINDOW);
        assert!(!Metric::WINDOW.contains(&Metric::SuccessProbability));
        assert_eq!(
            Metric::listed(&[Metric::RmsPosition, Metric::Energy]),
            "`rms_position`, `energy`"
        );
    }
}
