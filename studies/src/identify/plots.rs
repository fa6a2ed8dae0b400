//! The identification's two figures: `fit.svg` (each output measured, simulated by the
//! model's output-error fit, and replayed by `wmr`'s own plant) and `residuals.svg` (each
//! output's residual over time and its autocorrelation), panels stacked in one SVG.

use super::Results;
use std::fmt::Write as _;
use wmr_identify::{OutputFit, Signal};
use wmr_report::html::inline_svg;
use wmr_report::plot::{render_svg, Panel, Series, PALETTE};
use wmr_report::OutputError;

/// One panel's size in pixels.
const PANEL: (u32, u32) = (900, 340);

/// The most lags of the autocorrelation drawn.
const MAX_LAG: usize = 400;

/// `fit.svg`: per output, the measured samples, the fit's simulation
/// ([`OutputFit::simulated`]) and the replay of the identified scenario's plant
/// ([`wmr_identify::replay`]) at the fit's times.
pub fn fit_svg(r: &Results) -> Result<String, String> {
    let id = &r.identification;
    let mut panels = Vec::new();
    for fit in &id.fits {
        let replayed = r.replayed(fit.signal);
        let mut series = vec![
            Series::solid("measured", &id.time, &fit.measured, PALETTE[0]),
            Series::dashed(
                "model (output-error fit)",
                &id.time,
                &fit.simulated,
                PALETTE[1],
            ),
        ];
        if let Some(y) = &replayed {
            series.push(Series::dashed(
                "wmr plant replayed on the log's inputs",
                &id.time,
                y,
                PALETTE[2],
            ));
        }
        panels.push(render_svg(
            &Panel {
                title: format!(
                    "{}: measured and simulated (residual RMS {:.3e} {})",
                    fit.signal,
                    fit.residual_rms,
                    fit.signal.unit()
                ),
                x_label: "t (s)".into(),
                y_label: label(fit.signal),
                series,
                markers: Vec::new(),
            },
            PANEL,
        )?);
    }
    Ok(stack(&panels, 1))
}

/// `residuals.svg`: per output, `measured - simulated` over time, and its sample
/// autocorrelation `rho(l) = sum_k e_k e_{k+l} / sum_k e_k^2` (of the centred residual) with
/// the white-noise band `+- 1.96 / sqrt(n)`: a residual inside the band is white, one
/// outside it is coloured (what the autocorrelation-consistent standard errors allow for).
pub fn residuals_svg(r: &Results) -> Result<String, String> {
    let id = &r.identification;
    let mut panels = Vec::new();
    for fit in &id.fits {
        let e = residual(fit);
        panels.push(render_svg(
            &Panel {
                title: format!("{}: residual (measured - model)", fit.signal),
                x_label: "t (s)".into(),
                y_label: label(fit.signal),
                series: vec![Series::solid("residual", &id.time, &e, PALETTE[0])],
                markers: Vec::new(),
            },
            PANEL,
        )?);
        let rho = autocorrelation(&e, MAX_LAG.min(e.len() / 4));
        let lags: Vec<f64> = (0..rho.len())
            .map(|l| l as f64 * id.diagnostics.dt)
            .collect();
        let band = 1.96 / (e.len().max(1) as f64).sqrt();
        let (hi, lo) = (vec![band; rho.len()], vec![-band; rho.len()]);
        panels.push(render_svg(
            &Panel {
                title: format!("{}: residual autocorrelation", fit.signal),
                x_label: "lag (s)".into(),
                y_label: "autocorrelation".into(),
                series: vec![
                    Series::solid("autocorrelation", &lags, &rho, PALETTE[0]),
                    Series::dashed("+1.96/sqrt(n): white noise's 95%", &lags, &hi, PALETTE[5]),
                    Series::dashed("-1.96/sqrt(n)", &lags, &lo, PALETTE[5]),
                ],
                markers: Vec::new(),
            },
            PANEL,
        )?);
    }
    Ok(stack(&panels, 2))
}

/// The y axis label of `signal`: its name and unit.
fn label(signal: Signal) -> String {
    format!("{} ({})", signal, signal.unit())
}

/// `measured - simulated`, sample by sample.
fn residual(fit: &OutputFit) -> Vec<f64> {
    fit.measured
        .iter()
        .zip(&fit.simulated)
        .map(|(m, s)| m - s)
        .collect()
}

/// The sample autocorrelation of `e` (centred) at lags `0..=max_lag`; all zero for a
/// constant `e`.
fn autocorrelation(e: &[f64], max_lag: usize) -> Vec<f64> {
    let n = e.len();
    let mean = e.iter().sum::<f64>() / n.max(1) as f64;
    let c: Vec<f64> = e.iter().map(|x| x - mean).collect();
    let c0: f64 = c.iter().map(|x| x * x).sum();
    (0..=max_lag.min(n.saturating_sub(1)))
        .map(|l| {
            if c0 > 0.0 {
                c[..n - l]
                    .iter()
                    .zip(&c[l..])
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    / c0
            } else {
                0.0
            }
        })
        .collect()
}

/// The SVG documents `panels` (each [`PANEL`] in size) laid out `columns` to a row, as one
/// SVG document.
fn stack(panels: &[String], columns: usize) -> String {
    let (w, h) = PANEL;
    let rows = panels.len().div_ceil(columns).max(1);
    let (width, height) = (w as usize * columns, h as usize * rows);
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\"><rect width=\"{width}\" height=\"{height}\" fill=\"#fff\"/>"
    );
    for (i, svg) in panels.iter().enumerate() {
        let (x, y) = ((i % columns) * w as usize, (i / columns) * h as usize);
        let _ = write!(
            o,
            "<g transform=\"translate({x},{y})\">{}</g>",
            inline_svg(svg)
        );
    }
    o.push_str("</svg>");
    o
}

/// Stages `fit.svg` and `residuals.svg` of `r` in `dir`.
pub fn write(dir: &wmr_report::ResultDir, r: &Results) -> Result<(), OutputError> {
    for (name, svg) in [("fit.svg", fit_svg(r)), ("residuals.svg", residuals_svg(r))] {
        let svg = svg.map_err(|message| OutputError::Plot {
            path: dir.target().join(name),
            message,
        })?;
        dir.write(name, svg.as_bytes())?;
    }
    Ok(())
}
