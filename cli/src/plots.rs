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
//! no system library or font is needed. Each figure is rendered into memory and written as a
//! palette PNG ([`crate::indexed_png`]), to a temporary name and renamed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use quadbal::report::{RunInfo, Sample};
use quadbal::{ContactSet, Leg, N_LEGS};

/// The embedded font (DejaVu Sans; licence in `assets/fonts/LICENSE-DejaVu.txt`).
pub const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
pub(crate) const FAMILY: &str = "sans-serif";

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
/// The vertical line where a run stopped early.
const STOP_LINE: RGBColor = RGBColor(200, 0, 0);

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
    no_negative_zero(format!("{v:.decimals$}"))
}

/// `text` without the sign of a number that rounded to zero (`-0.0` is `0.0`).
pub(crate) fn no_negative_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
    }
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| (path.to_owned(), e.to_string())
}

/// Renders into an RGB buffer and writes it to `path` as a palette PNG
/// ([`crate::indexed_png`]), atomically.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<(), PlotError> {
    register_font();
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    (|| {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })()
    .map_err(err(path))?;
    let bytes = crate::indexed_png::encode(&rgb, size.0, size.1).map_err(err(path))?;
    quadbal::report::write_atomic(path, &bytes).map_err(err(path))
}

/// What a legend entry's key looks like.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Key {
    /// A filled band (the push window).
    Band(RGBColor),
    /// A line, solid or dashed as the series is drawn.
    Line {
        color: RGBColor,
        width: u32,
        dashed: bool,
    },
    /// A foot marker, filled or hollow.
    Dot { filled: bool },
}

/// One entry of a legend.
pub(crate) struct Entry {
    label: String,
    key: Key,
}

impl Entry {
    pub(crate) fn new(label: impl Into<String>, key: Key) -> Self {
        Entry {
            label: label.into(),
            key,
        }
    }
}

pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

const CAPTION_SIZE: u32 = 17;
const LEGEND_FONT: u32 = 12;
const KEY_WIDTH: i32 = 24;
/// Space around each panel and to the right of its plotting area (room for the last x label).
const MARGIN: i32 = 10;
const MARGIN_RIGHT: i32 = 22;
const Y_LABEL_AREA: i32 = 64;
const X_LABEL_AREA: i32 = 36;

/// Where each entry of a legend in `font_size` goes (x, row), flowing left to right from 0 and
/// wrapping at `width`; and the number of rows.
fn legend_layout(
    area: &Area,
    entries: &[Entry],
    font_size: u32,
    width: i32,
) -> (Vec<(i32, i32)>, i32) {
    let font = TextStyle::from((FAMILY, font_size).into_font());
    let (mut x, mut row) = (0, 0);
    let mut at = Vec::with_capacity(entries.len());
    for e in entries {
        let text = area
            .estimate_text_size(&e.label, &font)
            .map(|(w, _)| w as i32)
            .unwrap_or(7 * e.label.chars().count() as i32);
        let w = KEY_WIDTH + 5 + text;
        if x > 0 && x + w > width {
            (x, row) = (0, row + 1);
        }
        at.push((x, row));
        x += w + 16;
    }
    let rows = if entries.is_empty() { 0 } else { row + 1 };
    (at, rows)
}

/// Draws the legend key `key` with its left end at (x, y), y its middle.
fn draw_key(area: &Area, key: Key, (x, y): (i32, i32)) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    match key {
        Key::Band(c) => area
            .draw(&Rectangle::new(
                [(x, y - 5), (x + KEY_WIDTH, y + 5)],
                c.filled(),
            ))
            .map_err(e),
        Key::Line {
            color,
            width,
            dashed: false,
        } => area
            .draw(&PathElement::new(
                [(x, y), (x + KEY_WIDTH, y)],
                color.stroke_width(width),
            ))
            .map_err(e),
        Key::Line {
            color,
            width,
            dashed: true,
        } => {
            // Dashes of 6 with gaps of 3, as the series' (at the series' 6 on, 4 off, the
            // key would show only two).
            for d in [0, 9, 18] {
                area.draw(&PathElement::new(
                    [(x + d, y), (x + (d + 6).min(KEY_WIDTH), y)],
                    color.stroke_width(width),
                ))
                .map_err(e)?;
            }
            Ok(())
        }
        Key::Dot { filled: true } => area
            .draw(&Circle::new((x + KEY_WIDTH / 2, y), 4, BLACK.filled()))
            .map_err(e),
        Key::Dot { filled: false } => area
            .draw(&Circle::new(
                (x + KEY_WIDTH / 2, y),
                5,
                BLACK.stroke_width(1),
            ))
            .map_err(e),
    }
}

/// Draws a panel's caption and, below it and above the plotting area (so that it covers no
/// data), its legend; returns the area left for the chart.
fn panel_head<'a>(area: &Area<'a>, title: &str, entries: &[Entry]) -> Result<Area<'a>, String> {
    let left = MARGIN + Y_LABEL_AREA;
    head(
        area,
        (title, CAPTION_SIZE),
        (entries, LEGEND_FONT),
        (left, MARGIN_RIGHT),
    )
}

/// Draws a caption (text, font size) and, below it, a legend (entries, font size) whose rows
/// run from `left` pixels to `right` pixels short of the right edge; returns the area below.
pub(crate) fn head<'a>(
    area: &Area<'a>,
    (title, caption_size): (&str, u32),
    (entries, font_size): (&[Entry], u32),
    (left, right): (i32, i32),
) -> Result<Area<'a>, String> {
    let (w, _) = area.dim_in_pixel();
    let (at, rows) = legend_layout(area, entries, font_size, w as i32 - left - right);
    let caption = caption_size as i32 + 11;
    let row_height = font_size as i32 + 5;
    let height = caption + rows * row_height + if rows > 0 { 4 } else { 0 };
    let (top, body) = area.split_vertically(height);
    top.draw(&Text::new(
        title.to_owned(),
        (w as i32 / 2, 8),
        TextStyle::from((FAMILY, caption_size).into_font()).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(|e| e.to_string())?;
    let font =
        TextStyle::from((FAMILY, font_size).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (e, &(x, row)) in entries.iter().zip(&at) {
        let (x, y) = (left + x, caption + row * row_height + row_height / 2);
        draw_key(&top, e.key, (x, y))?;
        top.draw(&Text::new(
            e.label.clone(),
            (x + KEY_WIDTH + 5, y),
            font.clone(),
        ))
        .map_err(|e| e.to_string())?;
    }
    Ok(body)
}

/// A chart builder on `body` with the panels' margins and label areas.
fn chart_on<'a, 'b>(body: &'a Area<'b>) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
    let mut b = ChartBuilder::on(body);
    b.margin(MARGIN)
        .margin_top(4)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    b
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
    let size = (560 * cols as u32, 60 + 320 * rows as u32);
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

fn draw_panel(area: &Area, panel: &Panel, info: &RunInfo) -> Result<(), String> {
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
    let mut entries = Vec::new();
    if info.push.is_some() {
        entries.push(Entry::new("push", Key::Band(PUSH_BAND)));
    }
    if let Some(t) = info.stopped_at {
        let key = Key::Line {
            color: STOP_LINE,
            width: 2,
            dashed: false,
        };
        entries.push(Entry::new(format!("run stopped at {t:.3} s"), key));
    }
    // Unlabelled series (the lower limits) carry no legend entry.
    for s in panel.series.iter().filter(|s| !s.label.is_empty()) {
        let key = Key::Line {
            color: s.color,
            width: 2,
            dashed: s.dashed,
        };
        entries.push(Entry::new(s.label.as_str(), key));
    }
    let body = panel_head(area, &panel.title, &entries)?;
    let mut chart = chart_on(&body)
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
            .map_err(|e| e.to_string())?;
    }
    // A run that stopped early has no samples after this line: mark it, so the flat end of a
    // plot is not read as a recovery.
    if let Some(t) = info.stopped_at {
        chart
            .draw_series(std::iter::once(PathElement::new(
                [(t, y0), (t, y1)],
                STOP_LINE.stroke_width(2),
            )))
            .map_err(|e| e.to_string())?;
    }
    for s in &panel.series {
        let style = s.color.stroke_width(2);
        for seg in segments(&s.points, (x1 - x0, span), 0.03) {
            if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(seg, 6, 4, style))
                    .map_err(|e| e.to_string())?;
            } else {
                chart
                    .draw_series(LineSeries::new(seg, style))
                    .map_err(|e| e.to_string())?;
            }
        }
    }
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

/// The colours of the support polygons, in order of their stance sets.
const POLYGON_COLORS: [RGBColor; 5] = [GREY_, GREEN_, PURPLE_, RED_, ORANGE_];

/// The top view's legend: each support polygon (stance set, since when, vertices, the shrunk
/// vertices), one entry for the shrunk copies, the feet and the COP.
fn cop_legend(polygons: &[(ContactSet, f64, Polyline, Polyline)]) -> Vec<Entry> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Draws with `f` on a white `w` x `h` image; returns its RGB bytes.
    fn drawn(w: u32, h: u32, f: impl FnOnce(&Area) -> Result<(), String>) -> Vec<u8> {
        register_font();
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            f(&root).unwrap();
            root.present().unwrap();
        }
        rgb
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick_label(-0.00001, 1.0), "0.0");
        assert_eq!(tick_label(-0.0, 0.5), "0.00");
        assert_eq!(tick_label(-0.004, 0.5), "0.00");
        assert_eq!(tick_label(-0.04, 0.5), "-0.04");
        assert_eq!(tick_label(0.2, 1.0), "0.2");
        assert_eq!(no_negative_zero("-0".into()), "0");
        assert_eq!(no_negative_zero("-10".into()), "-10");
    }

    #[test]
    fn a_dashed_series_has_a_dashed_legend_key() {
        let white_runs = |dashed: bool| {
            let key = Key::Line {
                color: RED_,
                width: 2,
                dashed,
            };
            let rgb = drawn(40, 12, |a| draw_key(a, key, (8, 6)));
            let row: Vec<bool> = (8..8 + KEY_WIDTH as usize)
                .map(|x| rgb[3 * (6 * 40 + x)..][..3] == [255, 255, 255])
                .collect();
            assert!(!row[0] && !row[row.len() - 3], "{row:?}");
            row.windows(2).filter(|w| !w[0] && w[1]).count()
        };
        assert_eq!(white_runs(false), 0);
        assert_eq!(white_runs(true), 2);
    }

    #[test]
    fn the_legend_wraps_and_stays_above_the_plotting_area() {
        let key = Key::Band(PUSH_BAND);
        let entries: Vec<Entry> = (0..4)
            .map(|k| Entry::new(format!("a rather long label {k}"), key))
            .collect();
        let mut body_top = 0;
        drawn(400, 300, |a| {
            let (_, rows) = legend_layout(a, &entries, LEGEND_FONT, 400 - 74 - 22);
            assert_eq!(rows, 2);
            let body = panel_head(a, "title", &entries)?;
            body_top = body.get_base_pixel().1;
            Ok(())
        });
        // The caption, then two legend rows, then the chart.
        let row = LEGEND_FONT as i32 + 5;
        assert!(body_top >= CAPTION_SIZE as i32 + 11 + 2 * row, "{body_top}");
    }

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
