//! Text inside an HTML page: escaping, the exact value of a number, an SVG document inlined.

/// `s` with `& < > " '` escaped, safe in HTML text and in quoted attributes.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The exact value of `v` as text: Rust's shortest representation that parses back to the
/// same `f64` (`NaN`, `inf`, `-inf` for non-finite values, as metrics.json writes them).
pub fn shortest(v: f64) -> String {
    format!("{v:?}")
}

/// An SVG document as inline markup: without its XML prologue and doctype, scaled to the
/// page width (the fixed size becomes a viewBox when it has none).
pub fn inline_svg(svg: &str) -> String {
    let mut s = svg.trim_start();
    while s.starts_with("<?") || s.starts_with("<!") {
        s = s.find('>').map(|i| s[i + 1..].trim_start()).unwrap_or("");
    }
    let Some(end) = s.find('>') else {
        return String::new();
    };
    let (open, rest) = s.split_at(end);
    if open.contains("viewBox") {
        return s.to_string();
    }
    let attr = |name: &str| {
        let key = format!("{name}=\"");
        open.find(&key).and_then(|i| {
            let v = &open[i + key.len()..];
            v.find('"').map(|j| v[..j].to_string())
        })
    };
    match (attr("width"), attr("height")) {
        (Some(w), Some(h)) => format!("{open} viewBox=\"0 0 {w} {h}\"{rest}"),
        _ => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_covers_every_special_character() {
        assert_eq!(
            escape("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
    }

    #[test]
    fn shortest_reads_back_exactly() {
        assert_eq!(shortest(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(shortest(f64::NAN), "NaN");
        assert_eq!(shortest(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn inline_svg_drops_the_prologue_and_gains_a_view_box() {
        let s = inline_svg(
            "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"5\" xmlns=\"x\"><g/></svg>",
        );
        assert_eq!(
            s,
            "<svg width=\"10\" height=\"5\" xmlns=\"x\" viewBox=\"0 0 10 5\"><g/></svg>"
        );
    }
}
