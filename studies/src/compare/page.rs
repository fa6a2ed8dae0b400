//! The page of the comparison study: per scenario, the table of every law pair (the numbers
//! of compare.csv) and its figures.

use super::{Case, Row, AFTER};
use std::path::PathBuf;
use std::time::Instant;
use wmr_report::html::{sensor_seed, Cell, Page, Provenance};
use wmr_report::{OutputError, ResultDir};

/// `dir/index.html` of the comparison study: one table and its figures (the `plots` files
/// in `dir`) per scenario.
pub fn page(
    dir: &ResultDir,
    cases: &[Case],
    rows: &[Row],
    plots: &[String],
    started: Instant,
) -> Result<PathBuf, OutputError> {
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
    let mut report = Page::new("wmr: every law pair compared").paragraph(format!(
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
            .collect::<Result<Vec<_>, OutputError>>()?;
        report = report
            .heading(format!("{} ({})", case.name, case.what))
            .table(None, &headers, table)
            .figures(figures);
        prov = prov
            .scenario(&case.scenario)
            .seed(sensor_seed(&case.scenario));
    }
    report.provenance(prov).write(dir)
}
