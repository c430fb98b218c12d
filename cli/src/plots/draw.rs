//! How a figure is drawn: its series and panels, legends, axes and the PNG it is written to.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use quadbal::report::{RunInfo, Sample};

use super::style::*;

/// Points of a line in the plane.
/// A plot error: the file and the message.
pub type PlotError = (PathBuf, String);

pub(super) type Polyline = Vec<(f64, f64)>;

/// One line of a panel.
pub(super) struct Series {
    pub(super) label: String,
    pub(super) color: RGBColor,
    pub(super) dashed: bool,
    pub(super) points: Vec<(f64, f64)>,
}

impl Series {
    pub(super) fn new(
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
pub(super) struct Panel {
    pub(super) title: String,
    pub(super) y_label: String,
    /// Smallest y span shown (a constant signal with rounding noise stays a flat line).
    pub(super) min_span: f64,
    pub(super) series: Vec<Series>,
}

pub(super) fn time_series(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    samples.iter().map(|s| (s.t, f(s))).collect()
}

/// Steps shorter than this (in units of the axes' spans) are dropped from a drawn path.
pub(super) const MIN_STEP: f64 = 1.5e-3;

/// Runs of consecutive finite points (NaN breaks a line). A step longer than `jump` (in
/// units of `scale` per axis) is drawn as a path of its own: plotters joins the segments of a
/// thick path with unlimited miters, which turn a sharp corner into a long spike.
pub(super) fn segments(
    points: &[(f64, f64)],
    scale: (f64, f64),
    jump: f64,
) -> Vec<Vec<(f64, f64)>> {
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
pub(super) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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
pub(super) fn tick_label(v: f64, span: f64) -> String {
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

pub(super) fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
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
    pub(super) label: String,
    pub(super) key: Key,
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

/// Where each entry of a legend in `font_size` goes (x, row), flowing left to right from 0 and
/// wrapping at `width`; and the number of rows.
pub(super) fn legend_layout(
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
pub(super) fn draw_key(area: &Area, key: Key, (x, y): (i32, i32)) -> Result<(), String> {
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
pub(super) fn panel_head<'a>(
    area: &Area<'a>,
    title: &str,
    entries: &[Entry],
) -> Result<Area<'a>, String> {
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
pub(super) fn chart_on<'a, 'b>(body: &'a Area<'b>) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
    let mut b = ChartBuilder::on(body);
    b.margin(MARGIN)
        .margin_top(4)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    b
}

/// A figure of time-series panels on a grid of `cols` columns.
pub(super) fn figure(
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

pub(super) fn draw_panel(area: &Area, panel: &Panel, info: &RunInfo) -> Result<(), String> {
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
}
