//! The page of the identify study: the estimates against the truth, the comparison on the
//! true robot, the times; every number points into `identify.json`.

use super::{Results, SENSOR, WINDOW};
use std::path::PathBuf;
use std::time::Instant;
use wmr_report::html::{Cell, Page, Provenance};
use wmr_report::{OutputError, ResultDir};

/// `dir/index.html` of the study (after [`super::write()`]: its numbers point into
/// `identify.json`).
pub fn page(dir: &ResultDir, r: &Results, started: Instant) -> Result<PathBuf, OutputError> {
    let file = "identify.json";
    let id = &r.identification;
    let estimates: Vec<Vec<Cell>> = id
        .estimates
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let at = |key: &str| format!("/estimates/{i}/{key}");
            let truth = r.true_value(&e.name).unwrap_or(f64::NAN);
            vec![
                Cell::text(format!("{} ({})", e.name, e.unit)),
                Cell::metric(truth, 4, 1.0, file, &at("truth")),
                Cell::metric(e.value, 4, 1.0, file, &at("estimate")),
                Cell::metric(e.std_error, 4, 1.0, file, &at("std_error")),
                Cell::metric(e.interval[0], 4, 1.0, file, &at("interval/0")),
                Cell::metric(e.interval[1], 4, 1.0, file, &at("interval/1")),
                Cell::metric(
                    (e.value - truth) / truth,
                    2,
                    100.0,
                    file,
                    &at("relative_error"),
                ),
            ]
        })
        .collect();
    let comparison: Vec<Vec<Cell>> = r
        .comparison
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let at = |key: &str| format!("/comparison/{i}/{key}");
            let gains = c
                .gains
                .iter()
                .map(|(p, v)| format!("{} = {v:.4}", p.trim_start_matches("dynamic.")))
                .collect::<Vec<_>>()
                .join(", ");
            vec![
                Cell::text(c.law),
                Cell::metric(c.nominal[0], 3, 1.0, file, &at("nominal/mass")),
                Cell::metric(c.nominal[1], 3, 1.0, file, &at("nominal/inertia")),
                Cell::text(gains),
                Cell::metric(c.rms_position, 4, 1e3, file, &at("rms_position")),
                Cell::metric(c.max_position, 4, 1e3, file, &at("max_position")),
                Cell::metric(c.torque_tv, 1, 1.0, file, &at("torque_tv")),
            ]
        })
        .collect();
    let t = &r.tuned[0].problem;
    let not_estimated = if id.not_estimated.is_empty() {
        String::new()
    } else {
        let listed: Vec<String> = id
            .not_estimated
            .iter()
            .map(|(n, why)| format!("{n} ({why})"))
            .collect();
        format!(" Not estimated: {}.", listed.join("; "))
    };
    let mut prov = Provenance::collect("identify", started)
        .scenario(&r.truth)
        .scenario(&r.identified.scenario);
    for tuned in &r.tuned {
        prov = prov.scenario(&tuned.problem.scenario);
    }
    Page::new("wmr: the design loop, log -> identify -> tune")
        .paragraph(format!(
            "The paper's robot (true mass and inertia {} kg and {} kg m^2; the user believes \
             the paper's nominal {} and {}) tracked its path for {:.0} s without the \
             disturbance, its velocity sensor noisy (white, {} m/s on v, {} rad/s on w). \
             From that log ({} samples of the measured v, w and the applied torques, \
             log.csv) `wmr identify` estimated the rigid model's parameters \
             ({:.0}% intervals) in {:.3} s; identified.toml and report.json are its files.{}",
            r.true_value("mass").unwrap_or(f64::NAN),
            r.true_value("inertia").unwrap_or(f64::NAN),
            super::number(&r.believed, "mass").unwrap_or(f64::NAN),
            super::number(&r.believed, "inertia").unwrap_or(f64::NAN),
            r.log.len() as f64 * r.log.dt(),
            SENSOR.velocity_std[0],
            SENSOR.velocity_std[1],
            r.log.len(),
            100.0 * id.confidence,
            r.identify_seconds,
            not_estimated
        ))
        .table(
            Some("the estimates against the truth"),
            &[
                "parameter",
                "truth",
                "estimate",
                "std error",
                "low",
                "high",
                "error (%)",
            ],
            estimates,
        )
        .heading("Tuned on the identified model, and on the true one")
        .paragraph(format!(
            "ASMDC's gains (beta, eps, rho) tuned as `wmr tune` does (CMA-ES, {} evaluations, \
             {} training draws, {} validation draws of the scenario's Monte Carlo set; \
             objective: mean of 1000 rms_position + 1e-4 torque_tv over {}) on the identified \
             scenario (its uncertainty set from the intervals) in {:.1} s, and on the true \
             model (nominal = actual, no parameter uncertainty) in {:.1} s. Then each law, and \
             the paper's untuned ASMDC, ran once on the true robot with the disturbance. The \
             law tuned on the identified model has {:.3} times the RMS position error of the \
             law tuned on the true model.",
            t.tune.budget,
            t.training().runs,
            t.validation().runs,
            WINDOW.0,
            r.tune_seconds[0],
            r.tune_seconds[1],
            r.ratio()
        ))
        .table(
            Some("on the true robot, with the disturbance"),
            &[
                "law",
                "nominal mass (kg)",
                "nominal inertia (kg m^2)",
                "gains",
                "RMS e_p 15-30 s (mm)",
                "max e_p 15-30 s (mm)",
                "torque TV 15-30 s (N m)",
            ],
            comparison,
        )
        .provenance(prov.seed(format!(
            "sensor seed {}; training and optimizer seed {}, validation seed {}",
            SENSOR.seed,
            t.training().seed,
            t.validation().seed
        )))
        .write(dir)
}
