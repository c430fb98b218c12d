//! PNG plots of a run, reproducing the paper's figures 3-14 (the numbers are those of the
//! standing push; the oblique push's Fig. 8 is its `body_pose.png`, the walking push's Fig. 9-14
//! are its `body_pose`, `swing_tip`, `accelerations`, `swing_accelerations`, `contact_forces`
//! and `cop` plots):
//!
//! | file | paper | what |
//! |---|---|---|
//! | `body_pose.png` | Fig. 3, 8, 9 | body x, y, z, yaw, pitch, roll: desired vs actual |
//! | `accelerations.png` | Fig. 4, 11 | body accelerations: desired (PD) vs admissible (QP) |
//! | `joint_torques.png` | Fig. 5 | the 12 joint torques |
//! | `contact_forces.png` | Fig. 6, 13 | per foot F_x, F_y against the slip limits +-mu F_z (and the controller's +-mu_A F_z), and F_z |
//! | `cop.png` | Fig. 7, 14 | the COP path inside the support polygons (x-y), and its margin over time |
//! | `swing_tip.png` | Fig. 10 | swing-foot position: target vs actual (walking) |
//! | `swing_accelerations.png` | Fig. 12 | swing-foot accelerations: desired vs admissible (walking) |
//!
//! Drawn with `plotters`' bitmap backend and an embedded font (DejaVu Sans, `assets/fonts`), so
//! no system library or font is needed. Each file is written to a temporary name and renamed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::FontStyle;

use quadbal::report::{RunInfo, Sample};
use quadbal::{ContactSet, Leg, N_LEGS};

/// The embedded font (DejaVu Sans; licence in `assets/fonts/LICENSE-DejaVu.txt`).
pub const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The font is compiled in and known to parse; a failure would show as missing text.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// A plot error: the file and the message.
pub type PlotError = (PathBuf, String);

const BLUE_: RGBColor = RGBColor(31, 119, 180);
const ORANGE_: RGBColor = RGBColor(255, 127, 14);
const GREEN_: RGBColor = RGBColor(44, 160, 44);
const RED_: RGBColor = RGBColor(214, 39, 40);
const PURPLE_: RGBColor = RGBColor(148, 103, 189);
const GREY_: RGBColor = RGBColor(110, 110, 110);
const PUSH_BAND: RGBColor = RGBColor(255, 228, 196);

/// Points of a line in the plane.
type Polyline = Vec<(f64, f64)>;

/// One line of a panel.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

impl Series {
    fn new(
        label: impl Into<String>,
        color: RGBColor,
        dashed: bool,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Series {
            label: label.into(),
            color,
            dashed,
            points,
        }
    }
}

/// One chart of a figure.
struct Panel {
    title: String,
    y_label: String,
    /// Smallest y span shown (a constant signal with rounding noise stays a flat line).
    min_span: f64,
    series: Vec<Series>,
}

fn time_series(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    samples.iter().map(|s| (s.t, f(s))).collect()
}

/// Steps shorter than this (in units of the axes' spans) are dropped from a drawn path.
const MIN_STEP: f64 = 1.5e-3;

/// Runs of consecutive finite points (NaN breaks a line). A step longer than `jump` (in
/// units of `scale` per axis) is drawn as a path of its own: plotters joins the segments of a
/// thick path with unlimited miters, which turn a sharp corner into a long spike.
fn segments(points: &[(f64, f64)], scale: (f64, f64), jump: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            continue;
        }
        if let Some(&(px, py)) = cur.last() {
            let d = (((x - px) / scale.0).powi(2) + ((y - py) / scale.1).powi(2)).sqrt();
            if d > jump {
                out.push(std::mem::take(&mut cur));
                out.push(vec![(px, py), (x, y)]);
            } else if d < MIN_STEP {
                // Sub-pixel steps: thick paths of them render as hollow outlines.
                continue;
            }
        }
        cur.push((x, y));
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A range covering `values` with 5 % padding (a small band around a constant).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-9 * (lo.abs() + hi.abs()).max(1e-9) {
        0.05 * span
    } else {
        1e-3 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

/// A tick label with as many decimals as a tenth of `span` needs.
fn tick_label(v: f64, span: f64) -> String {
    let decimals = (-(span / 10.0).log10()).ceil().clamp(0.0, 9.0) as usize;
    let v = if v.abs() < span * 1e-9 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| (path.to_owned(), e.to_string())
}

/// Renders to a temporary file beside `path` (the encoder needs the `.png` name), then
/// renames it.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<(), PlotError> {
    register_font();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".tmp{}-{name}", std::process::id()));
    let result = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })();
    let result = result
        .map_err(err(path))
        .and_then(|_| std::fs::rename(&tmp, path).map_err(err(path)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A figure of time-series panels on a grid of `cols` columns.
fn figure(
    path: &Path,
    title: &str,
    panels: &[Panel],
    cols: usize,
    info: &RunInfo,
) -> Result<(), PlotError> {
    let rows = panels.len().div_ceil(cols);
    let size = (560 * cols as u32, 60 + 300 * rows as u32);
    render(path, size, |root| {
        let root = root
            .titled(title, (FAMILY, 24))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            draw_panel(area, panel, info)?;
        }
        Ok(())
    })
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    panel: &Panel,
    info: &RunInfo,
) -> Result<(), String> {
    let (x0, x1) = (0.0, info.duration.max(info.control_period));
    let (mut y0, mut y1) = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1)),
    );
    if y1 - y0 < panel.min_span {
        let c = 0.5 * (y0 + y1);
        (y0, y1) = (c - 0.5 * panel.min_span, c + 0.5 * panel.min_span);
    }
    let span = y1 - y0;
    let y_format = move |v: &f64| tick_label(*v, span);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FAMILY, 17))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(panel.y_label.as_str())
        .y_label_formatter(&y_format)
        .label_style((FAMILY, 12))
        .axis_desc_style((FAMILY, 13))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    if let Some((ps, pe)) = info.push {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(ps, y0), (pe, y1)],
                PUSH_BAND.filled(),
            )))
            .map_err(|e| e.to_string())?
            .label("push")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], PUSH_BAND.filled()));
    }
    for s in &panel.series {
        let style = s.color.stroke_width(2);
        let mut labelled = false;
        for seg in segments(&s.points, (x1 - x0, span), 0.03) {
            let anno = if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(seg, 6, 4, style))
                    .map_err(|e| e.to_string())?
            } else {
                chart
                    .draw_series(LineSeries::new(seg, style))
                    .map_err(|e| e.to_string())?
            };
            // Unlabelled series (the lower limits) carry no legend entry.
            if !labelled && !s.label.is_empty() {
                let c = s.color;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2))
                });
                labelled = true;
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FAMILY, 12))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

const COORD: [&str; 6] = ["x", "y", "z", "yaw", "pitch", "roll"];
const UNIT: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];

fn body_pose(samples: &[Sample]) -> Vec<Panel> {
    (0..6)
        .map(|i| Panel {
            title: format!("body {}", COORD[i]),
            y_label: format!("{} ({})", COORD[i], UNIT[i]),
            min_span: 2e-3,
            series: vec![
                Series::new(
                    "desired",
                    ORANGE_,
                    true,
                    time_series(samples, |s| s.q_des[i]),
                ),
                Series::new("actual", BLUE_, false, time_series(samples, |s| s.q[i])),
            ],
        })
        .collect()
}

fn accelerations(samples: &[Sample]) -> Vec<Panel> {
    let unit = ["m/s²", "m/s²", "m/s²", "rad/s²", "rad/s²", "rad/s²"];
    (0..6)
        .map(|i| Panel {
            title: format!("body {} acceleration", COORD[i]),
            y_label: format!("{} ({})", COORD[i], unit[i]),
            min_span: 0.05,
            series: vec![
                Series::new(
                    "desired (PD)",
                    ORANGE_,
                    true,
                    time_series(samples, |s| s.qdd_des[i]),
                ),
                Series::new(
                    "admissible",
                    BLUE_,
                    false,
                    time_series(samples, |s| s.qdd_adm[i]),
                ),
            ],
        })
        .collect()
}

fn torques(samples: &[Sample]) -> Vec<Panel> {
    let colors = [BLUE_, ORANGE_, GREEN_];
    Leg::ALL
        .iter()
        .map(|&leg| Panel {
            title: format!("{} joint torques", leg.name()),
            y_label: "torque (N m)".into(),
            min_span: 1.0,
            series: ["HAA", "HFE", "KFE"]
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    Series::new(
                        *name,
                        colors[k],
                        false,
                        time_series(samples, |s| s.tau[3 * leg.index() + k]),
                    )
                })
                .collect(),
        })
        .collect()
}

/// A value on the feet of the gait's stance set, NaN off it.
fn on_stance(s: &Sample, leg: Leg, x: f64) -> f64 {
    if s.contacts.contains(leg) {
        x
    } else {
        f64::NAN
    }
}

fn contact_forces(samples: &[Sample], info: &RunInfo) -> Vec<Panel> {
    let mut panels = Vec::new();
    for &leg in &Leg::ALL {
        let j = leg.index();
        let fz = |s: &Sample| on_stance(s, leg, s.force[(2, j)]);
        let mut series = vec![
            Series::new(
                "F_x",
                BLUE_,
                false,
                time_series(samples, |s| on_stance(s, leg, s.force[(0, j)])),
            ),
            Series::new(
                "F_y",
                GREEN_,
                false,
                time_series(samples, |s| on_stance(s, leg, s.force[(1, j)])),
            ),
            Series::new(
                format!("±μ F_z (μ = {})", info.mu),
                RED_,
                true,
                time_series(samples, |s| info.mu * fz(s)),
            ),
        ];
        series.push(Series::new(
            "",
            RED_,
            true,
            time_series(samples, |s| -info.mu * fz(s)),
        ));
        if (info.mu_controller - info.mu).abs() > 1e-12 {
            series.push(Series::new(
                format!("±μ_A F_z (μ_A = {:.3})", info.mu_controller),
                PURPLE_,
                true,
                time_series(samples, |s| info.mu_controller * fz(s)),
            ));
            series.push(Series::new(
                "",
                PURPLE_,
                true,
                time_series(samples, |s| -info.mu_controller * fz(s)),
            ));
        }
        panels.push(Panel {
            title: format!("{} tangential forces and slip limits", leg.name()),
            y_label: "force (N)".into(),
            min_span: 2.0,
            series,
        });
        panels.push(Panel {
            title: format!("{} normal force", leg.name()),
            y_label: "F_z (N)".into(),
            min_span: 2.0,
            series: vec![Series::new("F_z", BLUE_, false, time_series(samples, fz))],
        });
    }
    panels
}

fn swing_tip(samples: &[Sample]) -> Vec<Panel> {
    let mut panels = Vec::new();
    for &leg in &Leg::ALL {
        let j = leg.index();
        if !samples.iter().any(|s| !s.contacts.contains(leg)) {
            continue;
        }
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            panels.push(Panel {
                title: format!("{} foot {axis}", leg.name()),
                y_label: format!("{axis} (m)"),
                min_span: 2e-3,
                series: vec![
                    Series::new(
                        "target",
                        ORANGE_,
                        true,
                        time_series(samples, |s| s.swing_target[j][a]),
                    ),
                    Series::new(
                        "actual",
                        BLUE_,
                        false,
                        time_series(samples, |s| s.feet[(a, j)]),
                    ),
                ],
            });
        }
    }
    panels
}

fn swing_accelerations(samples: &[Sample]) -> Vec<Panel> {
    let mut panels = Vec::new();
    for &leg in &Leg::ALL {
        let j = leg.index();
        if !samples.iter().any(|s| !s.contacts.contains(leg)) {
            continue;
        }
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            panels.push(Panel {
                title: format!("{} foot {axis} acceleration", leg.name()),
                y_label: format!("{axis} (m/s²)"),
                min_span: 0.05,
                series: vec![
                    Series::new(
                        "desired (PD)",
                        ORANGE_,
                        true,
                        time_series(samples, |s| s.tip_acc_des[j][a]),
                    ),
                    Series::new(
                        "admissible",
                        BLUE_,
                        false,
                        time_series(samples, |s| s.tip_acc_adm[j][a]),
                    ),
                ],
            });
        }
    }
    panels
}

/// The COP figure: left, the x-y plane with the feet, each distinct support polygon and the COP
/// path; right, the COP's margin inside the polygon over time.
fn cop_figure(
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
    let (mut x0, mut x1) = range(feet.iter().chain(cop.iter()).map(|p| p.0));
    let (mut y0, mut y1) = range(feet.iter().chain(cop.iter()).map(|p| p.1));
    // Equal scales on both axes.
    let (w, h) = (x1 - x0, y1 - y0);
    let side = w.max(h) * 1.1;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (x0, x1, y0, y1) = (
        cx - side / 2.0,
        cx + side / 2.0,
        cy - side / 2.0,
        cy + side / 2.0,
    );
    render(path, (1200, 640), |root| {
        let root = root
            .titled(title, (FAMILY, 24))
            .map_err(|e| e.to_string())?;
        let (left, right) = root.split_horizontally(620);
        let mut chart = ChartBuilder::on(&left)
            .caption(
                "centre of pressure in the support polygon (top view)",
                (FAMILY, 17),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FAMILY, 12))
            .axis_desc_style((FAMILY, 13))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        let colors = [GREY_, GREEN_, PURPLE_, RED_, ORANGE_];
        for (k, (set, since, verts, shrunk)) in polygons.iter().enumerate() {
            let c = colors[k % colors.len()];
            if verts.len() >= 2 {
                let mut closed = verts.clone();
                closed.push(verts[0]);
                chart
                    .draw_series(LineSeries::new(closed, c.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(format!("support {set} from {since:.2} s"))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
            if shrunk.len() >= 3 {
                let mut closed = shrunk.clone();
                closed.push(shrunk[0]);
                chart
                    .draw_series(DashedLineSeries::new(closed, 5, 4, c.stroke_width(1)))
                    .map_err(|e| e.to_string())?;
            }
        }
        let first = samples.first();
        if let Some(s) = first {
            chart
                .draw_series(
                    (0..N_LEGS)
                        .map(|j| Circle::new((s.feet[(0, j)], s.feet[(1, j)]), 5, BLACK.filled())),
                )
                .map_err(|e| e.to_string())?
                .label("feet (start)")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
        }
        if let Some(s) = samples.last() {
            chart
                .draw_series((0..N_LEGS).map(|j| {
                    Circle::new((s.feet[(0, j)], s.feet[(1, j)]), 7, BLACK.stroke_width(1))
                }))
                .map_err(|e| e.to_string())?
                .label("feet (end)")
                .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.stroke_width(1)));
        }
        let mut labelled = false;
        for seg in segments(&cop, (x1 - x0, y1 - y0), 0.02) {
            let a = chart
                // One pixel: the steps of the COP are tiny, and thick paths of them render badly.
                .draw_series(LineSeries::new(seg, BLUE_.stroke_width(1)))
                .map_err(|e| e.to_string())?;
            if !labelled {
                a.label("COP").legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], BLUE_.stroke_width(2))
                });
                labelled = true;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FAMILY, 12))
            .draw()
            .map_err(|e| e.to_string())?;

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
fn shrunk_vertices(s: &Sample) -> Vec<(f64, f64)> {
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

/// Writes every plot of the run into `dir`; returns the file names.
pub fn write_all(dir: &Path, info: &RunInfo, samples: &[Sample]) -> Result<Vec<String>, PlotError> {
    let tag = format!(
        "{} — {} plant, {} controller",
        info.scenario, info.plant, info.controller
    );
    let mut written = Vec::new();
    let mut out = |name: &str| {
        written.push(name.to_owned());
        dir.join(name)
    };
    figure(
        &out("body_pose.png"),
        &format!("Body pose: {tag}"),
        &body_pose(samples),
        3,
        info,
    )?;
    figure(
        &out("accelerations.png"),
        &format!("Body accelerations, desired vs admissible: {tag}"),
        &accelerations(samples),
        3,
        info,
    )?;
    figure(
        &out("joint_torques.png"),
        &format!("Joint torques: {tag}"),
        &torques(samples),
        2,
        info,
    )?;
    figure(
        &out("contact_forces.png"),
        &format!("Contact forces and slip limits: {tag}"),
        &contact_forces(samples, info),
        2,
        info,
    )?;
    cop_figure(
        &out("cop.png"),
        &format!("Centre of pressure: {tag}"),
        samples,
        info,
    )?;
    if info.walking {
        figure(
            &out("swing_tip.png"),
            &format!("Swing foot: {tag}"),
            &swing_tip(samples),
            3,
            info,
        )?;
        figure(
            &out("swing_accelerations.png"),
            &format!("Swing-foot accelerations, desired vs admissible: {tag}"),
            &swing_accelerations(samples),
            3,
            info,
        )?;
    }
    Ok(written)
}
