//! Self-contained HTML reports: one `index.html` with inline SVG figures, tables, the
//! claims checked and the provenance of the run. No network, no external scripts or fonts
//! (system font stacks only); a Content-Security-Policy in the page refuses any fetch.
//!
//! ```
//! use wmr_report::html::{Cell, Page};
//! let html = Page::new("A study")
//!     .paragraph("What was run.")
//!     .table(
//!         Some("errors"),
//!         &["run", "RMS (mm)"],
//!         vec![vec![Cell::text("a"), Cell::metric(0.0012345, 4, 1e3, "a/metrics.json", "/windows/0/position/rms")]],
//!     )
//!     .render();
//! assert!(html.contains("data-value=\"0.0012345\""));
//! ```
//!
//! Every table cell that shows a number carries the exact value in `data-value` (Rust's
//! shortest round-trip formatting of the `f64`) and, when it comes from a JSON file the
//! program wrote, that file (`data-file`, relative to the report) and the JSON pointer of
//! the value (`data-pointer`), so a test can compare the page with the files.

mod animate;
mod provenance;
mod text;

pub use animate::{animation, Mover};
pub use provenance::{sensor_seed, utc_date, Provenance};
pub use text::{escape, inline_svg, shortest};

use crate::error::OutputError;
use crate::results::ResultDir;
use std::fmt::Write as _;
use std::path::PathBuf;

/// One table cell.
#[derive(Clone, Debug)]
pub enum Cell {
    /// Plain text.
    Text(String),
    /// A number: shown as `shown`, exactly `value`, from `source` = (file, JSON pointer).
    Number {
        /// The exact value (in `data-value`).
        value: f64,
        /// The value as shown (scaled, rounded).
        shown: String,
        /// The JSON file (relative to the page) and the pointer the value comes from.
        source: Option<(String, String)>,
    },
}

impl Cell {
    /// A cell of plain text.
    pub fn text(s: impl Into<String>) -> Self {
        Cell::Text(s.into())
    }
    /// `value * scale` shown with `decimals` decimals; `data-value` holds `value` itself.
    pub fn number(value: f64, decimals: usize, scale: f64) -> Self {
        Cell::Number {
            value,
            shown: format!("{:.*}", decimals, value * scale),
            source: None,
        }
    }
    /// [`Cell::number`] whose value is at JSON `pointer` in `file` (relative to the report).
    pub fn metric(value: f64, decimals: usize, scale: f64, file: &str, pointer: &str) -> Self {
        match Self::number(value, decimals, scale) {
            Cell::Number { value, shown, .. } => Cell::Number {
                value,
                shown,
                source: Some((file.to_string(), pointer.to_string())),
            },
            text => text,
        }
    }

    fn html(&self) -> String {
        match self {
            Cell::Text(s) => format!("<td>{}</td>", escape(s)),
            Cell::Number {
                value,
                shown,
                source,
            } => {
                let src = source
                    .as_ref()
                    .map(|(f, p)| {
                        format!(
                            " data-file=\"{}\" data-pointer=\"{}\"",
                            escape(f),
                            escape(p)
                        )
                    })
                    .unwrap_or_default();
                format!(
                    "<td class=\"num\"{src} data-value=\"{}\">{}</td>",
                    escape(&shortest(*value)),
                    escape(shown)
                )
            }
        }
    }
}

/// One checked claim.
#[derive(Clone, Debug)]
pub struct ClaimLine {
    /// `claim 1`, ...
    pub label: String,
    /// What is claimed.
    pub statement: String,
    /// Whether the check passed.
    pub pass: bool,
    /// The numbers behind the verdict and the thresholds applied.
    pub detail: String,
}

enum Block {
    Heading(String),
    Paragraph(String),
    /// Trusted markup made by this module (e.g. the animation).
    Html(String),
    Table {
        caption: Option<String>,
        headers: Vec<String>,
        rows: Vec<Vec<Cell>>,
    },
    Figures(Vec<(String, String)>),
    Claims(Vec<ClaimLine>),
    Provenance(Box<Provenance>),
}

/// An HTML report, block by block, in order.
pub struct Page {
    title: String,
    blocks: Vec<Block>,
}

impl Page {
    /// An empty page titled `title`.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            blocks: vec![],
        }
    }
    /// A section heading.
    pub fn heading(mut self, text: impl Into<String>) -> Self {
        self.blocks.push(Block::Heading(text.into()));
        self
    }
    /// A paragraph of plain text (escaped).
    pub fn paragraph(mut self, text: impl Into<String>) -> Self {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }
    /// A table; numeric cells right-aligned with their exact values in `data-value`.
    pub fn table(mut self, caption: Option<&str>, headers: &[&str], rows: Vec<Vec<Cell>>) -> Self {
        self.blocks.push(Block::Table {
            caption: caption.map(String::from),
            headers: headers.iter().map(|h| h.to_string()).collect(),
            rows,
        });
        self
    }
    /// One figure: an SVG document (inlined; its XML prologue dropped) and a caption.
    pub fn figure(self, caption: impl Into<String>, svg: &str) -> Self {
        self.figures(vec![(caption.into(), svg.to_string())])
    }
    /// Figures side by side (two to a row on a wide screen).
    pub fn figures(mut self, figures: Vec<(String, String)>) -> Self {
        if !figures.is_empty() {
            self.blocks.push(Block::Figures(figures));
        }
        self
    }
    /// Markup built by this module (not user text): e.g. [`animation`].
    pub fn html(mut self, trusted: String) -> Self {
        self.blocks.push(Block::Html(trusted));
        self
    }
    /// The claims with pass / fail.
    pub fn claims(mut self, claims: Vec<ClaimLine>) -> Self {
        self.blocks.push(Block::Claims(claims));
        self
    }
    /// The provenance block.
    pub fn provenance(mut self, p: Provenance) -> Self {
        self.blocks.push(Block::Provenance(Box::new(p)));
        self
    }

    /// The whole page.
    pub fn render(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; \
             style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<script>{}</script>\n<style>{}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
            escape(&self.title),
            ERROR_TRAP,
            CSS,
            escape(&self.title)
        );
        for b in &self.blocks {
            match b {
                Block::Heading(t) => {
                    let _ = writeln!(h, "<h2>{}</h2>", escape(t));
                }
                Block::Paragraph(t) => {
                    let _ = writeln!(h, "<p>{}</p>", escape(t));
                }
                Block::Html(t) => {
                    h.push_str(t);
                    h.push('\n');
                }
                Block::Table {
                    caption,
                    headers,
                    rows,
                } => {
                    h.push_str("<div class=\"table\"><table>\n");
                    if let Some(c) = caption {
                        let _ = writeln!(h, "<caption>{}</caption>", escape(c));
                    }
                    h.push_str("<thead><tr>");
                    for c in headers {
                        let _ = write!(h, "<th>{}</th>", escape(c));
                    }
                    h.push_str("</tr></thead>\n<tbody>\n");
                    for r in rows {
                        h.push_str("<tr>");
                        for c in r {
                            h.push_str(&c.html());
                        }
                        h.push_str("</tr>\n");
                    }
                    h.push_str("</tbody></table></div>\n");
                }
                Block::Figures(figs) => {
                    h.push_str("<div class=\"figures\">\n");
                    for (caption, svg) in figs {
                        let _ = writeln!(
                            h,
                            "<figure>{}<figcaption>{}</figcaption></figure>",
                            inline_svg(svg),
                            escape(caption)
                        );
                    }
                    h.push_str("</div>\n");
                }
                Block::Claims(claims) => {
                    let all = claims.iter().all(|c| c.pass);
                    let _ = writeln!(h, "<div class=\"claims\" data-all-pass=\"{all}\"><ol>");
                    for c in claims {
                        let _ = writeln!(
                            h,
                            "<li class=\"{cls}\" data-pass=\"{pass}\"><span class=\"verdict\">{v}</span> \
                             <b>{label}</b> {statement}<br><small>{detail}</small></li>",
                            cls = if c.pass { "pass" } else { "fail" },
                            pass = c.pass,
                            v = if c.pass { "pass" } else { "FAIL" },
                            label = escape(&c.label),
                            statement = escape(&c.statement),
                            detail = escape(&c.detail)
                        );
                    }
                    h.push_str("</ol></div>\n");
                }
                Block::Provenance(p) => h.push_str(&p.html()),
            }
        }
        let _ = write!(
            h,
            "<pre id=\"report-check\" hidden></pre>\n<script>{CHECK}</script>\n</body>\n</html>\n"
        );
        h
    }

    /// Stages `index.html` in the result folder `dir`; returns the path it will have.
    pub fn write(&self, dir: &ResultDir) -> Result<PathBuf, OutputError> {
        dir.write("index.html", self.render().as_bytes())?;
        Ok(dir.target().join("index.html"))
    }
}

/// The SVG files `prefix*.svg` staged in `dir` (not in subfolders), by name, with their text:
/// the figures a page inlines.
pub fn staged_svgs(dir: &ResultDir, prefix: &str) -> Result<Vec<(String, String)>, OutputError> {
    dir.files()
        .into_iter()
        .filter(|n| n.starts_with(prefix) && n.ends_with(".svg") && !n.contains('/'))
        .map(|n| Ok((n.clone(), dir.read(&n)?)))
        .collect()
}

/// First in the page: errors and refused fetches go into `#report-errors` (created on
/// demand), which a test reads with `--dump-dom`.
const ERROR_TRAP: &str = r#"
window.__reportErrors = [];
function __reportError(m) {
  window.__reportErrors.push(String(m));
  var e = document.getElementById('report-errors');
  if (!e && document.body) { e = document.createElement('pre'); e.id = 'report-errors'; document.body.appendChild(e); }
  if (e) e.textContent = window.__reportErrors.join('\n');
}
window.addEventListener('error', function (ev) { __reportError('error: ' + ev.message + ' at ' + ev.filename + ':' + ev.lineno); });
window.addEventListener('securitypolicyviolation', function (ev) { __reportError('blocked: ' + ev.blockedURI + ' (' + ev.violatedDirective + ')'); });
"#;

/// Last in the page: the size of every SVG figure, as JSON in `#report-check`.
const CHECK: &str = r#"
(function () {
  var out = { svgs: [], errors: window.__reportErrors };
  var svgs = document.querySelectorAll('body > * svg, body > svg');
  for (var i = 0; i < svgs.length; i++) {
    if (svgs[i].parentElement && svgs[i].parentElement.closest('svg')) continue;
    var r = svgs[i].getBoundingClientRect();
    out.svgs.push({ width: r.width, height: r.height, id: svgs[i].id || '' });
  }
  document.getElementById('report-check').textContent = JSON.stringify(out);
})();
"#;

const CSS: &str = r#"
:root { color-scheme: light; }
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
  margin: 0 auto; max-width: 1280px; padding: 1rem 1.5rem 3rem; color: #1a1a1a; background: #fff; line-height: 1.45; }
h1 { font-size: 1.6rem; margin: .5rem 0 1rem; }
h2 { font-size: 1.25rem; margin: 2rem 0 .6rem; border-bottom: 1px solid #ddd; padding-bottom: .2rem; }
code, pre, .mono { font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, "Liberation Mono", monospace; font-size: .85rem; }
.table { overflow-x: auto; }
table { border-collapse: collapse; margin: .5rem 0 1rem; font-size: .9rem; }
caption { text-align: left; font-weight: 600; padding: .3rem 0; }
th, td { border: 1px solid #d0d0d0; padding: .25rem .55rem; }
th { background: #f3f3f3; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.figures { display: grid; grid-template-columns: repeat(auto-fit, minmax(520px, 1fr)); gap: 1rem; }
figure { margin: 0; }
figure svg { display: block; width: 100%; height: auto; }
figcaption { font-size: .85rem; color: #444; margin-top: .2rem; }
.claims ol { padding-left: 1.2rem; }
.claims li { margin: .4rem 0; }
.verdict { display: inline-block; min-width: 3em; text-align: center; border-radius: 3px; padding: 0 .3em; font-weight: 700; color: #fff; }
.pass .verdict { background: #1c7c32; }
.fail .verdict { background: #b3261e; }
details { margin: .3rem 0; }
details pre { background: #f7f7f7; padding: .5rem; overflow-x: auto; }
dl.provenance { display: grid; grid-template-columns: max-content 1fr; gap: .15rem 1rem; }
dl.provenance dt { font-weight: 600; }
dl.provenance dd { margin: 0; overflow-wrap: anywhere; }
.animation svg { display: block; width: 100%; height: auto; border: 1px solid #ddd; }
#report-errors { color: #b3261e; }
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_text_is_escaped() {
        let html = Page::new("<t>")
            .paragraph("a & b <script>")
            .table(None, &["\"h\""], vec![vec![Cell::text("<x>")]])
            .render();
        assert!(html.contains("<title>&lt;t&gt;</title>"));
        assert!(html.contains("a &amp; b &lt;script&gt;"));
        assert!(html.contains("&quot;h&quot;") && html.contains("&lt;x&gt;"));
    }

    #[test]
    fn numbers_keep_their_exact_value() {
        let c = Cell::metric(0.1 + 0.2, 2, 1e3, "a.json", "/x");
        let h = c.html();
        assert!(h.contains("data-value=\"0.30000000000000004\""), "{h}");
        assert!(h.contains(">300.00<"), "{h}");
    }
}
