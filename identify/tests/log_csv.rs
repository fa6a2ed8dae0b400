//! CSV logs: `wmr`'s own traces read back against the simulation's samples, a mapped CSV
//! against the values written, resampling against hand-computed zero-order-hold and linear
//! values, and every refusal naming its file, line and column.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;
use wmr_identify::log::columns::ColumnMap;
use wmr_identify::log::resample::{Column, Stream, GAP_FACTOR};
use wmr_identify::{Log, LogError, Signal};

/// A file `name` under a folder of this test process, holding `text`.
fn file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wmr-identify-log-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// `rows` rows of `header`, row `k` from `row(k)`.
fn csv(header: &str, rows: usize, row: impl Fn(usize) -> String) -> String {
    let mut s = format!("{header}\n");
    for k in 0..rows {
        writeln!(s, "{}", row(k)).unwrap();
    }
    s
}

fn map(text: &str) -> ColumnMap {
    ColumnMap::parse(text).unwrap()
}

fn refusal(name: &str, text: &str, columns: &str) -> String {
    let path = file(name, text);
    match Log::read(&path, &map(columns)) {
        Ok(_) => panic!("{name}: accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "`{message}` does not name `{p}`");
    }
}

/// A run's trace, written by `wmr`'s own writer, read back with no map.
fn trace_round_trip(name: &str, expect: &[(Signal, &str)], absent: &[Signal]) {
    let scenario = wmr_scenarios::builtin(name).unwrap();
    let mut trace = wmr_core::trace::Trace::new();
    scenario.run(&mut trace).unwrap();
    let mut text = Vec::new();
    trace.write_csv(&mut text).unwrap();
    let path = file(&format!("{name}.csv"), std::str::from_utf8(&text).unwrap());
    let log = Log::read(&path, &ColumnMap::default()).unwrap();
    let t = trace.column("t").unwrap();
    assert_eq!(log.len(), t.len(), "{name}");
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    assert!((log.dt() - dt).abs() < 1e-15, "{name}: dt {}", log.dt());
    assert_eq!(log.time(0), t[0]);
    for &(signal, column) in expect {
        let truth = trace.column(column).unwrap();
        assert_eq!(
            log.get(signal).unwrap(),
            truth.as_slice(),
            "{name}: {signal}"
        );
    }
    for &signal in absent {
        assert!(log.get(signal).is_none(), "{name}: {signal} read");
    }
    let read: Vec<Signal> = log.signals().collect();
    let mut named: Vec<Signal> = expect.iter().map(|(s, _)| *s).collect();
    named.sort();
    assert_eq!(read, named, "{name}: the signals read");
}

#[test]
fn the_papers_trace_reads_back_exactly_with_no_map() {
    use Signal::*;
    trace_round_trip(
        "paper-asmdc",
        &[
            (X, "x"),
            (Y, "y"),
            (Phi, "phi"),
            (V, "v"),
            (W, "w"),
            (TauR, "tau_r"),
            (TauL, "tau_l"),
        ],
        &[VoltageR, CurrentR, OmegaR, VCmd],
    );
}

#[test]
fn a_realistic_trace_reads_the_applied_torque_and_the_motors() {
    use Signal::*;
    trace_round_trip(
        "realistic-asmdc",
        &[
            (X, "x"),
            (Y, "y"),
            (Phi, "phi"),
            (V, "v"),
            (W, "w"),
            (TauR, "tau_applied_r"),
            (TauL, "tau_applied_l"),
            (VoltageR, "voltage_r"),
            (VoltageL, "voltage_l"),
            (CurrentR, "i_r"),
            (CurrentL, "i_l"),
            (OmegaR, "omega_r"),
            (OmegaL, "omega_l"),
        ],
        &[VCmd, WCmd],
    );
}

#[test]
fn a_mapped_csv_reads_the_values_written() {
    // Known values, written with 17 significant digits: each reads back to the same f64.
    let v = |k: usize| 0.5 + 0.25 * (k as f64 * 0.1).sin();
    let tau = |k: usize| -1.0 + 0.001 * k as f64;
    let text = csv("time, odom_v ,effort_r,junk,v", 120, |k| {
        format!(
            "{:.17e},{:.17e},{:.17e},text,9",
            0.02 * k as f64,
            v(k),
            tau(k)
        )
    });
    let path = file("mapped.csv", &text);
    let log = Log::read(&path, &map("t=time, v = odom_v,tau_r=effort_r")).unwrap();
    assert_eq!(log.len(), 120);
    assert!((log.dt() - 0.02).abs() < 1e-15);
    assert_eq!(log.time(0), 0.0);
    let want_v: Vec<f64> = (0..120).map(v).collect();
    let want_tau: Vec<f64> = (0..120).map(tau).collect();
    assert_eq!(log.get(Signal::V).unwrap(), want_v.as_slice());
    assert_eq!(log.get(Signal::TauR).unwrap(), want_tau.as_slice());
    // The header's own `v` is the column the map moved `v` away from: not read.
    assert_eq!(log.signal_list(), "v, tau_r");
}

#[test]
fn a_jittered_csv_is_resampled_by_hold_and_by_interpolation() {
    // Samples at 0.01 k, and 0.004 s late for odd k: 101 rows, steps 0.014 and 0.006, the
    // median 0.01, so the base is t_j = 0.01 j, j = 0..=100. tau_r = k (a command), v = 2 t
    // + 1 (linear: interpolation is exact), phi = 3 + 5 t wrapped into (-pi, pi].
    let time = |k: usize| 0.01 * k as f64 + if k % 2 == 1 { 0.004 } else { 0.0 };
    let text = csv("t,tau_r,v,phi", 101, |k| {
        let t = time(k);
        let phi = 3.0 + 5.0 * t;
        format!("{t},{k},{},{}", 2.0 * t + 1.0, phi.sin().atan2(phi.cos()))
    });
    let path = file("jitter.csv", &text);
    let log = Log::read(&path, &ColumnMap::default()).unwrap();
    assert_eq!(log.len(), 101);
    assert!((log.dt() - 0.01).abs() < 1e-12, "dt {}", log.dt());
    let tau = log.get(Signal::TauR).unwrap();
    let v = log.get(Signal::V).unwrap();
    let phi = log.get(Signal::Phi).unwrap();
    for j in 0..101 {
        let t = 0.01 * j as f64;
        assert!((log.time(j) - t).abs() < 1e-12);
        // Held: at an odd j the latest sample is j - 1 (sample j comes 0.004 s later).
        assert_eq!(tau[j], (j - j % 2) as f64, "tau at {j}");
        assert!((v[j] - (2.0 * t + 1.0)).abs() < 1e-12, "v at {j}: {}", v[j]);
        assert!(
            (phi[j] - (3.0 + 5.0 * t)).abs() < 1e-9,
            "phi at {j}: {}",
            phi[j]
        );
    }
}

#[test]
fn streams_on_other_times_are_held_and_interpolated_onto_the_first() {
    // The base: 0.1 s steps from 0 to 19.9 s. A command stream every 0.3 s from 0.05 s, a
    // measurement every 0.2 s from 0 to 19.8 s: the base runs from 0.1 (after both starts)
    // to 19.8 (the earliest end).
    let base: Vec<f64> = (0..200).map(|k| 0.1 * k as f64).collect();
    let cmd_t: Vec<f64> = (0..67).map(|k| 0.05 + 0.3 * k as f64).collect();
    let meas_t: Vec<f64> = (0..100).map(|k| 0.2 * k as f64).collect();
    let stream = |name: &str, time: &[f64], signal, values: Vec<f64>| Stream {
        row_name: format!("`{name}` message"),
        rows: (1..=time.len()).collect(),
        time: time.to_vec(),
        columns: vec![Column {
            signal,
            name: name.into(),
            values,
        }],
    };
    let log = Log::from_samples(
        "bag",
        vec![
            stream(
                "/odom",
                &base,
                Signal::V,
                base.iter().map(|t| 3.0 * t).collect(),
            ),
            stream(
                "/cmd",
                &cmd_t,
                Signal::VCmd,
                (0..67).map(|k| k as f64).collect(),
            ),
            stream(
                "/js",
                &meas_t,
                Signal::OmegaR,
                meas_t.iter().map(|t| t * t).collect(),
            ),
        ],
    )
    .unwrap();
    assert!((log.time(0) - 0.1).abs() < 1e-12);
    assert_eq!(log.len(), 198, "0.1 to 19.8 s by 0.1 s");
    let (cmd, omega) = (
        log.get(Signal::VCmd).unwrap(),
        log.get(Signal::OmegaR).unwrap(),
    );
    for j in 0..log.len() {
        let t = 0.1 + 0.1 * j as f64;
        // The latest command at or before t: index floor((t - 0.05) / 0.3).
        assert_eq!(cmd[j], ((t - 0.05) / 0.3 + 1e-9).floor(), "cmd at t = {t}");
        // t^2 interpolated between the 0.2 s samples around t.
        let k = ((t / 0.2) + 1e-9).floor();
        let (a, b) = (0.2 * k, 0.2 * (k + 1.0));
        let lin = a * a + (t - a) / 0.2 * (b * b - a * a);
        assert!(
            (omega[j] - lin).abs() < 1e-9,
            "omega at t = {t}: {}",
            omega[j]
        );
    }
}

#[test]
fn a_nan_in_a_column_not_read_is_no_refusal() {
    // A trace writes `NaN` where a diagnostic is undefined (`nees` without a covariance).
    let text = csv("t,v,nees", 100, |k| format!("{},1,NaN", k as f64 * 0.01));
    let log = Log::read(&file("nees.csv", &text), &ColumnMap::default()).unwrap();
    assert_eq!(log.signal_list(), "v");
}

fn good(k: usize) -> String {
    format!("{},{},0.5", 0.01 * k as f64, 0.1 * k as f64)
}

/// A 150-row CSV of `t,odom_v,effort` with row `k` (the file's line `k + 2`) replaced by
/// `bad`.
fn broken(k: usize, bad: &str) -> String {
    csv("t,odom_v,effort", 150, |j| {
        if j == k {
            bad.to_string()
        } else {
            good(j)
        }
    })
}

#[test]
fn a_bad_row_is_refused_naming_the_file_line_and_column() {
    // (file, row k, its text, --columns, what the refusal must name)
    let cases: [(&str, usize, &str, &str, &[&str]); 9] = [
        (
            "text.csv",
            5,
            "0.05,fast,0.5",
            "v=odom_v",
            &["line 7", "`odom_v`", "`fast`", "not a number"],
        ),
        (
            "empty.csv",
            9,
            "0.09,,0.5",
            "v=odom_v",
            &["line 11", "`odom_v`", "empty"],
        ),
        (
            "nan.csv",
            40,
            "0.4,NaN,0.5",
            "v=odom_v,tau_r=effort",
            &["line 42", "`odom_v`", "NaN", "remove or repair"],
        ),
        (
            "inf.csv",
            40,
            "0.4,1,inf",
            "v=odom_v,tau_r=effort",
            &["line 42", "`effort`", "inf"],
        ),
        (
            "minus_inf.csv",
            41,
            "0.41,-inf,1",
            "v=odom_v",
            &["line 43", "`odom_v`", "-inf"],
        ),
        (
            "nan_t.csv",
            3,
            "NaN,1,0.5",
            "v=odom_v",
            &["line 5", "time", "NaN"],
        ),
        (
            "back.csv",
            20,
            "0.15,1,0.5",
            "v=odom_v",
            &["line 22", "t = 0.15", "t = 0.19", "line 21", "sort"],
        ),
        (
            "repeat.csv",
            20,
            "0.19,1,0.5",
            "v=odom_v",
            &["line 22", "not after"],
        ),
        (
            "short.csv",
            30,
            "0.3,1",
            "v=odom_v",
            &["line 32", "2 fields", "header has 3"],
        ),
    ];
    for (name, k, bad, columns, parts) in cases {
        let m = refusal(name, &broken(k, bad), columns);
        assert_names(&m, &[name]);
        assert_names(&m, parts);
        // The same file with Windows line endings: the same lines named.
        let crlf = broken(k, bad).replace('\n', "\r\n");
        let m = refusal(&format!("crlf_{name}"), &crlf, columns);
        assert_names(&m, parts);
    }
}

#[test]
fn a_gap_is_refused_naming_the_line_and_the_times_around() {
    // Rows from k = 100 on are 1 s late: a step of 1.01 s, over GAP_FACTOR median steps.
    let text = csv("t,odom_v", 150, |k| {
        let late = if k >= 100 { 1.0 } else { 0.0 };
        format!("{},1", 0.01 * k as f64 + late)
    });
    let m = refusal("gap.csv", &text, "v=odom_v");
    assert_names(
        &m,
        &[
            "gap.csv",
            "line 102",
            "gap",
            "0.99",
            "line 101",
            "2",
            "split the log",
        ],
    );
    // A step of GAP_FACTOR - 0.5 median steps: accepted.
    let text = csv("t,odom_v", 150, |k| {
        let late = if k >= 100 {
            (GAP_FACTOR - 1.5) * 0.01
        } else {
            0.0
        };
        format!("{},1", 0.01 * k as f64 + late)
    });
    assert!(Log::read(&file("no_gap.csv", &text), &map("v=odom_v")).is_ok());
}

#[test]
fn too_few_rows_are_refused_with_the_count() {
    let text = csv("t,v", 99, |k| format!("{},1", 0.01 * k as f64));
    let m = refusal("few.csv", &text, "");
    assert_names(&m, &["few.csv", "99 samples", "at least 100"]);
}

#[test]
fn a_map_naming_a_column_the_header_lacks_is_refused_listing_the_header() {
    let m = refusal("lacks.csv", &broken(0, &good(0)), "v=odom_vel");
    assert_names(&m, &["lacks.csv", "v=odom_vel", "t, odom_v, effort"]);
    let m = refusal("no_t.csv", &csv("time,v", 100, |k| format!("{k},1")), "");
    assert_names(&m, &["no_t.csv", "`t`", "--columns t=NAME", "time, v"]);
    let m = refusal("topic.csv", &broken(0, &good(0)), "odom=/odom");
    assert_names(&m, &["topic.csv", "`odom`", "MCAP", "tau_r"]);
    let m = refusal("twice.csv", &csv("t,v,v", 100, good), "");
    assert_names(&m, &["twice.csv", "`v`", "twice"]);
}

#[test]
fn a_file_that_cannot_be_read_is_refused_naming_it() {
    let path = std::env::temp_dir().join("wmr-identify-no-such-log.csv");
    let e = Log::read(&path, &ColumnMap::default()).unwrap_err();
    assert!(matches!(e, LogError::Io { .. }));
    assert_names(
        &e.to_string(),
        &["wmr-identify-no-such-log.csv", "check the path"],
    );
}

#[test]
fn a_column_map_is_refused_naming_the_entry() {
    let e = |text: &str| ColumnMap::parse(text).unwrap_err().to_string();
    assert_names(&e("t=time,v"), &["--columns", "`v`", "no `=`"]);
    assert_names(
        &e("t=time,speed=odom_v"),
        &[
            "`speed=odom_v`",
            "unknown key `speed`",
            "v_cmd",
            "joint_states",
        ],
    );
    assert_names(&e("v=a,t=time,v=b"), &["`v=b`", "twice"]);
    assert_names(&e("v="), &["`v=`", "names nothing"]);
    let m = map(" t = time , odom=/odom ");
    assert_eq!(
        m.entries(),
        &[
            ("t".to_string(), "time".to_string()),
            ("odom".into(), "/odom".into())
        ]
    );
    assert_eq!(m.get("odom"), Some("/odom"));
    assert!(ColumnMap::parse("").unwrap().is_empty());
}

#[test]
fn a_signal_given_twice_by_two_streams_is_refused() {
    let time: Vec<f64> = (0..100).map(|k| k as f64).collect();
    let stream = |name: &str| Stream {
        row_name: "line".into(),
        rows: (2..102).collect(),
        time: time.clone(),
        columns: vec![Column {
            signal: Signal::V,
            name: name.into(),
            values: vec![1.0; 100],
        }],
    };
    let e = Log::from_samples("two", vec![stream("a"), stream("b")]).unwrap_err();
    assert_names(&e.to_string(), &["`v`", "`a`", "`b`"]);
}

#[test]
fn an_angle_is_unwrapped_through_many_turns() {
    // phi = -4 t turning clockwise over 8 turns, wrapped; read back continuous.
    let text = csv("t,phi", 1000, |k| {
        let phi = -4.0 * 0.05 * k as f64;
        format!("{},{}", 0.05 * k as f64, phi.sin().atan2(phi.cos()))
    });
    let log = Log::read(&file("turns.csv", &text), &ColumnMap::default()).unwrap();
    let phi = log.get(Signal::Phi).unwrap();
    for (k, p) in phi.iter().enumerate() {
        assert!((p - (-0.2 * k as f64)).abs() < 1e-9, "phi at {k}: {p}");
    }
    assert!(phi[999] < -2.0 * PI * 31.0);
}

#[test]
fn a_spreadsheet_export_with_a_bom_crlf_and_spaces_reads() {
    let mut text = String::from("\u{feff}t, v ,w\r\n");
    for k in 0..120 {
        text.push_str(&format!("{} , {}, -{}\r\n", k as f64 * 0.01, k, 2 * k));
    }
    let log = Log::read(&file("excel.csv", &text), &ColumnMap::default()).unwrap();
    assert_eq!(log.signal_list(), "v, w");
    let want: Vec<f64> = (0..120).map(|k| -2.0 * k as f64).collect();
    assert_eq!(log.get(Signal::W).unwrap(), want.as_slice());
}
