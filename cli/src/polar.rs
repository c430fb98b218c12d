//! Polar plots of a capability map: panels side by side, each with closed curves of the largest
//! recovered push (robot weights) against its direction. What the panels and curves are (cases
//! and controllers, push times, robots) is chosen by [`crate::capability`].

use std::path::Path;

use plotters::prelude::*;

use crate::plots::{head, no_negative_zero, render, Entry, Key, PlotError, FAMILY};

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// One closed curve: its legend label and its (direction in degrees, push in weights) points.
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One panel: its title and its curves (coloured in order, the same colour for the same place
/// in every panel).
pub struct Panel {
    pub title: String,
    pub curves: Vec<Curve>,
}

/// Writes `panels` side by side to `path` (PNG), on one radial scale.
pub fn write_polar_plot(path: &Path, panels: &[Panel]) -> Result<(), PlotError> {
    let top = panels
        .iter()
        .flat_map(|p| &p.curves)
        .flat_map(|c| &c.points)
        .map(|p| p.1)
        .fold(0.2, f64::max);
    let step = nice_step(top / 4.0);
    let radius = (top / step).ceil() * step;
    let extent = radius * 1.08;
    // Enough decimals for the ring step (0.2 weights: one).
    let decimals = (-step.log10()).ceil().clamp(0.0, 6.0) as usize;
    let label = move |v: &f64| no_negative_zero(format!("{v:.decimals$}"));
    render(path, (720 * panels.len().max(1) as u32, 790), |root| {
        let areas = root.split_evenly((1, panels.len().max(1)));
        for (area, panel) in areas.iter().zip(panels) {
            let entries: Vec<Entry> = panel
                .curves
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let key = Key::Line {
                        color: COLORS[i % COLORS.len()],
                        width: 3,
                        dashed: false,
                    };
                    Entry::new(c.label.clone(), key)
                })
                .collect();
            // The legend under the caption, above the plot: it covers no curve.
            let body = head(area, (&panel.title, 22), (&entries, 15), (16 + 56, 40))?;
            let builder = || {
                let mut b = ChartBuilder::on(&body);
                b.margin(16)
                    .margin_top(4)
                    .margin_right(40)
                    .x_label_area_size(40)
                    .y_label_area_size(56);
                b
            };
            // Equal scales on both axes, so that a circle of constant push looks round: the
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
                .x_desc("push along x (robot weights m g)")
                .y_desc("push along y (robot weights m g)")
                .label_style((FAMILY, 14))
                .x_label_formatter(&label)
                .y_label_formatter(&label)
                .draw()
                .map_err(|e| e.to_string())?;
            let grey = RGBColor(200, 200, 200);
            let mut ring = 1;
            while ring as f64 * step <= radius * (1.0 + 1e-9) {
                let r = ring as f64 * step;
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
                        label(&r),
                        (r * 0.72, r * 0.70),
                        (FAMILY, 13).into_font().color(&RGBColor(120, 120, 120)),
                    )))
                    .map_err(|e| e.to_string())?;
                ring += 1;
            }
            for (i, c) in panel.curves.iter().enumerate() {
                let mut curve: Vec<(f64, f64)> = c
                    .points
                    .iter()
                    .map(|&(deg, r)| {
                        let a = deg.to_radians();
                        (r * a.cos(), r * a.sin())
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
        // 0.8 weights in every direction: a circle at the outer ring.
        let panel = Panel {
            title: "standing".into(),
            curves: vec![Curve {
                label: "qp".into(),
                points: (0..32)
                    .map(|k| (f64::from(k) * 360.0 / 32.0, 0.8))
                    .collect(),
            }],
        };
        let path = std::env::temp_dir().join(format!("quadbal-polar-{}.png", std::process::id()));
        write_polar_plot(&path, &[panel]).unwrap();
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

    #[test]
    fn ring_steps_are_round_numbers() {
        assert_eq!(nice_step(0.17), 0.2);
        assert_eq!(nice_step(0.3), 0.5);
        assert_eq!(nice_step(120.0), 200.0);
    }
}
