//! The identified scenario: the base scenario with its parameters set to the estimates and a
//! `[montecarlo]` uncertainty set built from the confidence intervals, ready for `wmr tune`
//! and `wmr montecarlo`.

use crate::error::IdentifyError;
use crate::identification::Identification;
use std::collections::BTreeMap;
use toml::Value;
use wmr_core::montecarlo::Spread;
use wmr_core::Scenario;

/// The base scenario rewritten with the estimates.
#[derive(Clone, Debug)]
pub struct Identified {
    /// The scenario, loaded back from [`Identified::toml`] (so it is exactly what the file
    /// gives).
    pub scenario: Scenario,
    /// The scenario file's text (`identified.toml`).
    pub toml: String,
    /// The Monte Carlo factors set from the intervals: `(name, [low, high])`, each
    /// `interval / estimate`.
    pub varied: Vec<(String, [f64; 2])>,
    /// Estimates left out of the uncertainty set, with why (no Monte Carlo name, or an
    /// interval that reaches zero).
    pub not_varied: Vec<(String, String)>,
}

/// Writes `id`'s estimates into `base` (every field of each [`crate::Estimate::fields`]) and
/// sets `[montecarlo.parameters]`: each estimate with a Monte Carlo name and a positive
/// interval `[lo, hi]` becomes the factor `uniform = [lo / value, hi / value]` on the
/// plant's actual parameter (the estimate is the new actual value). The base's other
/// Monte Carlo settings (runs, seed, initial and disturbance spreads, parameters not
/// estimated) are kept; a base without `[montecarlo]` starts from [`wmr_core::montecarlo::MonteCarlo::default`].
/// The result is loaded back through [`Scenario::from_toml`], so its validation names any
/// field an estimate made invalid.
pub fn identified(base: &Scenario, id: &Identification) -> Result<Identified, IdentifyError> {
    let refuse = |message: String| IdentifyError::Scenario {
        scenario: base.name.clone(),
        message,
    };
    let mut tree = base.tree();
    let mut montecarlo = base.montecarlo.clone().unwrap_or_default();
    let mut varied = Vec::new();
    let mut not_varied = Vec::new();
    for e in &id.estimates {
        for field in &e.fields {
            set(&mut tree, field, Value::Float(e.value)).map_err(refuse)?;
        }
        let [lo, hi] = e.interval;
        match &e.montecarlo {
            None => not_varied.push((
                e.name.clone(),
                "the plant has no Monte Carlo parameter for it".to_string(),
            )),
            Some(_) if !(lo > 0.0 && e.value > 0.0) => not_varied.push((
                e.name.clone(),
                format!(
                    "its {:.0}% interval [{lo:.4e}, {hi:.4e}] reaches zero: a factor on the \
                     estimate cannot span it",
                    100.0 * id.confidence
                ),
            )),
            Some(name) => {
                let factors = [lo / e.value, hi / e.value];
                montecarlo
                    .parameters
                    .insert(name.clone(), Spread::Uniform(factors));
                varied.push((name.clone(), factors));
            }
        }
    }
    let mc = Value::try_from(&montecarlo)
        .map_err(|e| refuse(format!("the uncertainty set does not serialize: {e}")))?;
    set(&mut tree, "montecarlo", mc).map_err(refuse)?;
    let name = format!("{}-identified", base.name);
    set(&mut tree, "name", Value::String(name.clone())).map_err(refuse)?;
    let description = format!(
        "{} with its {} parameters identified from {}",
        base.name, id.model, id.source
    );
    set(&mut tree, "description", Value::String(description)).map_err(refuse)?;
    let body = toml::to_string(&tree)
        .map_err(|e| refuse(format!("the identified scenario does not serialize: {e}")))?;
    let text = format!("{}{body}", header(base, id, &varied, &not_varied));
    let scenario = Scenario::from_toml(&text, &format!("{name}.toml")).map_err(|e| {
        refuse(format!(
            "the estimates make the scenario invalid: {e}; check the log's columns and units"
        ))
    })?;
    Ok(Identified {
        scenario,
        toml: text,
        varied,
        not_varied,
    })
}

/// The file's opening comment: where the numbers come from.
fn header(
    base: &Scenario,
    id: &Identification,
    varied: &[(String, [f64; 2])],
    not_varied: &[(String, String)],
) -> String {
    let mut lines = vec![
        format!(
            "# `{}` with the {} model's parameters identified by `wmr identify` from {}.",
            base.name, id.model, id.source
        ),
        format!(
            "# Estimates ({:.0}% intervals; nominal and actual set to the estimate):",
            100.0 * id.confidence
        ),
    ];
    for e in &id.estimates {
        lines.push(format!(
            "#   {} = {:.6e} {} (std error {:.2e}; [{:.6e}, {:.6e}])",
            e.name, e.value, e.unit, e.std_error, e.interval[0], e.interval[1]
        ));
    }
    let factors: BTreeMap<_, _> = varied.iter().cloned().collect();
    if !factors.is_empty() {
        lines.push(
            "# [montecarlo.parameters]: the intervals as factors on the estimates.".to_string(),
        );
    }
    for (name, why) in not_varied {
        lines.push(format!("# Not varied: {name}: {why}."));
    }
    lines.push(String::new());
    lines.join("\n") + "\n"
}

/// Sets the value at a dotted path of `tree`, creating the tables on the way.
fn set(tree: &mut Value, path: &str, value: Value) -> Result<(), String> {
    let mut keys: Vec<&str> = path.split('.').collect();
    let last = keys.pop().unwrap_or_default();
    let mut at = tree;
    for key in keys {
        let table = at
            .as_table_mut()
            .ok_or_else(|| format!("`{path}`: `{key}`'s parent is not a table"))?;
        at = table
            .entry(key.to_string())
            .or_insert_with(|| Value::Table(Default::default()));
    }
    at.as_table_mut()
        .ok_or_else(|| format!("`{path}`: its parent is not a table"))?
        .insert(last.to_string(), value);
    Ok(())
}
