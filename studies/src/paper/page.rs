//! The page of the paper study: the window table (numbers from each run's `metrics.json`),
//! the claims, Figs 3 and 4, the robots animated, the provenance.

use super::{Claim, LawRun, DISTURBANCE_ONSET};
use std::path::PathBuf;
use std::time::Instant;
use wmr_report::html::{
    animation, sensor_seed, staged_svgs, Cell, ClaimLine, Mover, Page, Provenance,
};
use wmr_report::plot::PALETTE;
use wmr_report::{OutputError, ResultDir};

/// `dir/index.html` of the paper study: the window table (numbers from each run's
/// `metrics.json`), the claims, Figs 3 and 4 (the SVG files `figure` wrote in `dir`), the
/// robots animated, and the provenance.
pub fn page(
    dir: &ResultDir,
    runs: &[&LawRun],
    claims: &[Claim],
    started: Instant,
) -> Result<PathBuf, OutputError> {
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
    let fig = |prefix: &str| -> Result<Vec<(String, String)>, OutputError> {
        Ok(staged_svgs(dir, prefix)?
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
        prov = prov.scenario(&r.scenario).seed(sensor_seed(&r.scenario));
    }
    let report = Page::new("wmr: Koubaa et al. (2015), the paper study")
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
