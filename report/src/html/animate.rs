//! An animated view of robots following their reference: an inline SVG with SMIL
//! animations (no script needed to play; a small inline script adds a clock and
//! pause-on-click), drawn to scale.

use super::text::escape;
use plotters::style::RGBColor;
use std::fmt::Write as _;

/// One robot of the animation: its sampled pose over time.
pub struct Mover<'a> {
    /// Its name in the legend.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
    /// Sample times (s), ascending.
    pub t: &'a [f64],
    /// x of the pose at each sample (m).
    pub x: &'a [f64],
    /// y of the pose at each sample (m).
    pub y: &'a [f64],
    /// Heading phi at each sample (rad).
    pub phi: &'a [f64],
}

/// The index of the sample nearest to `at` in ascending `t`.
fn nearest(t: &[f64], at: f64) -> usize {
    let i = t.partition_point(|&v| v < at);
    if i == 0 {
        0
    } else if i >= t.len() {
        t.len() - 1
    } else if at - t[i - 1] <= t[i] - at {
        i - 1
    } else {
        i
    }
}

/// A tick step of 1, 2, 2.5 or 5 times a power of ten giving at most `max` ticks over `span`.
fn tick_step(span: f64, max: f64) -> f64 {
    let raw = (span / max).max(1e-9);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

/// The animation as trusted markup (a `<figure>`): the reference path (`xr, yr` over `t`,
/// dashed), each mover's path (thin) and the mover as a triangle at its pose, the reference
/// point as a dot, a time bar with the `onset` marked; `frames` poses over the run, played in
/// real time, looping.
pub fn animation(
    caption: &str,
    t: &[f64],
    (xr, yr): (&[f64], &[f64]),
    movers: &[Mover],
    onset: Option<f64>,
    frames: usize,
) -> String {
    let n = t.len().min(xr.len()).min(yr.len());
    if n < 2 {
        return String::new();
    }
    let t_end = t[n - 1];
    let frames = frames.max(2);
    let times: Vec<f64> = (0..=frames)
        .map(|k| t[0] + (t_end - t[0]) * k as f64 / frames as f64)
        .collect();
    // World bounds over everything drawn.
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut grow = |x: &[f64], y: &[f64]| {
        for (&a, &b) in x.iter().zip(y) {
            if a.is_finite() && b.is_finite() {
                (x0, x1, y0, y1) = (x0.min(a), x1.max(a), y0.min(b), y1.max(b));
            }
        }
    };
    grow(&xr[..n], &yr[..n]);
    for m in movers {
        grow(m.x, m.y);
    }
    let pad = 0.05 * (x1 - x0).max(y1 - y0) + 0.1;
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    let (ml, mr, mt, mb) = (56.0, 16.0, 34.0, 92.0);
    let draw_w = 1100.0;
    let s = draw_w / (x1 - x0);
    let draw_h = ((y1 - y0) * s).max(120.0);
    let (w, h) = (ml + draw_w + mr, mt + draw_h + mb);
    let px = |x: f64| ml + (x - x0) * s;
    let py = |y: f64| mt + (y1 - y) * s;
    let dur = format!("{:.3}s", t_end - t[0]);
    let mut o = String::new();
    let _ = write!(
        o,
        "<figure class=\"animation\"><svg id=\"animation\" xmlns=\"http://www.w3.org/2000/svg\" \
         viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" \
         font-family=\"system-ui, -apple-system, 'Segoe UI', Roboto, Arial, sans-serif\" font-size=\"13\">\
         <rect x=\"0\" y=\"0\" width=\"{w:.0}\" height=\"{h:.0}\" fill=\"#fff\"/>"
    );
    // Axes with ticks in metres, same scale on both.
    let step = tick_step(x1 - x0, 14.0);
    let (bx, by) = (py(y0), px(x0));
    let _ = write!(
        o,
        "<g stroke=\"#999\" fill=\"none\"><rect x=\"{ml}\" y=\"{mt}\" width=\"{draw_w:.1}\" height=\"{draw_h:.1}\"/></g>"
    );
    let mut v = (x0 / step).ceil() * step;
    while v <= x1 {
        let _ = write!(
            o,
            "<line x1=\"{0:.1}\" y1=\"{bx:.1}\" x2=\"{0:.1}\" y2=\"{1:.1}\" stroke=\"#999\"/>\
             <line x1=\"{0:.1}\" y1=\"{mt}\" x2=\"{0:.1}\" y2=\"{bx:.1}\" stroke=\"#eee\"/>\
             <text x=\"{0:.1}\" y=\"{2:.1}\" text-anchor=\"middle\">{3}</text>",
            px(v),
            bx + 5.0,
            bx + 18.0,
            trim(v)
        );
        v += step;
    }
    let mut v = (y0 / step).ceil() * step;
    while v <= y1 {
        let _ = write!(
            o,
            "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{2:.1}\" y2=\"{1:.1}\" stroke=\"#999\"/>\
             <text x=\"{3:.1}\" y=\"{4:.1}\" text-anchor=\"end\">{5}</text>",
            by - 5.0,
            py(v),
            by,
            by - 8.0,
            py(v) + 4.0,
            trim(v)
        );
        v += step;
    }
    let _ = write!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">x (m)</text>\
         <text x=\"14\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {:.1})\">y (m)</text>",
        ml + draw_w / 2.0,
        bx + 34.0,
        mt + draw_h / 2.0,
        mt + draw_h / 2.0
    );
    // Paths: the reference dashed, each mover thin.
    let path = |x: &[f64], y: &[f64]| {
        let m = x.len().min(y.len());
        let stride = (m / 2000).max(1);
        let mut d = String::new();
        for i in (0..m).step_by(stride).chain(std::iter::once(m - 1)) {
            let _ = write!(
                d,
                "{}{:.1},{:.1}",
                if d.is_empty() { "M" } else { " L" },
                px(x[i]),
                py(y[i])
            );
        }
        d
    };
    let _ = write!(
        o,
        "<path d=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\" stroke-dasharray=\"8 5\"/>",
        path(&xr[..n], &yr[..n])
    );
    for m in movers.iter().filter(|m| !m.x.is_empty()) {
        let RGBColor(r, g, b) = m.color;
        let _ = write!(
            o,
            "<path d=\"{}\" fill=\"none\" stroke=\"rgb({r},{g},{b})\" stroke-width=\"1\" opacity=\"0.55\"/>",
            path(m.x, m.y)
        );
    }
    // The reference point and the robots, animated.
    let translate = |x: &[f64], y: &[f64], tt: &[f64]| {
        times
            .iter()
            .map(|&at| {
                let i = nearest(tt, at).min(x.len() - 1).min(y.len() - 1);
                format!("{:.1} {:.1}", px(x[i]), py(y[i]))
            })
            .collect::<Vec<_>>()
    };
    let anim = |kind: &str, values: &[String]| {
        format!(
            "<animateTransform attributeName=\"transform\" type=\"{kind}\" dur=\"{dur}\" \
             repeatCount=\"indefinite\" calcMode=\"linear\" values=\"{}\"/>",
            values.join(";")
        )
    };
    let refs = translate(&xr[..n], &yr[..n], &t[..n]);
    let _ = write!(
        o,
        "<g transform=\"translate({})\">{}<circle r=\"5\" fill=\"#000\"/></g>",
        refs[0],
        anim("translate", &refs)
    );
    let size = (0.12 * s).clamp(9.0, 30.0);
    for m in movers
        .iter()
        .filter(|m| !m.x.is_empty() && !m.phi.is_empty())
    {
        let RGBColor(r, g, b) = m.color;
        let pos = translate(m.x, m.y, m.t);
        // Unwrapped heading, in SVG degrees (y points down: the angle changes sign).
        let mut last: Option<f64> = None;
        let rot: Vec<String> = times
            .iter()
            .map(|&at| {
                let i = nearest(m.t, at).min(m.phi.len() - 1);
                let mut a = -m.phi[i].to_degrees();
                if let Some(l) = last {
                    a -= ((a - l) / 360.0).round() * 360.0;
                }
                last = Some(a);
                format!("{a:.1}")
            })
            .collect();
        let _ = write!(
            o,
            "<g transform=\"translate({})\">{}<g transform=\"rotate({})\">{}\
             <polygon points=\"{:.1},0 {:.1},{:.1} {:.1},{:.1}\" fill=\"rgb({r},{g},{b})\" \
             fill-opacity=\"0.85\" stroke=\"#000\" stroke-width=\"0.8\"/></g></g>",
            pos[0],
            anim("translate", &pos),
            rot[0],
            anim("rotate", &rot),
            size,
            -0.6 * size,
            0.55 * size,
            -0.6 * size,
            -0.55 * size
        );
    }
    // Legend above the drawing.
    let mut lx = ml;
    let ly = mt - 14.0;
    let _ = write!(
        o,
        "<line x1=\"{lx:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"#000\" stroke-width=\"1.5\" stroke-dasharray=\"8 5\"/>\
         <circle cx=\"{:.1}\" cy=\"{ly:.1}\" r=\"4\"/><text x=\"{:.1}\" y=\"{:.1}\">reference path and point</text>",
        lx + 24.0,
        lx + 12.0,
        lx + 30.0,
        ly + 4.0
    );
    lx += 220.0;
    for m in movers {
        let RGBColor(r, g, b) = m.color;
        let _ = write!(
            o,
            "<polygon points=\"{:.1},{ly:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"rgb({r},{g},{b})\" stroke=\"#000\" stroke-width=\"0.8\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            lx + 16.0,
            lx,
            ly - 6.0,
            lx,
            ly + 6.0,
            lx + 22.0,
            ly + 4.0,
            escape(&m.label)
        );
        lx += 30.0 + 7.5 * m.label.chars().count() as f64;
    }
    // Time bar with the onset.
    let (tx, ty, tw) = (ml, bx + 56.0, draw_w);
    let tpx = |at: f64| tx + tw * (at - t[0]) / (t_end - t[0]);
    let _ = write!(
        o,
        "<rect x=\"{tx}\" y=\"{ty:.1}\" width=\"{tw:.1}\" height=\"8\" fill=\"#eee\" stroke=\"#bbb\"/>\
         <rect x=\"{tx}\" y=\"{ty:.1}\" width=\"0\" height=\"8\" fill=\"#1f5ac8\">\
         <animate attributeName=\"width\" from=\"0\" to=\"{tw:.1}\" dur=\"{dur}\" repeatCount=\"indefinite\"/></rect>\
         <text x=\"{tx}\" y=\"{:.1}\">{} s</text><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{} s</text>\
         <text class=\"clock\" x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">t (s)</text>",
        ty + 24.0,
        trim(t[0]),
        tx + tw,
        ty + 24.0,
        trim(t_end),
        tx + tw / 2.0,
        ty + 24.0
    );
    if let Some(at) = onset.filter(|&a| a > t[0] && a < t_end) {
        let _ = write!(
            o,
            "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"#d72828\" stroke-width=\"2\"/>\
             <text x=\"{0:.1}\" y=\"{3:.1}\" text-anchor=\"middle\" fill=\"#d72828\">disturbance on ({4} s)</text>",
            tpx(at),
            ty - 4.0,
            ty + 12.0,
            ty - 8.0,
            trim(at)
        );
    }
    let _ = write!(
        o,
        "</svg><figcaption>{} Click the picture to pause or resume.</figcaption>\
         <script>{CLOCK}</script></figure>",
        escape(caption)
    );
    o
}

/// `v` with at most 3 decimals and no trailing zeros.
fn trim(v: f64) -> String {
    let s = format!("{:.3}", if v.abs() < 1e-12 { 0.0 } else { v });
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The clock and pause-on-click of the animation (optional: SMIL plays without it).
const CLOCK: &str = r#"
(function () {
  var svg = document.getElementById('animation');
  if (!svg || !svg.getCurrentTime) return;
  var clock = svg.querySelector('.clock');
  var bar = svg.querySelector('animate');
  var dur = bar ? parseFloat(bar.getAttribute('dur')) : 0;
  svg.addEventListener('click', function () {
    if (svg.animationsPaused()) svg.unpauseAnimations(); else svg.pauseAnimations();
  });
  function tick() {
    if (clock && dur > 0) clock.textContent = 't = ' + (svg.getCurrentTime() % dur).toFixed(1) + ' s';
    window.requestAnimationFrame(tick);
  }
  tick();
  // With `#check` in the address (the browser test), the robot's on-screen position at
  // t = 0 and t = 15 s goes into #animation-check, then the animation restarts.
  // (After the load event: the animations' timeline starts with the document.)
  if (window.location.hash === '#check') window.addEventListener('load', function () {
    var robot = svg.querySelector('polygon[fill-opacity]');
    var out = document.createElement('pre');
    out.id = 'animation-check';
    out.hidden = true;
    document.body.appendChild(out);
    svg.pauseAnimations();
    svg.setCurrentTime(0);
    setTimeout(function () {
      var a = robot.getBoundingClientRect();
      svg.setCurrentTime(15);
      setTimeout(function () {
        var b = robot.getBoundingClientRect();
        out.textContent = JSON.stringify({ t0: [a.x, a.y], t15: [b.x, b.y] });
        svg.setCurrentTime(0);
        svg.unpauseAnimations();
      }, 100);
    }, 100);
  });
})();
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_nearest_samples() {
        assert_eq!(tick_step(6.7, 14.0), 0.5);
        assert_eq!(tick_step(1.0, 14.0), 0.1);
        let t = [0.0, 1.0, 2.0];
        assert_eq!(nearest(&t, -1.0), 0);
        assert_eq!(nearest(&t, 1.4), 1);
        assert_eq!(nearest(&t, 1.6), 2);
        assert_eq!(nearest(&t, 9.0), 2);
    }

    #[test]
    fn an_animation_has_one_frame_list_per_robot() {
        let t: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
        let x: Vec<f64> = t.iter().map(|v| v * 0.2).collect();
        let y = vec![0.0; t.len()];
        let m = Mover {
            label: "robot <1>".into(),
            color: RGBColor(1, 2, 3),
            t: &t,
            x: &x,
            y: &y,
            phi: &y,
        };
        let svg = animation("c", &t, (&x, &y), &[m], Some(5.0), 50);
        assert_eq!(svg.matches("type=\"rotate\"").count(), 1);
        assert_eq!(svg.matches("type=\"translate\"").count(), 2);
        assert!(svg.contains("robot &lt;1&gt;") && svg.contains("disturbance on (5 s)"));
    }
}
