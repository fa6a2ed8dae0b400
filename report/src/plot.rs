//! Line plots as SVG (plotters' SVG backend: text stays SVG `<text>`, no font library).

use crate::error::OutputError;
use crate::results::ResultDir;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Colours of successive series, readable on white and distinct in grey.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 90, 200),
    RGBColor(215, 40, 40),
    RGBColor(0, 140, 0),
    RGBColor(240, 140, 0),
    RGBColor(130, 50, 170),
    BLACK,
];

/// One curve of a panel.
pub struct Series<'a> {
    /// Its name in the legend.
    pub label: String,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
    /// Its colour.
    pub color: RGBColor,
    /// Dashed (a reference or command) rather than solid (a measured signal).
    pub dashed: bool,
}

impl<'a> Series<'a> {
    /// A solid curve (a measured signal).
    pub fn solid(label: &str, x: &'a [f64], y: &'a [f64], color: RGBColor) -> Self {
        Self {
            label: label.to_string(),
            x,
            y,
            color,
            dashed: false,
        }
    }
    /// A dashed curve (a reference or a command).
    pub fn dashed(label: &str, x: &'a [f64], y: &'a [f64], color: RGBColor) -> Self {
        Self {
            label: label.to_string(),
            x,
            y,
            color,
            dashed: true,
        }
    }
}

/// One panel: axes with units, a legend, optional vertical event markers.
pub struct Panel<'a> {
    /// The title above the axes.
    pub title: String,
    /// The x axis label, with its unit.
    pub x_label: String,
    /// The y axis label, with its unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series<'a>>,
    /// Vertical lines at these x, with a label (e.g. the disturbance onset).
    pub markers: Vec<(f64, String)>,
}

/// At most this many points are drawn per series; longer series keep each bucket's min and
/// max, so chattering stays visible as an envelope.
const MAX_POINTS: usize = 4000;

fn decimate(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= MAX_POINTS {
        return (0..n).map(|i| (x[i], y[i])).collect();
    }
    let buckets = MAX_POINTS / 2;
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for b in 0..buckets {
        let (lo, hi) = (
            b * n / buckets,
            ((b + 1) * n / buckets).max(b * n / buckets + 1),
        );
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, c) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((x[a], y[a]));
        if c != a {
            out.push((x[c], y[c]));
        }
    }
    out
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * (1.0 + lo.abs()));
    (lo - pad, hi + pad)
}

/// Renders the panel to the SVG file `name` of a result folder, `width` x `height` pixels.
pub fn render(
    panel: &Panel,
    dir: &ResultDir,
    name: &str,
    size: (u32, u32),
) -> Result<(), OutputError> {
    stage(dir, name, render_svg(panel, size))
}

/// Stages the SVG document `svg` as `name` in `dir`, or reports why it could not be drawn.
fn stage(dir: &ResultDir, name: &str, svg: Result<String, String>) -> Result<(), OutputError> {
    let svg = svg.map_err(|message| OutputError::Plot {
        path: dir.target().join(name),
        message,
    })?;
    dir.write(name, svg.as_bytes())
}

/// Renders the panel as an SVG document of `width` x `height` pixels (what [`render`]
/// writes), e.g. to inline it in an HTML report.
pub fn render_svg(panel: &Panel, (width, height): (u32, u32)) -> Result<String, String> {
    let mut out = String::new();
    {
        let err = |e: &dyn std::fmt::Display| e.to_string();
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let (x0, x1) = range(panel.series.iter().flat_map(|s| s.x.iter().copied()));
        let (y0, y1) = range(panel.series.iter().flat_map(|s| s.y.iter().copied()));
        let decimated: Vec<Vec<(f64, f64)>> =
            panel.series.iter().map(|s| decimate(s.x, s.y)).collect();
        let labels = panel
            .series
            .iter()
            .map(|s| s.label.as_str())
            .chain(panel.markers.iter().map(|m| m.1.as_str()));
        let (corner, top) = place_legend(
            decimated.iter().flatten().copied(),
            &panel.markers.iter().map(|m| m.0).collect::<Vec<_>>(),
            (x0, x1),
            (y0, y1),
            labels,
            (width, height),
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(&panel.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..top)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_label)
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| err(&e))?;
        for (s, pts) in panel.series.iter().zip(decimated) {
            let color = s.color;
            let style = color.stroke_width(if s.dashed { 2 } else { 1 });
            let drawn = if s.dashed {
                chart.draw_series(DashedLineSeries::new(pts, 8, 5, style))
            } else {
                chart.draw_series(LineSeries::new(pts, style))
            };
            drawn
                .map_err(|e| err(&e))?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        for (x, label) in &panel.markers {
            let grey = RGBColor(110, 110, 110);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(*x, y0), (*x, y1)],
                    4,
                    4,
                    grey.stroke_width(1),
                ))
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1))
                });
        }
        finish(&mut chart, &root, corner)?;
    }
    Ok(out)
}

/// Where the legend goes so that it hides no data: the first corner (upper right, upper
/// left, lower right, lower left) whose legend-sized box holds no data point and no marker;
/// when every corner holds data, the upper right with the y range raised so that the box
/// lies above the data. Returns the corner and the (possibly raised) top of the y range.
/// `size` is the whole picture's; the box size is estimated from the labels (14 px font).
fn place_legend<'s>(
    points: impl Iterator<Item = (f64, f64)>,
    vlines: &[f64],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    labels: impl Iterator<Item = &'s str>,
    (width, height): (u32, u32),
) -> (SeriesLabelPosition, f64) {
    let (mut entries, mut longest) = (0usize, 0usize);
    for l in labels {
        entries += 1;
        longest = longest.max(l.chars().count());
    }
    // The plot area: the picture less margins (12), y labels (70), x labels (44), caption.
    let pw = (width as f64 - 24.0 - 70.0).max(1.0);
    let ph = (height as f64 - 24.0 - 44.0 - 30.0).max(1.0);
    let box_w = 20.0 + 15.0 + 7.6 * longest as f64 + 10.0 + 12.0;
    let box_h = entries as f64 * 20.0 + 10.0 + 12.0;
    let (fx, fy) = ((box_w / pw).min(0.95), (box_h / ph).min(0.95));
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, true, false),
        (SeriesLabelPosition::LowerRight, false, true),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let mut hits = [0usize; 4];
    let inside = |upper: bool, right: bool, x: f64, y: f64| {
        let u = (x - x0) / (x1 - x0);
        let v = (y - y0) / (y1 - y0);
        let in_x = if right { u >= 1.0 - fx } else { u <= fx };
        let in_y = if upper { v >= 1.0 - fy } else { v <= fy };
        in_x && in_y
    };
    for (x, y) in points.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        for (c, &(_, upper, right)) in corners.iter().enumerate() {
            hits[c] += inside(upper, right, x, y) as usize;
        }
    }
    for &x in vlines {
        for (c, &(_, _, right)) in corners.iter().enumerate() {
            let u = (x - x0) / (x1 - x0);
            if if right { u >= 1.0 - fx } else { u <= fx } {
                hits[c] += 1;
            }
        }
    }
    match corners.into_iter().zip(hits).find(|(_, h)| *h == 0) {
        Some(((pos, _, _), _)) => (pos, y1),
        None => (SeriesLabelPosition::UpperRight, y0 + (y1 - y0) / (1.0 - fy)),
    }
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the legend in `corner` and finishes the picture.
fn finish<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    corner: SeriesLabelPosition,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(corner)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// A histogram: `values` counted in `bins` equal bins, with labelled vertical markers
/// (e.g. the success threshold).
pub struct Histogram<'a> {
    /// The title above the histogram.
    pub title: String,
    /// The label of the value axis, with its unit.
    pub x_label: String,
    /// The values counted (non-finite ones are left out).
    pub values: &'a [f64],
    /// How many bins.
    pub bins: usize,
    /// Vertical lines at these values, with a label (a threshold, say).
    pub markers: Vec<(f64, String)>,
}

/// Bin edges `lo + i (hi - lo) / bins` and the count of finite values per bin.
fn bin_counts(values: &[f64], bins: usize) -> (f64, f64, Vec<u64>) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0, vec![0; bins]);
    }
    let hi = if hi > lo {
        hi
    } else {
        lo + 1e-9 * (1.0 + lo.abs())
    };
    let mut counts = vec![0u64; bins];
    for &v in values.iter().filter(|v| v.is_finite()) {
        let i = (((v - lo) / (hi - lo)) * bins as f64) as usize;
        counts[i.min(bins - 1)] += 1;
    }
    (lo, hi, counts)
}

/// Renders the histogram to the SVG file `name` of a result folder, `width` x `height`
/// pixels.
pub fn render_histogram(
    h: &Histogram,
    dir: &ResultDir,
    name: &str,
    size: (u32, u32),
) -> Result<(), OutputError> {
    stage(dir, name, render_histogram_svg(h, size))
}

/// Renders the histogram as an SVG document (what [`render_histogram`] writes).
pub fn render_histogram_svg(h: &Histogram, (width, height): (u32, u32)) -> Result<String, String> {
    let mut out = String::new();
    {
        let err = |e: &dyn std::fmt::Display| e.to_string();
        let bins = h.bins.max(1);
        let (lo, hi, counts) = bin_counts(h.values, bins);
        let (x0, x1) = range([lo, hi].into_iter().chain(h.markers.iter().map(|m| m.0)));
        let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
        let w = (hi - lo) / bins as f64;
        // Each bar as points along its edges, for the legend's placement.
        let bars: Vec<(f64, f64)> = counts
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .flat_map(|(i, &c)| {
                let a = lo + i as f64 * w;
                (0..=8).flat_map(move |k| {
                    let y = c as f64 * k as f64 / 8.0;
                    [(a, y), (a + w, y), (a + w / 2.0, y)]
                })
            })
            .collect();
        let runs_label = format!("{} runs", h.values.len());
        let (corner, top) = place_legend(
            bars.into_iter(),
            &h.markers.iter().map(|m| m.0).collect::<Vec<_>>(),
            (x0, x1),
            (0.0, top),
            std::iter::once(runs_label.as_str()).chain(h.markers.iter().map(|m| m.1.as_str())),
            (width, height),
        );
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&h.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..top)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&h.x_label)
            .y_desc("runs")
            .label_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| err(&e))?;
        let fill = PALETTE[0].mix(0.6).filled();
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &c)| {
                let a = lo + i as f64 * w;
                Rectangle::new([(a, 0.0), (a + w, c as f64)], fill)
            }))
            .map_err(|e| err(&e))?
            .label(runs_label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], fill));
        let bar_top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
        for (i, (x, label)) in h.markers.iter().enumerate() {
            let c = PALETTE[1 + i % (PALETTE.len() - 1)];
            chart
                .draw_series(LineSeries::new(
                    vec![(*x, 0.0), (*x, bar_top)],
                    c.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        finish(&mut chart, &root, corner)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_count_every_value_once() {
        let v = [0.0, 0.1, 0.2, 0.25, 0.9, 1.0, f64::NAN];
        let (lo, hi, c) = bin_counts(&v, 4);
        assert_eq!((lo, hi), (0.0, 1.0));
        assert_eq!(c, vec![3, 1, 0, 2], "the maximum falls in the last bin");
        let (_, _, c) = bin_counts(&[2.0, 2.0], 3);
        assert_eq!(c.iter().sum::<u64>(), 2);
    }

    #[test]
    fn decimation_keeps_the_envelope() {
        let x: Vec<f64> = (0..100_000).map(|i| i as f64).collect();
        let y: Vec<f64> = (0..100_000)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 } * (1.0 + i as f64 * 1e-5))
            .collect();
        let d = decimate(&x, &y);
        assert!(d.len() <= MAX_POINTS);
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!(max, y.iter().copied().fold(f64::MIN, f64::max));
        assert_eq!(min, y.iter().copied().fold(f64::MAX, f64::min));
        assert!(
            d.windows(2).all(|w| w[0].0 <= w[1].0),
            "points stay in time order"
        );
    }
}
