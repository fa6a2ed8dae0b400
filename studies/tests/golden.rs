//! Every built-in scenario's results, byte for byte, against the files committed under
//! `tests/golden/NAME/` before the redesign of the crates (issue 20): `metrics.json` whole;
//! `trace.csv` by its SHA-256, its size and row count (`trace.sha256`) and by every 250th row
//! and the last (`trace.sampled.csv`, so that a change names its first differing row and
//! column). The runs go through the `wmr` program, the interface users see.
//!
//! Refreshing these files is a decision (a changed number), never a routine step.

use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::Command;

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden");

/// The built-in scenarios `wmr list` names.
fn builtins() -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .arg("list")
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let list = &text[text
        .find("built-in scenarios")
        .expect("wmr list shows the built-ins")..];
    list.lines()
        .skip(1)
        .map_while(|l| {
            l.strip_prefix("  ")
                .and_then(|l| l.split_once(':'))
                .map(|(n, _)| n.to_string())
        })
        .collect()
}

/// The first sampled row (1-based line number of trace.csv) and column where `got` and
/// `want` (both sampled files) differ.
fn first_difference(got: &str, want: &str) -> Option<String> {
    let header: Vec<&str> = want.lines().next()?.split(',').collect();
    for (g, w) in got.lines().zip(want.lines()) {
        if g != w {
            let (gc, wc): (Vec<&str>, Vec<&str>) = (g.split(',').collect(), w.split(',').collect());
            let col = (0..wc.len().max(gc.len()))
                .find(|&i| gc.get(i) != wc.get(i))
                .unwrap_or(0);
            return Some(format!(
                "at t = {}, column `{}`: {} instead of {}",
                wc.first().unwrap_or(&"?"),
                header.get(col).unwrap_or(&"?"),
                gc.get(col).unwrap_or(&"(missing)"),
                wc.get(col).unwrap_or(&"(missing)")
            ));
        }
    }
    (got.lines().count() != want.lines().count()).then(|| "a different number of rows".into())
}

fn sampled(trace: &[u8]) -> String {
    let text = std::str::from_utf8(trace).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    let mut out = format!("{header}\n");
    for (i, r) in rows.iter().enumerate() {
        if i % 250 == 0 || i + 1 == rows.len() {
            out += r;
            out.push('\n');
        }
    }
    out
}

#[test]
fn every_builtin_writes_the_committed_trace_and_metrics() {
    let names = builtins();
    let mut committed: Vec<String> = std::fs::read_dir(GOLDEN)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    committed.sort();
    let mut listed = names.clone();
    listed.sort();
    assert_eq!(
        listed, committed,
        "a built-in without committed results, or the reverse"
    );
    let tmp = tempfile::tempdir().unwrap();
    let mut bad = Vec::new();
    for name in &names {
        let out = tmp.path().join(name);
        let run = Command::new(env!("CARGO_BIN_EXE_wmr"))
            .args(["run", name, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let golden = Path::new(GOLDEN).join(name);
        let metrics = std::fs::read(out.join("metrics.json")).unwrap();
        if metrics != std::fs::read(golden.join("metrics.json")).unwrap() {
            bad.push(format!("{name}: metrics.json differs"));
        }
        let trace = std::fs::read(out.join("trace.csv")).unwrap();
        let want = std::fs::read_to_string(golden.join("trace.sampled.csv")).unwrap();
        if let Some(d) = first_difference(&sampled(&trace), &want) {
            bad.push(format!("{name}: trace.csv {d}"));
        }
        let digest = format!(
            "{:x}  {} bytes, {} rows\n",
            Sha256::digest(&trace),
            trace.len(),
            trace.iter().filter(|&&b| b == b'\n').count() - 1
        );
        let want = std::fs::read_to_string(golden.join("trace.sha256")).unwrap();
        if digest != want {
            bad.push(format!("{name}: trace.csv is {digest} instead of {want}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn a_changed_number_is_caught_with_its_place() {
    // The check itself can fail: one digit changed in one sampled row is named.
    let want =
        std::fs::read_to_string(Path::new(GOLDEN).join("paper-asmdc/trace.sampled.csv")).unwrap();
    let line = want.lines().nth(3).unwrap();
    let changed = line.replacen('1', "2", 1);
    assert_ne!(line, changed);
    let got = want.replacen(line, &changed, 1);
    let d = first_difference(&got, &want).unwrap();
    assert!(d.starts_with("at t = "), "{d}");
    assert!(first_difference(&want, &want).is_none());
}
