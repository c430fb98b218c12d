//! The capability map as a polar plot: per case a panel, per controller a closed curve of the
//! largest recovered push force against its direction.

use std::path::Path;

use plotters::prelude::*;

use crate::plots::{render, PlotError};
use quadbal::sweep::SweepPoint;

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Writes the polar plot of `points` to `path` (PNG).
pub fn write_polar_plot(path: &Path, points: &[SweepPoint]) -> Result<(), PlotError> {
    let mut cases: Vec<&str> = Vec::new();
    let mut controllers: Vec<&str> = Vec::new();
    for p in points {
        if !cases.contains(&p.case.as_str()) {
            cases.push(&p.case);
        }
        if !controllers.contains(&p.controller) {
            controllers.push(p.controller);
        }
    }
    let top = points.iter().map(|p| p.max_force_n).fold(100.0, f64::max);
    let step = nice_step(top / 4.0);
    let radius = (top / step).ceil() * step;
    let extent = radius * 1.08;
    render(path, (720 * cases.len().max(1) as u32, 760), |root| {
        let panels = root.split_evenly((1, cases.len().max(1)));
        for (panel, case) in panels.iter().zip(&cases) {
            // Equal scales on both axes, so that a circle of constant force looks round: the
            // plotting area is what is left of the panel after the margins, labels and caption.
            let (w, h) = panel.dim_in_pixel();
            let aspect = (f64::from(w) - 16.0 - 40.0 - 56.0) / (f64::from(h) - 32.0 - 40.0 - 30.0);
            let x_extent = extent * aspect.max(0.1);
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("largest recovered 0.1 s push: {case}"),
                    ("sans-serif", 22),
                )
                .margin(16)
                .margin_right(40)
                .x_label_area_size(40)
                .y_label_area_size(56)
                .build_cartesian_2d(-x_extent..x_extent, -extent..extent)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("push force along x (N)")
                .y_desc("push force along y (N)")
                .label_style(("sans-serif", 14))
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.0}"))
                .draw()
                .map_err(|e| e.to_string())?;
            let grey = RGBColor(200, 200, 200);
            let mut r = step;
            while r <= radius + 1e-9 {
                let circle: Vec<(f64, f64)> = (0..=120)
                    .map(|k| {
                        let a = std::f64::consts::TAU * f64::from(k) / 120.0;
                        (r * a.cos(), r * a.sin())
                    })
                    .collect();
                chart
                    .draw_series(LineSeries::new(circle, grey))
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{r:.0} N"),
                        (r * 0.72, r * 0.70),
                        ("sans-serif", 13)
                            .into_font()
                            .color(&RGBColor(120, 120, 120)),
                    )))
                    .map_err(|e| e.to_string())?;
                r += step;
            }
            for (i, controller) in controllers.iter().enumerate() {
                let mut curve: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| p.case == *case && p.controller == *controller)
                    .map(|p| {
                        let a = p.direction_deg.to_radians();
                        (p.max_force_n * a.cos(), p.max_force_n * a.sin())
                    })
                    .collect();
                if let Some(&first) = curve.first() {
                    curve.push(first);
                }
                let color = COLORS[i % COLORS.len()];
                chart
                    .draw_series(LineSeries::new(curve.clone(), color.stroke_width(3)))
                    .map_err(|e| e.to_string())?
                    .label(*controller)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3))
                    });
                chart
                    .draw_series(curve.iter().map(|&p| Circle::new(p, 4, color.filled())))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    })
}

/// 1, 2 or 5 times a power of ten, at least `x`.
fn nice_step(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= x)
        .unwrap_or(10.0 * p)
}
