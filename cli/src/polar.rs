//! The capability map as a polar plot: per case a panel, per controller a closed curve of the
//! largest recovered push force against its direction.

use std::path::Path;

use plotters::prelude::*;

use crate::plots::{head, no_negative_zero, render, Entry, Key, PlotError, FAMILY};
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
    let entries: Vec<Entry> = controllers
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let key = Key::Line {
                color: COLORS[i % COLORS.len()],
                width: 3,
                dashed: false,
            };
            Entry::new(*c, key)
        })
        .collect();
    render(path, (720 * cases.len().max(1) as u32, 790), |root| {
        let panels = root.split_evenly((1, cases.len().max(1)));
        for (panel, case) in panels.iter().zip(&cases) {
            // The legend under the caption, above the plot: it covers no curve.
            let title = format!("largest recovered 0.1 s push: {case}");
            let body = head(panel, (&title, 22), (&entries, 15), (16 + 56, 40))?;
            let builder = || {
                let mut b = ChartBuilder::on(&body);
                b.margin(16)
                    .margin_top(4)
                    .margin_right(40)
                    .x_label_area_size(40)
                    .y_label_area_size(56);
                b
            };
            // Equal scales on both axes, so that a circle of constant force looks round: the
            // ranges cover the largest circle and have the plotting area's shape (measured on
            // a chart of the same layout; building one draws nothing).
            let (w, h) = builder()
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(|e| e.to_string())?
                .plotting_area()
                .dim_in_pixel();
            let aspect = (f64::from(w.max(1)) / f64::from(h.max(1))).clamp(0.1, 10.0);
            let (x_extent, y_extent) = if aspect >= 1.0 {
                (extent * aspect, extent)
            } else {
                (extent, extent / aspect)
            };
            let mut chart = builder()
                .build_cartesian_2d(-x_extent..x_extent, -y_extent..y_extent)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("push force along x (N)")
                .y_desc("push force along y (N)")
                .label_style((FAMILY, 14))
                .x_label_formatter(&|v| no_negative_zero(format!("{v:.0}")))
                .y_label_formatter(&|v| no_negative_zero(format!("{v:.0}")))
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
                        (FAMILY, 13).into_font().color(&RGBColor(120, 120, 120)),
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
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(curve.iter().map(|&p| Circle::new(p, 4, color.filled())))
                    .map_err(|e| e.to_string())?;
            }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_round_map_is_drawn_round_and_whole_as_a_palette_png() {
        // 400 N in every direction: a circle at the outer ring.
        let points: Vec<SweepPoint> = (0..32)
            .map(|k| SweepPoint {
                case: "standing".into(),
                controller: "qp",
                direction_deg: f64::from(k) * 360.0 / 32.0,
                max_force_n: 400.0,
                failed_at_n: Some(410.0),
                runs: 1,
            })
            .collect();
        let path = std::env::temp_dir().join(format!("quadbal-polar-{}.png", std::process::id()));
        write_polar_plot(&path, &points).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let mut reader = png::Decoder::new(bytes.as_slice()).read_info().unwrap();
        assert_eq!(reader.info().color_type, png::ColorType::Indexed);
        let palette = reader.info().palette.as_ref().unwrap().to_vec();
        let width = reader.info().width as usize;
        let mut pixels = vec![0; reader.output_buffer_size()];
        reader.next_frame(&mut pixels).unwrap();
        // The extent of the curve's colour, below the legend (whose key has that colour too).
        let blue = COLORS[0];
        let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
        for (i, &p) in pixels.iter().enumerate() {
            let c = &palette[3 * p as usize..3 * p as usize + 3];
            let (x, y) = (i % width, i / width);
            if c == [blue.0, blue.1, blue.2] && y > 90 {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
        let (w, h) = ((x1 - x0) as f64, (y1 - y0) as f64);
        assert!(x0 > 60 && x1 < width - 40, "{x0}..{x1} of {width}");
        assert!((w / h - 1.0).abs() < 0.03, "{w} x {h} px");
    }
}
