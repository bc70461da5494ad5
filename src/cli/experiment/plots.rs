//! SVG plots of the experiments, drawn with the `plotters` crate.

use plotters::prelude::*;
use std::path::Path;

/// One line of a panel: a name, a colour index, dashed or not, and its points.
pub struct Line {
    /// Legend text.
    pub name: String,
    /// Colour index (0 EPike, 1 Pike, …).
    pub colour: usize,
    /// Dashed (failure rates).
    pub dashed: bool,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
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

const COLOURS: [RGBColor; 4] =
    [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];

/// Draw panels side by side into an SVG file.
pub fn draw(path: &Path, panels: &[Panel]) -> Result<(), String> {
    let width = 420 * panels.len().max(1) as u32;
    let root = SVGBackend::new(path, (width, 360)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((1, panels.len().max(1)));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let n = panel.x_labels.len().max(1);
        let labels = panel.x_labels.clone();
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(-0.3f64..(n as f64 - 0.7), 0f64..panel.y_max)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(panel.x_name.as_str())
            .y_desc(panel.y_name.as_str())
            .x_labels(n)
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                    labels[i as usize].clone()
                } else {
                    String::new()
                }
            })
            .draw()
            .map_err(|e| e.to_string())?;
        for line in &panel.lines {
            let colour = COLOURS[line.colour % COLOURS.len()];
            let style = ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: 2 };
            let series = chart
                .draw_series(if line.dashed {
                    dashed(&line.points, style)
                } else {
                    vec![PathElement::new(line.points.clone(), style)]
                })
                .map_err(|e| e.to_string())?;
            let legend_dashed = line.dashed;
            series.label(line.name.as_str()).legend(move |(x, y)| {
                if legend_dashed {
                    PathElement::new(vec![(x, y), (x + 6, y)], style)
                } else {
                    PathElement::new(vec![(x, y), (x + 18, y)], style)
                }
            });
            chart
                .draw_series(line.points.iter().map(|&(x, y)| Circle::new((x, y), 3, colour.filled())))
                .map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::MiddleRight)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// A dashed polyline as short path segments.
fn dashed(points: &[(f64, f64)], style: ShapeStyle) -> Vec<PathElement<(f64, f64)>> {
    let mut out = Vec::new();
    for w in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        for k in 0..10 {
            if k % 2 == 0 {
                let (a, b) = (k as f64 / 10.0, (k + 1) as f64 / 10.0);
                out.push(PathElement::new(
                    vec![(x0 + (x1 - x0) * a, y0 + (y1 - y0) * a), (x0 + (x1 - x0) * b, y0 + (y1 - y0) * b)],
                    style,
                ));
            }
        }
    }
    out
}

/// One row of a bar chart: a label and, per team, (success, failure, hang) rates.
pub struct BarRow {
    /// Row label (a case).
    pub label: String,
    /// Per team: (name, success, failure, hang).
    pub teams: Vec<(String, f64, f64, f64)>,
}

/// Horizontal stacked bars (success, failure, hang) per row and team, into an SVG file.
pub fn draw_bars(path: &Path, title: &str, rows: &[BarRow]) -> Result<(), String> {
    let n = rows.len().max(1);
    let teams = rows.first().map_or(1, |r| r.teams.len().max(1));
    let height = 90 + 26 * teams as u32 * n as u32;
    let root = SVGBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let labels: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(14)
        .x_label_area_size(36)
        .y_label_area_size(300)
        .build_cartesian_2d(0f64..1f64, -0.5f64..(n as f64 - 0.5))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc("share of runs: success (dark), failure (light), hang (grey)")
        .y_labels(n)
        .y_label_formatter(&|y| {
            let i = y.round();
            if (y - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[labels.len() - 1 - i as usize].clone()
            } else {
                String::new()
            }
        })
        .draw()
        .map_err(|e| e.to_string())?;
    let band = 0.8 / teams as f64;
    for (r, row) in rows.iter().enumerate() {
        let y = (n - 1 - r) as f64;
        for (t, (name, s, f, h)) in row.teams.iter().enumerate() {
            let colour = COLOURS[t % COLOURS.len()];
            let top = y + 0.4 - band * t as f64;
            let bottom = top - band * 0.9;
            let parts = [
                (0.0, *s, colour.filled()),
                (*s, s + f, colour.mix(0.35).filled()),
                (s + f, s + f + h, RGBColor(170, 170, 170).filled()),
            ];
            chart
                .draw_series(
                    parts
                        .iter()
                        .filter(|p| p.1 > p.0)
                        .map(|&(a, b, style)| Rectangle::new([(a, bottom), (b, top)], style)),
                )
                .map_err(|e| e.to_string())?;
            if r == 0 {
                let _ = name;
            }
        }
    }
    for (t, (name, ..)) in rows.first().map(|r| r.teams.clone()).unwrap_or_default().iter().enumerate() {
        let colour = COLOURS[t % COLOURS.len()];
        chart
            .draw_series(std::iter::once(Rectangle::new([(0.0, -0.5), (0.0, -0.5)], colour.filled())))
            .map_err(|e| e.to_string())?
            .label(name.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
