//! One candidate's [`Scores`] on a set of draws and how candidates rank: feasible ones by
//! objective, then those that only break a constraint by how far, then divergences by their
//! count, then refusals.

use wmr_core::Metric;

/// One candidate's scores on a set of draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Scores {
    /// The weighted sum of the objective's aggregated metrics (NaN when refused).
    pub objective: f64,
    /// Each of [`Metric::ALL`] in order: the window metrics over the objective's window,
    /// aggregated like the objective, then the fraction of draws that succeed.
    pub metrics: Vec<f64>,
    /// Each constraint's aggregated value.
    pub constraints: Vec<f64>,
    /// Draws that diverged.
    pub diverged: u64,
    /// Why the candidate was refused (by validation or a draw), if it was.
    pub refused: Option<String>,
    /// Total constraint violation (0 when every constraint holds).
    pub violation: f64,
}

/// Column names of [`Scores::metrics`]: the names of [`Metric::ALL`].
pub fn metric_names() -> Vec<String> {
    Metric::ALL.iter().map(|m| m.name().to_string()).collect()
}

impl Scores {
    /// The scores of a candidate refused before any draw ran, saying why.
    pub fn refused(why: String, constraints: usize) -> Self {
        Scores {
            objective: f64::NAN,
            metrics: vec![f64::NAN; Metric::ALL.len()],
            constraints: vec![f64::NAN; constraints],
            diverged: 0,
            refused: Some(why),
            violation: f64::INFINITY,
        }
    }

    /// Not refused, no diverged draw, every constraint held.
    pub fn feasible(&self) -> bool {
        self.refused.is_none() && self.diverged == 0 && self.violation == 0.0
    }

    /// The ranking key, smaller is better: feasible by objective, then constraint-only
    /// violations by their size, then divergences by their count, then refusals.
    pub(crate) fn key(&self) -> (u8, f64) {
        if self.refused.is_some() {
            (3, 0.0)
        } else if self.diverged > 0 {
            (2, self.diverged as f64)
        } else if self.violation > 0.0 || !self.objective.is_finite() {
            (1, self.violation)
        } else {
            (0, self.objective)
        }
    }

    /// Whether these scores rank strictly before `other`.
    pub fn better_than(&self, other: &Scores) -> bool {
        let (a, b) = (self.key(), other.key());
        a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feasible(objective: f64) -> Scores {
        Scores {
            objective,
            metrics: vec![0.0; 8],
            constraints: Vec::new(),
            diverged: 0,
            refused: None,
            violation: 0.0,
        }
    }

    #[test]
    fn feasible_rank_by_objective_then_violation_then_divergence_then_refusal() {
        let (good, worse) = (feasible(1.0), feasible(2.0));
        let violating = Scores {
            violation: 0.5,
            ..feasible(0.1)
        };
        let diverged = Scores {
            diverged: 1,
            ..feasible(0.0)
        };
        let refused = Scores::refused("no".into(), 0);
        let order = [&good, &worse, &violating, &diverged, &refused];
        for (i, a) in order.iter().enumerate() {
            for (j, b) in order.iter().enumerate() {
                assert_eq!(a.better_than(b), i < j, "{i} vs {j}");
            }
        }
        assert!(good.feasible() && !violating.feasible() && !refused.feasible());
        assert_eq!(refused.metrics.len(), metric_names().len());
        assert_eq!(metric_names()[7], "success_probability");
    }
}
