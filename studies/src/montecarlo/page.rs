//! The page of Monte Carlo studies (`wmr montecarlo`, `wmr merge`, `robustness`): the summary
//! table (numbers from each `summary.json`), the success probabilities with their intervals,
//! the histograms, an optional verdict.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use wmr_batch::Study;
use wmr_core::Scenario;
use wmr_report::html::{escape, Cell, Page, Provenance};
use wmr_report::plot::PALETTE;
use wmr_report::{OutputError, ResultDir};

/// One Monte Carlo study of a report: its base scenario, its results, and the folder
/// (relative to the report's) where `runs.csv`, `summary.json` and `histogram.svg` are.
pub struct McEntry<'a> {
    /// The study's base scenario.
    pub scenario: &'a Scenario,
    /// Its results.
    pub study: &'a Study,
    /// Its files' folder, relative to the page's (empty for the same folder).
    pub subdir: &'a str,
}

/// `dir/index.html` of Monte Carlo studies (`wmr montecarlo`, `robustness`): the summary
/// table (numbers from each `summary.json`), the success intervals, the histograms, an
/// optional verdict.
pub fn page(
    dir: &ResultDir,
    program: &str,
    entries: &[McEntry],
    verdict: Option<&str>,
    started: Instant,
) -> Result<PathBuf, OutputError> {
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
    let mut report = Page::new(format!("wmr: Monte Carlo robustness ({program})"));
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
        let name = escape(name);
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
