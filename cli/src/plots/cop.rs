//! The COP figure: the path of the centre of pressure inside the support polygons (top view) and
//! its margin over time.

use std::path::Path;

use plotters::prelude::*;

use quadbal::report::{RunInfo, Sample};
use quadbal::{ContactSet, N_LEGS};

use super::draw::*;
use super::style::*;

/// The colours of the support polygons, in order of their stance sets.
pub(super) const POLYGON_COLORS: [RGBColor; 5] = [GREY_, GREEN_, PURPLE_, RED_, ORANGE_];

/// The top view's legend: each support polygon (stance set, since when, vertices, the shrunk
/// vertices), one entry for the shrunk copies, the feet and the COP.
pub(super) fn cop_legend(polygons: &[(ContactSet, f64, Polyline, Polyline)]) -> Vec<Entry> {
    let mut entries: Vec<Entry> = polygons
        .iter()
        .enumerate()
        .filter(|(_, p)| p.2.len() >= 2)
        .map(|(k, (set, since, _, _))| {
            let key = Key::Line {
                color: POLYGON_COLORS[k % POLYGON_COLORS.len()],
                width: 2,
                dashed: false,
            };
            Entry::new(format!("support {set} from {since:.2} s"), key)
        })
        .collect();
    if polygons.iter().any(|p| p.3.len() >= 3) {
        let key = Key::Line {
            color: GREY_,
            width: 1,
            dashed: true,
        };
        entries.push(Entry::new("each shrunk by the controller's margin", key));
    }
    entries.push(Entry::new("feet (start)", Key::Dot { filled: true }));
    entries.push(Entry::new("feet (end)", Key::Dot { filled: false }));
    let cop = Key::Line {
        color: BLUE_,
        width: 2,
        dashed: false,
    };
    entries.push(Entry::new("COP", cop));
    entries
}

/// The COP figure: left, the x-y plane with the feet, each distinct support polygon and the COP
/// path; right, the COP's margin inside the polygon over time.
pub(super) fn cop_figure(
    path: &Path,
    title: &str,
    samples: &[Sample],
    info: &RunInfo,
) -> Result<(), PlotError> {
    // Distinct stance sets in order, each with the polygon at its first tick.
    let mut polygons: Vec<(ContactSet, f64, Polyline, Polyline)> = Vec::new();
    for s in samples {
        if polygons.last().map(|p| p.0) != Some(s.contacts) {
            let verts: Vec<(f64, f64)> = s.support.vertices().iter().map(|v| (v.x, v.y)).collect();
            let shrunk = shrunk_vertices(s);
            polygons.push((s.contacts, s.t, verts, shrunk));
        }
    }
    let cop: Vec<(f64, f64)> = samples.iter().map(|s| (s.cop.x, s.cop.y)).collect();
    let feet: Vec<(f64, f64)> = samples
        .iter()
        .flat_map(|s| (0..N_LEGS).map(move |j| (s.feet[(0, j)], s.feet[(1, j)])))
        .collect();
    let (x0, x1) = range(feet.iter().chain(cop.iter()).map(|p| p.0));
    let (y0, y1) = range(feet.iter().chain(cop.iter()).map(|p| p.1));
    let entries = cop_legend(&polygons);
    render(path, (1200, 680), |root| {
        let root = root
            .titled(title, (FAMILY, 24))
            .map_err(|e| e.to_string())?;
        let (left, right) = root.split_horizontally(620);
        let body = panel_head(
            &left,
            "centre of pressure in the support polygon (top view)",
            &entries,
        )?;
        // Equal scales on both axes: the ranges cover the data and have the shape of the
        // plotting area (measured on a chart with the same layout; building draws nothing).
        let (pw, ph) = chart_on(&body)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(|e| e.to_string())?
            .plotting_area()
            .dim_in_pixel();
        let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
        let scale = ((x1 - x0) / pw).max((y1 - y0) / ph) * 1.05;
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let (x0, x1) = (cx - scale * pw / 2.0, cx + scale * pw / 2.0);
        let (y0, y1) = (cy - scale * ph / 2.0, cy + scale * ph / 2.0);
        let mut chart = chart_on(&body)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let (xs, ys) = (x1 - x0, y1 - y0);
        let x_format = move |v: &f64| tick_label(*v, xs);
        let y_format = move |v: &f64| tick_label(*v, ys);
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .x_label_formatter(&x_format)
            .y_label_formatter(&y_format)
            .label_style((FAMILY, 12))
            .axis_desc_style((FAMILY, 13))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, (_, _, verts, shrunk)) in polygons.iter().enumerate() {
            let c = POLYGON_COLORS[k % POLYGON_COLORS.len()];
            if verts.len() >= 2 {
                let mut closed = verts.clone();
                closed.push(verts[0]);
                chart
                    .draw_series(LineSeries::new(closed, c.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
            }
            if shrunk.len() >= 3 {
                let mut closed = shrunk.clone();
                closed.push(shrunk[0]);
                chart
                    .draw_series(DashedLineSeries::new(closed, 5, 4, c.stroke_width(1)))
                    .map_err(|e| e.to_string())?;
            }
        }
        if let Some(s) = samples.first() {
            chart
                .draw_series(
                    (0..N_LEGS)
                        .map(|j| Circle::new((s.feet[(0, j)], s.feet[(1, j)]), 5, BLACK.filled())),
                )
                .map_err(|e| e.to_string())?;
        }
        if let Some(s) = samples.last() {
            chart
                .draw_series((0..N_LEGS).map(|j| {
                    Circle::new((s.feet[(0, j)], s.feet[(1, j)]), 7, BLACK.stroke_width(1))
                }))
                .map_err(|e| e.to_string())?;
        }
        // Two pixels wide, drawn as four one-pixel paths a pixel apart: plotters' thick paths
        // of the COP's many short, turning steps render as hollow outlines.
        for seg in segments(&cop, (x1 - x0, y1 - y0), 0.02) {
            for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let shifted = seg.iter().map(|&(x, y)| (x + dx * scale, y - dy * scale));
                chart
                    .draw_series(LineSeries::new(shifted, BLUE_))
                    .map_err(|e| e.to_string())?;
            }
        }

        let margin = Panel {
            title: "COP distance inside the support polygon".into(),
            y_label: "margin (m)".into(),
            min_span: 2e-3,
            series: vec![
                Series::new(
                    "COP margin",
                    BLUE_,
                    false,
                    time_series(samples, |s| s.cop_margin),
                ),
                Series::new(
                    "controller's margin",
                    RED_,
                    false,
                    time_series(samples, |s| {
                        if s.support.edges().is_empty() {
                            f64::NAN
                        } else {
                            s.support.margin()
                        }
                    }),
                ),
            ],
        };
        draw_panel(&right, &margin, info)
    })
}

/// Vertices of the polygon shrunk by the controller's margin: consecutive shrunk edge lines
/// intersected.
pub(super) fn shrunk_vertices(s: &Sample) -> Vec<(f64, f64)> {
    let edges = s.support.edges();
    if edges.len() < 3 {
        return Vec::new();
    }
    let n = edges.len();
    (0..n)
        .filter_map(|i| {
            let (a, b) = (edges[(i + n - 1) % n], edges[i]);
            let det = a.normal.x * b.normal.y - a.normal.y * b.normal.x;
            (det.abs() > 1e-12).then(|| {
                (
                    (-a.offset * b.normal.y + b.offset * a.normal.y) / det,
                    (-b.offset * a.normal.x + a.offset * b.normal.x) / det,
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shrunk_support_polygon_has_a_legend_entry() {
        let square = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let small = vec![(0.1, 0.1), (0.9, 0.1), (0.9, 0.9), (0.1, 0.9)];
        let polygons = vec![(ContactSet::ALL, 0.0, square, small)];
        let labels: Vec<String> = cop_legend(&polygons).into_iter().map(|e| e.label).collect();
        assert_eq!(
            labels,
            [
                "support LF,RF,LH,RH from 0.00 s",
                "each shrunk by the controller's margin",
                "feet (start)",
                "feet (end)",
                "COP"
            ]
        );
    }
}
