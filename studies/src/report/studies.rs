//! The reports of the programs: `paper`, `compare` (and `compare --tuned`), `robustness` and
//! `wmr montecarlo`.

use super::{animation, Cell, ClaimLine, Mover, Provenance, Report};
use crate::compare::{tuned, Case, Row, AFTER};
use crate::error::StudyError;
use crate::montecarlo::Study;
use crate::paper::{Claim, LawRun, DISTURBANCE_ONSET};
use crate::plot::PALETTE;
use crate::results::ResultDir;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use wmr_core::Scenario;
use wmr_tuner as tune;

/// The SVG files `prefix*.svg` staged in `dir` (not in subfolders), by name.
fn svgs(dir: &ResultDir, prefix: &str) -> Result<Vec<(String, String)>, StudyError> {
    dir.files()
        .into_iter()
        .filter(|n| n.starts_with(prefix) && n.ends_with(".svg") && !n.contains('/'))
        .map(|n| Ok((n.clone(), dir.read(&n)?)))
        .collect()
}

fn seeds_of(s: &Scenario) -> String {
    if s.sim.sensor.is_ideal() {
        format!("{}: none (no sensor noise: deterministic)", s.name)
    } else {
        format!("{}: sensor noise seed {}", s.name, s.sim.sensor.seed)
    }
}

/// `dir/index.html` of the paper study: the window table (numbers from each run's
/// `metrics.json`), the claims, Figs 3 and 4 (the SVG files `figure` wrote in `dir`), the
/// robots animated, and the provenance.
pub fn paper(
    dir: &ResultDir,
    runs: &[&LawRun],
    claims: &[Claim],
    started: Instant,
) -> Result<PathBuf, StudyError> {
    let headers = [
        "scenario",
        "RMS e_p 5-10 s (mm)",
        "max e_p 5-10 s (mm)",
        "RMS e_p 15-30 s (mm)",
        "max e_p 15-30 s (mm)",
        "torque TV 0-30 s (N m)",
        "peak torque 0-30 s (N m)",
        "energy 0-30 s (N^2 m^2 s)",
    ];
    let mut rows = vec![];
    for r in runs {
        let windows = r.varied.metrics.results();
        let file = format!("{}/metrics.json", r.scenario.name);
        let at = |name: &str| windows.iter().position(|w| w.name == name);
        let cell = |window: &str, path: &str, decimals: usize, scale: f64| {
            let Some(i) = at(window) else {
                return Cell::text("-");
            };
            let w = &windows[i];
            let v = match path {
                "position/rms" => w.position.rms,
                "position/max" => w.position.max,
                "commanded/tv" => w.commanded.tv,
                "commanded/peak" => w.commanded.peak,
                _ => w.commanded.energy,
            };
            Cell::metric(v, decimals, scale, &file, &format!("/windows/{i}/{path}"))
        };
        rows.push(vec![
            Cell::text(&r.scenario.name),
            cell("5-10s", "position/rms", 3, 1e3),
            cell("5-10s", "position/max", 3, 1e3),
            cell("15-30s", "position/rms", 3, 1e3),
            cell("15-30s", "position/max", 3, 1e3),
            cell("all", "commanded/tv", 1, 1.0),
            cell("all", "commanded/peak", 2, 1.0),
            cell("all", "commanded/energy", 2, 1.0),
        ]);
    }
    let caption = |name: &str| {
        let what = [
            ("a_xy", "trajectory in the plane"),
            ("b_errors", "tracking errors e1, e2 (m), e3 (rad)"),
            ("c_torques", "wheel torques"),
            ("d_v", "linear velocity and its command"),
            ("d_w", "angular velocity and its command"),
            ("e_gamma", "adaptive gains"),
        ]
        .iter()
        .find(|(k, _)| name.contains(k))
        .map(|(_, w)| *w)
        .unwrap_or("");
        format!("{name}: {what}")
    };
    let fig = |prefix: &str| -> Result<Vec<(String, String)>, StudyError> {
        Ok(svgs(dir, prefix)?
            .into_iter()
            .map(|(n, s)| (caption(&n), s))
            .collect())
    };
    let traces: Vec<_> = runs
        .iter()
        .map(|r| {
            let c = |n: &str| r.trace().column(n).unwrap_or_default();
            (r.scenario.name.clone(), c("t"), c("x"), c("y"), c("phi"))
        })
        .collect();
    let movers: Vec<Mover> = traces
        .iter()
        .enumerate()
        .map(|(i, (name, t, x, y, phi))| Mover {
            label: name.clone(),
            color: PALETTE[i % (PALETTE.len() - 1)],
            t,
            x,
            y,
            phi,
        })
        .collect();
    let animated = runs.first().map(|r| {
        let c = |n: &str| r.trace().column(n).unwrap_or_default();
        let (t, xr, yr) = (c("t"), c("xr"), c("yr"));
        animation(
            "The robots (triangles at their poses) following the reference point (dot) along the \
             reference path (dashed), 300 frames over the run, in real time.",
            &t,
            (&xr, &yr),
            &movers,
            Some(DISTURBANCE_ONSET),
            300,
        )
    });
    let mut prov = Provenance::collect("paper", started);
    for r in runs {
        prov = prov.scenario(&r.scenario).seed(seeds_of(&r.scenario));
    }
    let report = Report::new("wmr: Koubaa et al. (2015), the paper study")
        .paragraph(
            "Backstepping kinematic law with SMDC (sgn), SMDC (atan, eq 23) and ASMDC torque laws; \
             plant mass 4 -> 6 kg, inertia 3.75 -> 5 kg m^2 against the nominal model; \
             disturbance delta = (2 sin 3t, 2 cos 3t) for t > 10 s. e_p = sqrt(e1^2 + e2^2); \
             TV = sum |tau_k - tau_(k-1)| over both wheels.",
        )
        .heading("Window metrics")
        .table(None, &headers, rows)
        .heading("The paper's claims")
        .claims(
            claims
                .iter()
                .map(|c| ClaimLine {
                    label: format!("claim {}", c.number),
                    statement: c.statement.to_string(),
                    pass: c.pass,
                    detail: c.detail.clone(),
                })
                .collect(),
        )
        .heading("Animation")
        .html(animated.unwrap_or_default())
        .heading("Fig. 3: SMDC (sgn)")
        .figures(fig("fig3")?)
        .heading("Fig. 4: ASMDC")
        .figures(fig("fig4")?)
        .provenance(prov);
    report.write(dir)
}

/// `dir/index.html` of the comparison study: one table and its figures (the `plots` files
/// in `dir`) per scenario.
pub fn compare(
    dir: &ResultDir,
    cases: &[Case],
    rows: &[Row],
    plots: &[String],
    started: Instant,
) -> Result<PathBuf, StudyError> {
    let headers = [
        "kinematic",
        "dynamic",
        "RMS e_p >15 s (mm)",
        "max e_p >15 s (mm)",
        "max abs e3 >15 s (mrad)",
        "torque TV (N m)",
        "peak abs tau (N m)",
        "energy (N^2 m^2 s)",
        "diverged",
        "step (ns)",
    ];
    let mut report = Report::new("wmr: every law pair compared").paragraph(format!(
        "Every kinematic x torque law pair on each scenario; errors after {AFTER} s, torques \
         (as applied) over the whole run; step is the mean time of one controller step. \
         The numbers are those of compare.csv (SI units there)."
    ));
    let mut prov = Provenance::collect("compare", started);
    for case in cases {
        let table: Vec<Vec<Cell>> = rows
            .iter()
            .filter(|r| r.case == case.name)
            .map(|r| {
                let mut row = vec![Cell::text(r.kinematic), Cell::text(r.dynamic)];
                match &r.diverged {
                    Some(e) => {
                        row.extend((0..6).map(|_| Cell::text("-")));
                        row.push(Cell::text(format!("YES: {e}")));
                    }
                    None => {
                        row.extend([
                            Cell::number(r.rms_after, 3, 1e3),
                            Cell::number(r.max_after, 3, 1e3),
                            Cell::number(r.max_e3_after, 3, 1e3),
                            Cell::number(r.torque_tv, 1, 1.0),
                            Cell::number(r.peak_torque, 2, 1.0),
                            Cell::number(r.energy, 2, 1.0),
                            Cell::text("no"),
                        ]);
                    }
                }
                row.push(Cell::number(r.step_ns, 0, 1.0));
                row
            })
            .collect();
        // Each file once (a file may be listed more than once).
        let mut seen = std::collections::HashSet::new();
        let figures = plots
            .iter()
            .filter(|f| f.starts_with(&format!("{}-", case.name)) && seen.insert(f.as_str()))
            .map(|f| Ok((f.clone(), dir.read(f)?)))
            .collect::<Result<Vec<_>, StudyError>>()?;
        report = report
            .heading(format!("{} ({})", case.name, case.what))
            .table(None, &headers, table)
            .figures(figures);
        prov = prov.scenario(&case.scenario).seed(seeds_of(&case.scenario));
    }
    report.provenance(prov).write(dir)
}

/// One Monte Carlo study of a report: its base scenario, its results, and the folder
/// (relative to the report's) where `runs.csv`, `summary.json` and `histogram.svg` are.
pub struct McEntry<'a> {
    pub scenario: &'a Scenario,
    pub study: &'a Study,
    pub subdir: &'a str,
}

/// `dir/index.html` of Monte Carlo studies (`wmr montecarlo`, `robustness`): the summary
/// table (numbers from each `summary.json`), the success intervals, the histograms, an
/// optional verdict.
pub fn montecarlo(
    dir: &ResultDir,
    program: &str,
    entries: &[McEntry],
    verdict: Option<&str>,
    started: Instant,
) -> Result<PathBuf, StudyError> {
    let join = |sub: &str, f: &str| {
        if sub.is_empty() || sub == "." {
            f.to_string()
        } else {
            format!("{sub}/{f}")
        }
    };
    let headers = [
        "scenario",
        "runs",
        "seed",
        "diverged",
        "mean (mm)",
        "p5 (mm)",
        "median (mm)",
        "p95 (mm)",
        "max (mm)",
        "threshold (mm)",
        "successes",
        "P(success)",
        "95% CI low",
        "95% CI high",
    ];
    let mut rows = vec![];
    let mut intervals = vec![];
    let mut prov = Provenance::collect(program, started);
    for e in entries {
        let s = e.study.summary();
        let file = join(e.subdir, "summary.json");
        let m = |v: f64, d: usize, scale: f64, p: &str| Cell::metric(v, d, scale, &file, p);
        rows.push(vec![
            Cell::text(&s.scenario),
            m(s.runs as f64, 0, 1.0, "/runs"),
            m(s.seed as f64, 0, 1.0, "/seed"),
            m(s.diverged as f64, 0, 1.0, "/diverged"),
            m(s.post_max_mean, 3, 1e3, "/post_max_mean"),
            m(s.post_max_p05, 3, 1e3, "/post_max_p05"),
            m(s.post_max_p50, 3, 1e3, "/post_max_p50"),
            m(s.post_max_p95, 3, 1e3, "/post_max_p95"),
            m(s.post_max_max, 3, 1e3, "/post_max_max"),
            m(s.threshold, 3, 1e3, "/threshold"),
            m(s.successes as f64, 0, 1.0, "/successes"),
            m(s.success_probability, 3, 1.0, "/success_probability"),
            m(s.ci95.0, 3, 1.0, "/ci95/0"),
            m(s.ci95.1, 3, 1.0, "/ci95/1"),
        ]);
        intervals.push((s.scenario.clone(), s.success_probability, s.ci95));
        let mut full = e.scenario.clone();
        full.montecarlo = Some(e.study.spec.clone());
        prov = prov.scenario(&full).seed(format!(
            "{}: Monte Carlo seed {} (run i draws from ChaCha8 stream i)",
            s.scenario, s.seed
        ));
    }
    let first = entries.first().map(|e| e.study.summary());
    let mut report = Report::new(format!("wmr: Monte Carlo robustness ({program})"));
    if let Some(s) = &first {
        report = report.paragraph(format!(
            "Each run draws the plant, the disturbance, the initial pose and the sensor seed from \
             the uncertainty set (the [montecarlo] table of each scenario below). A run succeeds \
             when it completes and its max position error after {} s is below {} mm; the \
             interval is the exact (Clopper-Pearson) 95% interval of the success probability.",
            s.transient,
            s.threshold * 1e3
        ));
    }
    report = report
        .heading("Summary")
        .table(
            Some("max position error after the transient, over completed runs"),
            &headers,
            rows,
        )
        .figure(
            "success probability with its 95% Clopper-Pearson interval",
            &interval_svg(&intervals),
        );
    if let Some(v) = verdict {
        report = report.paragraph(v);
    }
    let mut hist = vec![];
    for e in entries {
        let name = join(e.subdir, "histogram.svg");
        hist.push((format!("{}: {name}", e.study.scenario), dir.read(&name)?));
    }
    report
        .heading("Histograms")
        .figures(hist)
        .provenance(prov)
        .write(dir)
}

/// `dir/index.html` of the robustness study: each study's files are in `dir/<scenario name>/`.
pub fn robustness(
    dir: &ResultDir,
    scenarios: &[Scenario],
    studies: &[Study],
    verdict: &str,
    started: Instant,
) -> Result<PathBuf, StudyError> {
    let entries: Vec<McEntry> = scenarios
        .iter()
        .zip(studies)
        .map(|(scenario, study)| McEntry {
            scenario,
            study,
            subdir: &study.scenario,
        })
        .collect();
    let verdict = format!("verdict: {verdict}");
    montecarlo(dir, "robustness", &entries, Some(&verdict), started)
}

/// Success probabilities with their intervals on a 0-1 axis, one line each.
fn interval_svg(rows: &[(String, f64, (f64, f64))]) -> String {
    let (w, left, right) = (900.0, 200.0, 30.0);
    let h = 60.0 + 44.0 * rows.len() as f64;
    let x = |p: f64| left + (w - left - right) * p.clamp(0.0, 1.0);
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
         font-family=\"system-ui, -apple-system, 'Segoe UI', Roboto, Arial, sans-serif\" font-size=\"14\">\
         <rect width=\"{w}\" height=\"{h}\" fill=\"#fff\"/>"
    );
    let axis = h - 36.0;
    for k in 0..=10 {
        let p = k as f64 / 10.0;
        let _ = write!(
            o,
            "<line x1=\"{0:.1}\" y1=\"10\" x2=\"{0:.1}\" y2=\"{axis:.1}\" stroke=\"#eee\"/>\
             <text x=\"{0:.1}\" y=\"{1:.1}\" text-anchor=\"middle\">{p:.1}</text>",
            x(p),
            axis + 16.0
        );
    }
    let _ = write!(
        o,
        "<line x1=\"{left}\" y1=\"{axis:.1}\" x2=\"{:.1}\" y2=\"{axis:.1}\" stroke=\"#666\"/>\
         <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">P(success)</text>",
        w - right,
        (left + w - right) / 2.0,
        axis + 32.0
    );
    for (i, (name, p, (lo, hi))) in rows.iter().enumerate() {
        let y = 30.0 + 44.0 * i as f64;
        let c = PALETTE[i % PALETTE.len()];
        let col = format!("rgb({},{},{})", c.0, c.1, c.2);
        let (xl, xh, xp) = (x(*lo), x(*hi), x(*p));
        let (tx, ty, a, b, c) = (left - 10.0, y + 5.0, y - 7.0, y + 7.0, y - 10.0);
        let name = super::escape(name);
        // The label centred on the point, or ending at it near the right edge.
        let (tx2, anchor) = if xp > w - right - 90.0 {
            (xp + 6.0, "end")
        } else {
            (xp, "middle")
        };
        let _ = write!(
            o,
            "<text x=\"{tx:.1}\" y=\"{ty:.1}\" text-anchor=\"end\">{name}</text>\
             <line x1=\"{xl:.1}\" y1=\"{y:.1}\" x2=\"{xh:.1}\" y2=\"{y:.1}\" stroke=\"{col}\" stroke-width=\"3\"/>\
             <line x1=\"{xl:.1}\" y1=\"{a:.1}\" x2=\"{xl:.1}\" y2=\"{b:.1}\" stroke=\"{col}\" stroke-width=\"2\"/>\
             <line x1=\"{xh:.1}\" y1=\"{a:.1}\" x2=\"{xh:.1}\" y2=\"{b:.1}\" stroke=\"{col}\" stroke-width=\"2\"/>\
             <circle cx=\"{xp:.1}\" cy=\"{y:.1}\" r=\"5\" fill=\"{col}\"/>\
             <text x=\"{tx2:.1}\" y=\"{c:.1}\" text-anchor=\"{anchor}\" font-size=\"12\">{p:.3} [{lo:.3}, {hi:.3}]</text>"
        );
    }
    o.push_str("</svg>");
    o
}

/// `dir/index.html` of the tuned comparison: per scenario, a table of every law at its
/// default and its tuned gains (the training objective and the validation metrics, each number
/// pointing into `tuned.json`), and the tuned gains.
pub fn compare_tuned(
    dir: &ResultDir,
    cases: &[Case],
    entries: &[tuned::Entry],
    settings: &tuned::Settings,
    started: Instant,
) -> Result<PathBuf, StudyError> {
    let file = "tuned.json";
    let mut headers = vec!["law", "gains"];
    headers.extend(tuned::COLUMNS);
    let (t, v) = (settings.training(), settings.validation());
    let mut report = Report::new("wmr: torque laws compared tuned").paragraph(format!(
        "Each torque law, with the paper's backstepping, tuned by CMA-ES with the same \
         objective (mean over the draws of 1000 rms_position + 1e-4 torque_tv after {AFTER} s), \
         the same budget ({} evaluations, the default gains first) and the same {} training \
         draws (seed {}); then its default and tuned gains scored on {} held-out validation \
         draws (seed {}). Metrics are means over the draws of the window after {AFTER} s; the \
         numbers are those of tuned.json (tuned.csv in SI units).",
        settings.budget, t.runs, t.seed, v.runs, v.seed
    ));
    let mut prov = Provenance::collect("compare --tuned", started);
    for case in cases.iter().filter(|c| tuned::SCENARIOS.contains(&c.name)) {
        let mut rows = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            if e.case != case.name {
                continue;
            }
            for gains in ["default", "tuned"] {
                let side = if gains == "default" {
                    &e.assessment.initial
                } else {
                    &e.assessment.tuned
                };
                let (train, val) = (&side.training, &side.validation);
                let at = |draws: &str, key: &str| format!("/entries/{i}/{gains}/{draws}/{key}");
                let cell = |s: &tune::Scores, draws: &str, name: &str, d: usize, scale: f64| {
                    let k = tune::metric_names().iter().position(|n| n == name);
                    match k.map(|k| s.metrics[k]).filter(|v| v.is_finite()) {
                        Some(v) => {
                            Cell::metric(v, d, scale, file, &at(draws, &format!("metrics/{name}")))
                        }
                        None => Cell::text("-"),
                    }
                };
                let objective = |s: &tune::Scores, draws: &str| {
                    if s.objective.is_finite() {
                        Cell::metric(s.objective, 4, 1.0, file, &at(draws, "objective"))
                    } else {
                        Cell::text("-")
                    }
                };
                rows.push(vec![
                    Cell::text(e.law),
                    Cell::text(if gains == "default" {
                        "default".to_string()
                    } else {
                        tuned::gains_text(e)
                    }),
                    objective(train, "training"),
                    objective(val, "validation"),
                    cell(val, "validation", "rms_position", 4, 1e3),
                    cell(val, "validation", "max_position", 3, 1e3),
                    cell(val, "validation", "torque_tv", 1, 1.0),
                    cell(val, "validation", "peak_torque", 2, 1.0),
                    cell(val, "validation", "success_probability", 0, 100.0),
                    Cell::metric(
                        val.diverged as f64,
                        0,
                        1.0,
                        file,
                        &at("validation", "diverged"),
                    ),
                ]);
            }
        }
        report = report
            .heading(format!("{} ({}), tuned", case.name, case.what))
            .table(None, &headers, rows);
        prov = prov.scenario(&case.scenario);
    }
    report
        .provenance(prov.seed(format!(
            "training and optimizer seed {}, validation seed {}",
            t.seed, v.seed
        )))
        .write(dir)
}
