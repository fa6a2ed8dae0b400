//! The paper study: Koubaa et al. (2015), section 4, Figs 3 and 4, and the four claims of
//! docs/model.md checked on the traces.

pub mod page;

use crate::error::StudyError;
use wmr_core::{Scenario, Trace, WindowMetrics};
use wmr_report::output::{self, RunOutput};
use wmr_report::plot::{self, Panel, Series, PALETTE};
use wmr_report::{OutputError, ResultDir};
use wmr_scenarios::UnknownScenario;

/// Onset of the paper's disturbance (s).
pub const DISTURBANCE_ONSET: f64 = 10.0;

/// One law of the study: the scenario, its run, and the same law on the unvaried plant
/// (actual = nominal parameters), which claim 1 compares against.
pub struct LawRun {
    /// The built-in scenario.
    pub scenario: Scenario,
    /// Its run on the varied plant (traced).
    pub varied: RunOutput,
    /// Its run on the exact plant (metrics only).
    pub exact: RunOutput,
}

impl LawRun {
    /// Runs the built-in `name` on the varied and on the exact plant.
    pub fn new(name: &str) -> Result<Self, StudyError> {
        let scenario = wmr_scenarios::builtin(name).ok_or_else(|| UnknownScenario::new(name))?;
        let varied = output::run(&scenario, true);
        let exact = output::run(&wmr_scenarios::with_exact_plant(&scenario), false);
        for (o, what) in [(&varied, "varied"), (&exact, "exact")] {
            if let Err(e) = &o.result {
                return Err(OutputError::Run {
                    what: format!("{name} ({what} plant)"),
                    error: e.clone(),
                }
                .into());
            }
        }
        Ok(Self {
            scenario,
            varied,
            exact,
        })
    }

    fn window(outcome: &RunOutput, name: &str) -> WindowMetrics {
        outcome
            .metrics
            .window(name)
            .unwrap_or_else(|| panic!("the paper scenarios define window `{name}`"))
    }

    /// The trace of the run on the varied plant.
    pub fn trace(&self) -> &Trace {
        self.varied
            .trace
            .as_ref()
            .expect("LawRun::new traces the varied run")
    }

    /// The metrics of the window before the disturbance, 5-10 s.
    pub fn pre(&self) -> WindowMetrics {
        Self::window(&self.varied, "5-10s")
    }
    /// The metrics of the window after the disturbance's transient, 15-30 s.
    pub fn post(&self) -> WindowMetrics {
        Self::window(&self.varied, "15-30s")
    }
    /// The metrics of the whole run.
    pub fn all(&self) -> WindowMetrics {
        Self::window(&self.varied, "all")
    }
}

/// One claim of the paper, checked.
#[derive(Clone, Debug)]
pub struct Claim {
    /// Its number in docs/model.md, 1 to 4.
    pub number: u8,
    /// What the paper claims.
    pub statement: &'static str,
    /// Whether the traces bear it out.
    pub pass: bool,
    /// The numbers behind the verdict and the thresholds applied.
    pub detail: String,
}

/// The four claims of the paper (section 4; docs/model.md), as measurable checks:
///
/// 1. Before the disturbance, parameter variation barely matters: for each law the RMS
///    position error over 5-10 s is below 5 mm and within 1 mm of the same law on the exact
///    (unvaried) plant.
/// 2. After 10 s SMDC degrades markedly and ASMDC stays small: SMDC's RMS over 15-30 s is more
///    than twice its 5-10 s RMS and more than 5 times ASMDC's; ASMDC's is below 1 mm.
/// 3. ASMDC's torques are far smoother: its torque total variation over the run is below a
///    tenth of SMDC's.
/// 4. The adaptive gains settle to finite values: each `gamma_hat_i` is finite and grows by less
///    than 1% of its final value over the last 5 s.
pub fn claims(smdc: &LawRun, asmdc: &LawRun) -> Vec<Claim> {
    let mm = 1e3;
    let pre_exact = |r: &LawRun| LawRun::window(&r.exact, "5-10s").position.rms;
    let (s_pre, a_pre) = (smdc.pre().position.rms, asmdc.pre().position.rms);
    let (s_pre_x, a_pre_x) = (pre_exact(smdc), pre_exact(asmdc));
    let c1 = s_pre < 5e-3
        && a_pre < 5e-3
        && (s_pre - s_pre_x).abs() < 1e-3
        && (a_pre - a_pre_x).abs() < 1e-3;
    let (s_post, a_post) = (smdc.post().position.rms, asmdc.post().position.rms);
    let c2 = s_post > 2.0 * s_pre && s_post > 5.0 * a_post && a_post < 1e-3;
    let (s_tv, a_tv) = (smdc.all().commanded.tv, asmdc.all().commanded.tv);
    let c3 = a_tv < 0.1 * s_tv;
    let growth = gamma_growth(asmdc.trace(), 25.0);
    let c4 = growth.iter().all(|g| g.0.is_finite() && g.1 < 0.01);
    vec![
        Claim {
            number: 1,
            statement: "before the disturbance, parameter variation barely matters: both laws track",
            pass: c1,
            detail: format!(
                "RMS position error 5-10 s: SMDC {:.3} mm (exact plant {:.3}), ASMDC {:.3} mm (exact plant {:.3}); need < 5 mm and within 1 mm of the exact plant",
                s_pre * mm, s_pre_x * mm, a_pre * mm, a_pre_x * mm
            ),
        },
        Claim {
            number: 2,
            statement: "after 10 s, SMDC's tracking degrades markedly; ASMDC's stays small",
            pass: c2,
            detail: format!(
                "RMS position error 15-30 s: SMDC {:.3} mm ({:.1}x its 5-10 s value, {:.1}x ASMDC's), ASMDC {:.3} mm; need > 2x, > 5x, and ASMDC < 1 mm",
                s_post * mm, s_post / s_pre, s_post / a_post, a_post * mm
            ),
        },
        Claim {
            number: 3,
            statement: "ASMDC's torques are far smoother than SMDC's (sgn chatters)",
            pass: c3,
            detail: format!(
                "torque total variation 0-30 s: SMDC {s_tv:.1} N m, ASMDC {a_tv:.1} N m (ratio {:.1}); need ASMDC < SMDC / 10",
                s_tv / a_tv
            ),
        },
        Claim {
            number: 4,
            statement: "the adaptive gains settle to finite values",
            pass: c4,
            detail: format!(
                "gamma_hat(30 s) = ({:.3}, {:.3}), growth over 25-30 s = ({:.2}%, {:.2}%) of the final value; need finite and < 1%",
                growth[0].0, growth[1].0, growth[0].1 * 100.0, growth[1].1 * 100.0
            ),
        },
    ]
}

/// For each adaptive gain: its final value and its growth since `since` relative to it.
fn gamma_growth(trace: &Trace, since: f64) -> [(f64, f64); 2] {
    let t = trace.column("t").unwrap_or_default();
    let k = t.iter().position(|&x| x >= since - 1e-9).unwrap_or(0);
    ["gamma1", "gamma2"].map(|name| {
        let g = trace.column(name).unwrap_or_default();
        match (g.get(k), g.last()) {
            (Some(&a), Some(&b)) => (b, if b > 0.0 { (b - a) / b } else { f64::INFINITY }),
            _ => (f64::NAN, f64::INFINITY),
        }
    })
}

/// The window table: one row per run.
pub fn table(runs: &[&LawRun]) -> String {
    let mut s = String::from(
        "| scenario | RMS e_p 5-10 s (mm) | max e_p 5-10 s (mm) | RMS e_p 15-30 s (mm) | max e_p 15-30 s (mm) | torque TV (N m) | peak torque (N m) |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in runs {
        let (pre, post, all) = (r.pre(), r.post(), r.all());
        s += &format!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} | {:.2} |\n",
            r.scenario.name,
            pre.position.rms * 1e3,
            pre.position.max * 1e3,
            post.position.rms * 1e3,
            post.position.max * 1e3,
            all.commanded.tv,
            all.commanded.peak
        );
    }
    s
}

/// Writes the panels of one figure (`fig` = "fig3" or "fig4") from a trace.
pub fn figure(
    trace: &Trace,
    fig: &str,
    law: &str,
    dir: &ResultDir,
) -> Result<Vec<String>, OutputError> {
    let col = |n: &str| {
        trace.column(n).ok_or_else(|| OutputError::Plot {
            path: dir.target().join(format!("{fig}*.svg")),
            message: format!("the trace has no column `{n}`"),
        })
    };
    let t = col("t")?;
    let onset = || {
        vec![(
            DISTURBANCE_ONSET,
            format!("disturbance on (t = {DISTURBANCE_ONSET} s)"),
        )]
    };
    let (x, y, xr, yr) = (col("x")?, col("y")?, col("xr")?, col("yr")?);
    let (e1, e2, e3) = (col("e1")?, col("e2")?, col("e3")?);
    let (tr, tl) = (col("tau_r")?, col("tau_l")?);
    let (v, w, vc, wc) = (col("v")?, col("w")?, col("vc")?, col("wc")?);
    let mut panels = vec![
        (
            "a_xy",
            Panel {
                title: format!("({fig}a) {law}: trajectory"),
                x_label: "x (m)".into(),
                y_label: "y (m)".into(),
                series: vec![
                    Series::dashed("reference (x_r, y_r)", &xr, &yr, PALETTE[5]),
                    Series::solid("robot (x, y)", &x, &y, PALETTE[0]),
                ],
                markers: vec![],
            },
        ),
        (
            "b_errors",
            Panel {
                title: format!("({fig}b) {law}: tracking errors"),
                x_label: "t (s)".into(),
                y_label: "error (m, rad)".into(),
                series: vec![
                    Series::solid("e1 (m)", &t, &e1, PALETTE[0]),
                    Series::solid("e2 (m)", &t, &e2, PALETTE[1]),
                    Series::solid("e3 (rad)", &t, &e3, PALETTE[2]),
                ],
                markers: onset(),
            },
        ),
        (
            "c_torques",
            Panel {
                title: format!("({fig}c) {law}: wheel torques"),
                x_label: "t (s)".into(),
                y_label: "torque (N m)".into(),
                series: vec![
                    Series::solid("tau_r", &t, &tr, PALETTE[0]),
                    Series::solid("tau_l", &t, &tl, PALETTE[1]),
                ],
                markers: onset(),
            },
        ),
        (
            "d_v",
            Panel {
                title: format!("({fig}d) {law}: linear velocity"),
                x_label: "t (s)".into(),
                y_label: "v (m/s)".into(),
                series: vec![
                    Series::dashed("v_c (command)", &t, &vc, PALETTE[5]),
                    Series::solid("v (actual)", &t, &v, PALETTE[0]),
                ],
                markers: onset(),
            },
        ),
        (
            "d_w",
            Panel {
                title: format!("({fig}d) {law}: angular velocity"),
                x_label: "t (s)".into(),
                y_label: "w (rad/s)".into(),
                series: vec![
                    Series::dashed("w_c (command)", &t, &wc, PALETTE[5]),
                    Series::solid("w (actual)", &t, &w, PALETTE[1]),
                ],
                markers: onset(),
            },
        ),
    ];
    let (g1, g2);
    if trace.index("gamma1").is_some() {
        (g1, g2) = (col("gamma1")?, col("gamma2")?);
        panels.push((
            "e_gamma",
            Panel {
                title: format!("({fig}e) {law}: adaptive gains (eq 24)"),
                x_label: "t (s)".into(),
                y_label: "gamma_hat (m/s^2, rad/s^2)".into(),
                series: vec![
                    Series::solid("gamma_hat_1 (v channel)", &t, &g1, PALETTE[0]),
                    Series::solid("gamma_hat_2 (w channel)", &t, &g2, PALETTE[1]),
                ],
                markers: onset(),
            },
        ));
    }
    let mut written = vec![];
    for (suffix, panel) in &panels {
        let name = format!("{fig}{suffix}.svg");
        plot::render(panel, dir, &name, (900, 560))?;
        written.push(name);
    }
    Ok(written)
}
