//! The HTML reports in a real browser: `paper` and a small `wmr montecarlo` write their
//! `index.html`, which headless Chromium (network off) opens. The page must render without
//! errors or refused fetches, every SVG figure must have a non-zero size, and every number
//! of its tables must equal the value in the JSON file it names. Screenshots go to
//! `target/report-screenshots/`.
//!
//! Needs Chromium (`apt-get install -y chromium`; or `WMR_CHROMIUM=/path/to/chrome`).
//! Without it the test fails, unless `WMR_SKIP_BROWSER=1`, which skips the browser checks.

use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("WMR_CHROMIUM") {
        return Some(PathBuf::from(p)).filter(|p| p.is_file());
    }
    let names = [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ];
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::iter::once(PathBuf::from("/usr/bin")).chain(std::env::split_paths(&path)) {
        for n in names {
            let p = dir.join(n);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// The browser, or `None` (with a message) when the browser checks are to be skipped.
fn browser() -> Option<PathBuf> {
    if std::env::var("WMR_SKIP_BROWSER").as_deref() == Ok("1") {
        eprintln!("WMR_SKIP_BROWSER=1: skipping the browser checks of the HTML reports");
        return None;
    }
    match chromium() {
        Some(p) => Some(p),
        None => panic!(
            "headless Chromium is needed to check the HTML reports and none was found: install \
             it (Debian/Ubuntu: `apt-get install -y chromium`), point WMR_CHROMIUM at a \
             Chrome/Chromium binary, or set WMR_SKIP_BROWSER=1 to skip these checks"
        ),
    }
}

/// Runs headless Chromium on `page` with the network off; its stdout.
fn run_chromium(exe: &Path, page: &Path, fragment: &str, extra: &[String]) -> String {
    let profile = tempfile::tempdir().unwrap();
    let mut cmd = Command::new(exe);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--disable-dev-shm-usage",
        "--hide-scrollbars",
        // No network: every host resolves to nothing, every proxied request fails.
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--proxy-server=http://127.0.0.1:9",
    ])
    .arg(format!("--user-data-dir={}", profile.path().display()))
    .args(extra)
    .arg(format!(
        "file://{}{fragment}",
        page.canonicalize().unwrap().display()
    ))
    .stdin(Stdio::null())
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let child = cmd.spawn().expect("start chromium");
    let id = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(Duration::from_secs(120)) {
        Ok(out) => {
            let out = out.expect("chromium ran");
            assert!(
                out.status.success(),
                "chromium failed on {}: {}",
                page.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            String::from_utf8_lossy(&out.stdout).into_owned()
        }
        Err(_) => {
            let _ = Command::new("kill").arg(id.to_string()).status();
            panic!("chromium took more than 120 s on {}", page.display());
        }
    }
}

fn unescape(s: &str) -> String {
    s.replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&nbsp;", "\u{a0}")
        .replace("&amp;", "&")
}

/// The attributes of every start tag of `html` that has attribute `attr`.
fn tags_with(html: &str, attr: &str) -> Vec<HashMap<String, String>> {
    let needle = format!(" {attr}=\"");
    let mut out = vec![];
    let mut from = 0;
    while let Some(i) = html[from..].find(&needle) {
        let at = from + i;
        let start = html[..at].rfind('<').unwrap();
        let end = at + html[at..].find('>').unwrap();
        let mut attrs = HashMap::new();
        let tag = &html[start + 1..end];
        let mut rest = tag.split_once(' ').map(|x| x.1).unwrap_or("");
        while let Some(eq) = rest.find("=\"") {
            let name = rest[..eq].trim().to_string();
            let v = &rest[eq + 2..];
            let close = v.find('"').unwrap();
            attrs.insert(name, unescape(&v[..close]));
            rest = &v[close + 1..];
        }
        out.push(attrs);
        from = end;
    }
    out
}

/// The text of the element with `id`, unescaped.
fn text_of(html: &str, id: &str) -> Option<String> {
    let i = html.find(&format!("id=\"{id}\""))?;
    let open = i + html[i..].find('>')? + 1;
    let close = open + html[open..].find("</")?;
    Some(unescape(&html[open..close]))
}

fn json_number(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap(),
        Value::String(s) => s.parse().unwrap(),
        other => panic!("not a number: {other}"),
    }
}

/// Every number of the page's tables that names a JSON file equals the value there; returns
/// how many were compared.
fn numbers_match_the_json(dom: &str, dir: &Path) -> usize {
    let mut files: HashMap<String, Value> = HashMap::new();
    let mut n = 0;
    for cell in tags_with(dom, "data-value") {
        let (Some(file), Some(pointer)) = (cell.get("data-file"), cell.get("data-pointer")) else {
            continue;
        };
        let json = files.entry(file.clone()).or_insert_with(|| {
            serde_json::from_str(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap()
        });
        let want = json_number(
            json.pointer(pointer)
                .unwrap_or_else(|| panic!("{file} has no {pointer}")),
        );
        let got: f64 = cell["data-value"].parse().unwrap();
        assert!(
            got == want || (got.is_nan() && want.is_nan()),
            "{file}{pointer}: the page says {got:?}, the file {want:?}"
        );
        n += 1;
    }
    n
}

/// Static checks on the file: self-contained, no external reference.
fn self_contained(html: &str) {
    for bad in [
        "<link",
        "src=\"http",
        "href=\"http",
        "@import",
        "url(http",
        "<img",
        "<iframe",
    ] {
        assert!(!html.contains(bad), "the report references `{bad}`");
    }
    assert!(html.contains("Content-Security-Policy"));
    assert!(html.contains("<h2>Provenance</h2>"));
}

fn screenshot_dir() -> PathBuf {
    // target/<profile>/paper -> target/report-screenshots
    let exe = Path::new(env!("CARGO_BIN_EXE_paper"));
    let target = exe.parent().and_then(Path::parent).unwrap();
    let dir = target.join("report-screenshots");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Opens `page` in the browser: the DOM after the page's scripts ran (no errors, every SVG
/// non-empty) and a screenshot `name.png`; returns the DOM.
fn in_browser(exe: &Path, page: &Path, min_svgs: usize, name: &str) -> String {
    let t = Instant::now();
    // `#check`: the page measures its animation too; the virtual time lets its timers run.
    let dom = run_chromium(
        exe,
        page,
        "#check",
        &[
            "--dump-dom".to_string(),
            "--virtual-time-budget=3000".to_string(),
        ],
    );
    assert!(dom.contains("</html>"), "no DOM dumped: {dom}");
    if let Some(errors) = text_of(&dom, "report-errors") {
        assert!(
            errors.trim().is_empty(),
            "the page reported errors: {errors}"
        );
    }
    let check = text_of(&dom, "report-check").expect("the check script ran");
    let check: Value = serde_json::from_str(&check).unwrap_or_else(|e| panic!("{e}: {check}"));
    assert_eq!(check["errors"], Value::Array(vec![]), "errors: {check}");
    let svgs = check["svgs"].as_array().unwrap();
    assert!(
        svgs.len() >= min_svgs,
        "{} SVG figures, expected {min_svgs} or more",
        svgs.len()
    );
    for (i, s) in svgs.iter().enumerate() {
        let (w, h) = (s["width"].as_f64().unwrap(), s["height"].as_f64().unwrap());
        assert!(w > 0.0 && h > 0.0, "figure {i} has size {w} x {h}");
    }
    let png = screenshot_dir().join(format!("{name}.png"));
    let _ = std::fs::remove_file(&png);
    run_chromium(
        exe,
        page,
        "",
        &[
            format!("--screenshot={}", png.display()),
            "--window-size=1200,3000".to_string(),
        ],
    );
    let size = std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0);
    assert!(
        size > 10_000,
        "screenshot {} has {size} bytes",
        png.display()
    );
    eprintln!(
        "{name}: {} SVGs rendered, screenshot {} ({:.1} s in the browser)",
        svgs.len(),
        png.display(),
        t.elapsed().as_secs_f64()
    );
    dom
}

/// A study's report, generated by running `exe ARGS --out DIR` into a fresh folder.
struct Generated {
    _tmp: tempfile::TempDir,
    out: PathBuf,
    page: PathBuf,
    html: String,
}

/// Runs `exe` with `args` into a fresh folder `name`; it must succeed and its `index.html`
/// must be self-contained.
fn generate(exe: &str, args: &[&str], name: &str) -> Generated {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join(name);
    let o = Command::new(exe)
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{name} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let page = out.join("index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    self_contained(&html);
    Generated {
        _tmp: tmp,
        out,
        page,
        html,
    }
}

#[test]
fn the_paper_report_renders_and_matches_its_json() {
    let browser = browser();
    let Generated {
        _tmp,
        out,
        page,
        html,
    } = generate(env!("CARGO_BIN_EXE_paper"), &[], "paper");
    for piece in [
        "data-all-pass=\"true\"",
        "<animateTransform",
        "type=\"rotate\"",
        "disturbance on (10 s)",
        "fig3a_xy.svg",
        "fig4e_gamma.svg",
        "scenario <code>paper-asmdc</code>",
    ] {
        assert!(html.contains(piece), "the paper report lacks `{piece}`");
    }
    assert_eq!(
        html.matches("data-pass=\"true\"").count(),
        4,
        "four claims pass"
    );
    // The same numbers in the file as in metrics.json, before any browser.
    assert_eq!(numbers_match_the_json(&html, &out), 21);
    let Some(browser) = browser else { return };
    // 11 panels of Figs 3 and 4 and the animation.
    let dom = in_browser(&browser, &page, 12, "paper");
    // The animation plays: the first robot has moved on screen between t = 0 and 15 s.
    let anim = text_of(&dom, "animation-check").expect("the animation check ran");
    let anim: Value = serde_json::from_str(&anim).unwrap();
    let at = |k: &str, i: usize| anim[k][i].as_f64().unwrap();
    let moved = (at("t15", 0) - at("t0", 0)).hypot(at("t15", 1) - at("t0", 1));
    assert!(moved > 50.0, "the robot moved {moved} px in 15 s: {anim}");
    assert_eq!(numbers_match_the_json(&dom, &out), 21);
}

#[test]
fn the_montecarlo_report_renders_and_matches_its_json() {
    let browser = browser();
    let Generated {
        _tmp,
        out,
        page,
        html,
    } = generate(
        env!("CARGO_BIN_EXE_wmr"),
        &[
            "montecarlo",
            "paper-asmdc",
            "--runs",
            "6",
            "--seed",
            "3",
            "--threads",
            "2",
        ],
        "mc",
    );
    assert!(html.contains("Clopper-Pearson") && html.contains("[montecarlo]"));
    assert_eq!(numbers_match_the_json(&html, &out), 13);
    let Some(browser) = browser else { return };
    // The interval chart and the histogram.
    let dom = in_browser(&browser, &page, 2, "montecarlo");
    assert_eq!(numbers_match_the_json(&dom, &out), 13);
}

#[test]
fn the_tune_report_renders_and_matches_its_json() {
    let browser = browser();
    let Generated {
        _tmp,
        out,
        page,
        html,
    } = generate(
        env!("CARGO_BIN_EXE_wmr"),
        &["tune", "tune-smdc", "--budget", "6", "--threads", "2"],
        "tune",
    );
    assert!(
        html.contains("[tune]"),
        "the scenario's TOML is in the provenance"
    );
    // Two parameters x (initial, tuned), and (objective + 8 metrics) x 2 draw sets x 2.
    let n = numbers_match_the_json(&html, &out);
    assert!(n >= 4 + 2 * 2 * 8, "{n} numbers checked");
    let Some(browser) = browser else { return };
    let dom = in_browser(&browser, &page, 1, "tune");
    assert_eq!(numbers_match_the_json(&dom, &out), n);
}

/// Runs a study program with `args` into a fresh folder; its `index.html` must be
/// self-contained, hold the numbers of its JSON files (`min_numbers` of them at least) and
/// render in the browser with at least `min_svgs` figures.
fn study_report(exe: &str, args: &[&str], min_numbers: usize, min_svgs: usize, name: &str) {
    let browser = browser();
    let Generated {
        _tmp,
        out,
        page,
        html,
    } = generate(exe, args, name);
    let n = numbers_match_the_json(&html, &out);
    assert!(n >= min_numbers, "{name}: {n} numbers checked");
    let Some(browser) = browser else { return };
    let dom = in_browser(&browser, &page, min_svgs, name);
    assert_eq!(numbers_match_the_json(&dom, &out), n);
}

#[test]
fn the_compare_and_robustness_reports_render() {
    // 15 figures, one per scenario and kinematic law; its numbers come from compare.csv.
    study_report(
        env!("CARGO_BIN_EXE_compare"),
        &["--quiet"],
        0,
        15,
        "compare",
    );
    study_report(
        env!("CARGO_BIN_EXE_robustness"),
        &["--runs", "8", "--threads", "2", "--quiet"],
        2,
        2,
        "robustness",
    );
    // No figure; every number of its tables comes from tuned.json.
    study_report(
        env!("CARGO_BIN_EXE_compare"),
        &[
            "--tuned",
            "--budget",
            "2",
            "--runs",
            "1",
            "--validation-runs",
            "1",
            "--quiet",
        ],
        100,
        0,
        "compare-tuned",
    );
}
