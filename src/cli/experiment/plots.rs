//! SVG plots of the experiments (`docs/results.md`), written by hand (no
//! plotting crate): line panels with error bars (95% Wilson intervals on
//! rates, interquartile ranges on runtimes) and an optional caption, and
//! stacked bars. The text depends only on the data (fixed number
//! formatting), so the same rows give the same bytes.

use std::fmt::Write as _;
use std::path::Path;

/// How a line is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// Success rates, runtimes.
    Solid,
    /// Failure rates.
    Dashed,
    /// Hang rates.
    Dotted,
}

/// One point: x position, value and, for a rate, its interval.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// x position (0, 1, 2, … index into the panel's labels).
    pub x: f64,
    /// Value.
    pub y: f64,
    /// Lower and upper end of the interval, if any.
    pub interval: Option<(f64, f64)>,
}

/// One line of a panel.
pub struct Line {
    /// Legend text.
    pub name: String,
    /// Colour index (0 EPike, 1 Pike, …).
    pub colour: usize,
    /// Stroke.
    pub stroke: Stroke,
    /// The points.
    pub points: Vec<Point>,
}

/// One panel: a title, axis names, tick labels for x, and its lines.
pub struct Panel {
    /// Title.
    pub title: String,
    /// x axis name.
    pub x_name: String,
    /// y axis name.
    pub y_name: String,
    /// Labels of the integer x positions 0, 1, 2, ….
    pub x_labels: Vec<String>,
    /// Upper end of the y axis.
    pub y_max: f64,
    /// The lines.
    pub lines: Vec<Line>,
}

const COLOURS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
const LIGHT: [&str; 4] = ["#a6c8e4", "#f0a9a9", "#abdaab", "#d4c4e5"];

/// The 95% Wilson score interval of `k` successes in `n` trials.
pub fn wilson(k: u32, n: u32) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (z, n, p) = (1.959_963_984_540_054_f64, f64::from(n), f64::from(k) / f64::from(n));
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn dash(stroke: Stroke) -> &'static str {
    match stroke {
        Stroke::Solid => "",
        Stroke::Dashed => " stroke-dasharray=\"7 4\"",
        Stroke::Dotted => " stroke-dasharray=\"2 3\"",
    }
}

/// A "nice" step for about five ticks up to `max`.
fn tick_step(max: f64) -> f64 {
    let raw = (max / 5.0).max(1e-9);
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    mag * if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 2.5 {
        2.5
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    }
}

const PW: f64 = 400.0; // panel width
const PH: f64 = 330.0; // panel height
const LEGEND: f64 = 22.0; // height of one legend row
const CAPTION: f64 = 24.0; // height of the caption line

/// The SVG text of panels laid out in rows of `columns`, each with its legend
/// below, and `caption` (if not empty) as one line under them all.
pub fn svg(panels: &[Panel], columns: usize, caption: &str) -> String {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let legend_rows = panels.iter().map(|p| p.lines.len().div_ceil(2)).max().unwrap_or(0) as f64;
    let cell_h = PH + legend_rows * LEGEND;
    let caption_h = if caption.is_empty() { 0.0 } else { CAPTION };
    let (w, h) = (PW * columns as f64, cell_h * rows as f64 + caption_h);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" \
         font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    for (i, p) in panels.iter().enumerate() {
        let (ox, oy) = (PW * (i % columns) as f64, cell_h * (i / columns) as f64);
        panel(&mut s, p, ox, oy);
    }
    if !caption.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"13\">{}</text>",
            w / 2.0,
            h - 8.0,
            escape(caption)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn panel(s: &mut String, p: &Panel, ox: f64, oy: f64) {
    let (left, right, top, bottom) = (ox + 58.0, ox + PW - 14.0, oy + 34.0, oy + PH - 48.0);
    let n = p.x_labels.len().max(1) as f64;
    let x_of = |x: f64| left + (right - left) * (x + 0.5) / n;
    let y_max = if p.y_max > 0.0 { p.y_max } else { 1.0 };
    let y_of = |y: f64| bottom - (bottom - top) * (y / y_max).clamp(0.0, 1.0);
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"14\">{}</text>",
        (left + right) / 2.0,
        oy + 20.0,
        escape(&p.title)
    );
    // Grid and y ticks.
    let step = tick_step(y_max);
    let mut t = 0.0;
    while t <= y_max + 1e-9 {
        let y = y_of(t);
        let _ =
            writeln!(s, "<line x1=\"{left:.1}\" y1=\"{y:.1}\" x2=\"{right:.1}\" y2=\"{y:.1}\" stroke=\"#e4e4e4\"/>");
        let label = if step < 1.0 { format!("{t:.2}") } else { format!("{t:.0}") };
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{label}</text>", left - 5.0, y + 4.0);
        t += step;
    }
    let _ = writeln!(
        s,
        "<rect x=\"{left:.1}\" y=\"{top:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"black\"/>",
        right - left,
        bottom - top
    );
    for (k, label) in p.x_labels.iter().enumerate() {
        let x = x_of(k as f64);
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{bottom:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"black\"/>",
            bottom + 4.0
        );
        let _ = writeln!(
            s,
            "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            bottom + 17.0,
            escape(label)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
        (left + right) / 2.0,
        bottom + 34.0,
        escape(&p.x_name)
    );
    let (yx, yy) = (ox + 14.0, (top + bottom) / 2.0);
    let _ = writeln!(
        s,
        "<text x=\"{yx:.1}\" y=\"{yy:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {yx:.1} {yy:.1})\">{}</text>",
        escape(&p.y_name)
    );
    // Lines, slightly offset sideways so that their error bars do not overlap.
    let count = p.lines.len().max(1) as f64;
    for (li, line) in p.lines.iter().enumerate() {
        let colour = COLOURS[line.colour % COLOURS.len()];
        let shift = (li as f64 - (count - 1.0) / 2.0) * 3.0;
        let pts: Vec<(f64, f64)> = line.points.iter().map(|q| (x_of(q.x) + shift, y_of(q.y))).collect();
        for (q, &(x, _)) in line.points.iter().zip(&pts) {
            if let Some((lo, hi)) = q.interval {
                let (a, b) = (y_of(lo), y_of(hi));
                let _ = writeln!(
                    s,
                    "<path d=\"M{:.1} {a:.1}H{:.1}M{x:.1} {a:.1}V{b:.1}M{:.1} {b:.1}H{:.1}\" stroke=\"{colour}\" \
                     stroke-opacity=\"0.55\" fill=\"none\"/>",
                    x - 3.0,
                    x + 3.0,
                    x - 3.0,
                    x + 3.0
                );
            }
        }
        if pts.len() > 1 {
            let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"{}/>",
                d.join(" "),
                dash(line.stroke)
            );
        }
        for &(x, y) in &pts {
            let _ = writeln!(s, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3\" fill=\"{colour}\"/>");
        }
        // Legend below the axes, two entries a row.
        let (lx, ly) = (ox + 20.0 + (li % 2) as f64 * (PW / 2.0 - 10.0), oy + PH - 4.0 + (li / 2) as f64 * LEGEND);
        let _ = writeln!(
            s,
            "<line x1=\"{lx:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{colour}\" stroke-width=\"2\"{}/>",
            lx + 26.0,
            dash(line.stroke)
        );
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>", lx + 32.0, ly + 4.0, escape(&line.name));
    }
}

/// Draw panels into an SVG file, `columns` a row, with `caption` ("" for none) under them.
pub fn draw(path: &Path, panels: &[Panel], columns: usize, caption: &str) -> Result<(), String> {
    std::fs::write(path, svg(panels, columns, caption)).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// One row of a bar chart: a label and, per team, (name, success, failure, hang) rates.
pub struct BarRow {
    /// Row label (a case).
    pub label: String,
    /// Per team: (name, success, failure, hang).
    pub teams: Vec<(String, f64, f64, f64)>,
}

/// Horizontal stacked bars (success dark, failure light, hang grey) per row and team, as SVG text.
pub fn bars_svg(title: &str, rows: &[BarRow]) -> String {
    let teams = rows.first().map_or(1, |r| r.teams.len().max(1));
    let band = 12.0;
    let row_h = band * teams as f64 + 8.0;
    let (left, width, top) = (300.0, 560.0, 44.0);
    let h = top + row_h * rows.len() as f64 + 70.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"{h:.0}\" viewBox=\"0 0 900 {h:.0}\" \
         font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(s, "<text x=\"450\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">{}</text>", escape(title));
    for (r, row) in rows.iter().enumerate() {
        let y0 = top + row_h * r as f64;
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            left - 8.0,
            y0 + row_h / 2.0 + 2.0,
            escape(&row.label)
        );
        for (t, (_, sr, fr, hr)) in row.teams.iter().enumerate() {
            let y = y0 + 4.0 + band * t as f64;
            let mut x = left;
            for (rate, fill) in [(*sr, COLOURS[t % 4]), (*fr, LIGHT[t % 4]), (*hr, "#aaaaaa")] {
                if rate > 0.0 {
                    let w = width * rate;
                    let _ = writeln!(
                        s,
                        "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{:.1}\" fill=\"{fill}\"/>",
                        band - 2.0
                    );
                    x += w;
                }
            }
        }
    }
    let bottom = top + row_h * rows.len() as f64;
    for k in 0..=4 {
        let x = left + width * k as f64 / 4.0;
        let _ =
            writeln!(s, "<line x1=\"{x:.1}\" y1=\"{top:.1}\" x2=\"{x:.1}\" y2=\"{bottom:.1}\" stroke=\"#cccccc\"/>");
        let _ = writeln!(
            s,
            "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{:.2}</text>",
            bottom + 16.0,
            k as f64 / 4.0
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">share of runs: success (dark), failure (light), hang (grey)</text>",
        left + width / 2.0,
        bottom + 34.0
    );
    for (t, (name, ..)) in rows.first().map(|r| r.teams.clone()).unwrap_or_default().iter().enumerate() {
        let x = left + 140.0 * t as f64;
        let y = bottom + 48.0;
        let _ = writeln!(s, "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"14\" height=\"10\" fill=\"{}\"/>", COLOURS[t % 4]);
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>", x + 20.0, y + 9.0, escape(name));
    }
    s.push_str("</svg>\n");
    s
}

/// Draw the bars into an SVG file.
pub fn draw_bars(path: &Path, title: &str, rows: &[BarRow]) -> Result<(), String> {
    std::fs::write(path, bars_svg(title, rows)).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_known_values() {
        // 8 of 10: (0.490, 0.943); 0 of 20: (0, 0.161).
        let (lo, hi) = wilson(8, 10);
        assert!((lo - 0.4902).abs() < 1e-3 && (hi - 0.9433).abs() < 1e-3, "{lo} {hi}");
        let (lo, hi) = wilson(0, 20);
        assert!(lo == 0.0 && (hi - 0.1611).abs() < 1e-3, "{hi}");
        assert_eq!(wilson(0, 0), (0.0, 1.0));
    }

    #[test]
    fn svg_escapes_text_and_is_deterministic() {
        let p = Panel {
            title: "a < b & c".into(),
            x_name: "x".into(),
            y_name: "y".into(),
            x_labels: vec!["1".into(), "2".into()],
            y_max: 1.0,
            lines: vec![Line {
                name: "EPike".into(),
                colour: 0,
                stroke: Stroke::Dashed,
                points: vec![
                    Point { x: 0.0, y: 0.5, interval: Some(wilson(5, 10)) },
                    Point { x: 1.0, y: 1.0, interval: None },
                ],
            }],
        };
        let a = svg(std::slice::from_ref(&p), 1, "");
        assert!(a.contains("a &lt; b &amp; c") && a.contains("stroke-dasharray") && a.ends_with("</svg>\n"));
        assert!(!a.contains("a < b"));
        assert_eq!(a, svg(std::slice::from_ref(&p), 1, ""), "the same panels give the same bytes");
        // A caption is one more line at the bottom, escaped, and makes the picture taller.
        let c = svg(&[p], 1, "bars: 25th to 75th percentile & more");
        assert!(c.contains(">bars: 25th to 75th percentile &amp; more</text>"));
        let height = |s: &str| s.split("height=\"").nth(1).and_then(|h| h.split('"').next()).unwrap().to_string();
        assert_eq!(height(&a).parse::<f64>().unwrap() + CAPTION, height(&c).parse::<f64>().unwrap());
    }
}
