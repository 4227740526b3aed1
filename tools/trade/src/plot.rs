//! The cost-against-error plot (SVG, drawn by plotters): one marker per scene and
//! configuration, colour for the configuration, shape for the scene, log-log.

use crate::scenes::{Config, SceneDef};
use plotters::coord::CoordTranslate;
use plotters::prelude::*;
use std::error::Error;
use std::path::Path;

/// One run on the plot.
pub struct Point {
    /// Index into the scenes.
    pub scene: usize,
    /// Index into the configurations.
    pub config: usize,
    /// CPU (or, for the parallel row, wall) ms per simulated second.
    pub cost: f64,
    /// SV vertex RMS against the reference run, m.
    pub error: f64,
}

/// Tableau's ten colours and one more: the configurations, by index.
const COLOURS: [RGBColor; 11] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
];

fn colour(config: usize) -> RGBColor {
    COLOURS[config % COLOURS.len()]
}

/// The whole decades that hold `values` (at least one decade; 1..10 for none).
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (1.0, 10.0);
    }
    let (a, b) = (lo.log10().floor(), hi.log10().ceil());
    (10f64.powf(a), 10f64.powf(b.max(a + 1.0)))
}

/// A scene's marker (circle, triangle, square, cross, then round again) at `at`, in the area's
/// own coordinates.
fn marker<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    shape: usize,
    at: CT::From,
    c: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    CT::From: Clone + 'static,
{
    let e = EmptyElement::at(at);
    let style = c.filled();
    match shape % 4 {
        0 => area.draw(&(e + Circle::new((0, 0), 5, style))),
        1 => area.draw(&(e + TriangleMarker::new((0, 0), 7, style))),
        2 => area.draw(&(e + Rectangle::new([(-5, -5), (5, 5)], style))),
        _ => area.draw(&(e + Cross::new((0, 0), 5, c.stroke_width(2)))),
    }
}

/// Writes the plot of `points` to `path` as SVG.
pub fn plot(
    points: &[Point],
    configs: &[Config],
    scenes: &[SceneDef],
    path: &Path,
) -> Result<(), Box<dyn Error>> {
    let root = SVGBackend::new(path, (1000, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(720);
    // Log axes cannot show a zero: a run identical to the reference is counted, not drawn.
    let shown: Vec<&Point> = points
        .iter()
        .filter(|p| p.cost > 0.0 && p.error > 0.0 && p.cost.is_finite() && p.error.is_finite())
        .collect();
    let (x0, x1) = decades(shown.iter().map(|p| p.cost));
    let (y0, y1) = decades(shown.iter().map(|p| p.error));
    let mut chart = ChartBuilder::on(&left)
        .caption("Cost against error (FRF trade report)", ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        // A hair past the decades, so that rounding keeps their end ticks and labels.
        .build_cartesian_2d(
            (x0 * 0.999..x1 * 1.001).log_scale(),
            (y0 * 0.999..y1 * 1.001).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("cost: CPU ms per simulated second")
        .y_desc("error: SV vertex RMS, m")
        .x_label_formatter(&|v| format!("{v:e}"))
        .y_label_formatter(&|v| format!("{v:e}"))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    let area = chart.plotting_area();
    for p in &shown {
        marker(area, p.scene, (p.cost, p.error), colour(p.config))?;
    }
    let text = ("sans-serif", 15).into_font();
    let mut y = 56;
    for (ci, cfg) in configs.iter().enumerate().skip(1) {
        right.draw(&Rectangle::new(
            [(10, y - 6), (22, y + 6)],
            colour(ci).filled(),
        ))?;
        right.draw(&Text::new(cfg.name, (32, y - 8), text.clone()))?;
        y += 24;
    }
    y += 12;
    for (si, s) in scenes.iter().enumerate() {
        marker(&right, si, (16, y), BLACK)?;
        right.draw(&Text::new(s.name, (32, y - 8), text.clone()))?;
        y += 24;
    }
    let exact = points.len() - shown.len();
    if exact > 0 {
        y += 12;
        let note = format!("{exact} run(s) equal to the reference: not drawn");
        right.draw(&Text::new(note, (10, y), ("sans-serif", 12).into_font()))?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decades bound the values; nothing to bound gives one decade.
    #[test]
    fn decades_bound_the_values() {
        let (a, b) = decades([0.003, 0.2].into_iter());
        assert!(
            (a - 1e-3).abs() < 1e-12 && (b - 1.0).abs() < 1e-12,
            "{a} {b}"
        );
        let (a, b) = decades([5.0].into_iter());
        assert!(
            (a - 1.0).abs() < 1e-12 && (b - 10.0).abs() < 1e-12,
            "{a} {b}"
        );
        assert_eq!(decades(std::iter::empty()), (1.0, 10.0));
    }
}
