//! The plots' style: the embedded font, the colours and the sizes of the layout.

use std::sync::Once;

use plotters::prelude::*;
use plotters::style::FontStyle;

/// The embedded font (DejaVu Sans; licence in `assets/fonts/LICENSE-DejaVu.txt`).
pub const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
pub(crate) const FAMILY: &str = "sans-serif";

pub(super) static REGISTER: Once = Once::new();

pub(super) fn register_font() {
    REGISTER.call_once(|| {
        // The font is compiled in and known to parse; a failure would show as missing text.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

pub(super) const BLUE_: RGBColor = RGBColor(31, 119, 180);
pub(super) const ORANGE_: RGBColor = RGBColor(255, 127, 14);
pub(super) const GREEN_: RGBColor = RGBColor(44, 160, 44);
pub(super) const RED_: RGBColor = RGBColor(214, 39, 40);
pub(super) const PURPLE_: RGBColor = RGBColor(148, 103, 189);
pub(super) const GREY_: RGBColor = RGBColor(110, 110, 110);
pub(super) const PUSH_BAND: RGBColor = RGBColor(255, 228, 196);
/// The vertical line where a run stopped early.
pub(super) const STOP_LINE: RGBColor = RGBColor(200, 0, 0);

pub(super) const CAPTION_SIZE: u32 = 17;
pub(super) const LEGEND_FONT: u32 = 12;
pub(super) const KEY_WIDTH: i32 = 24;
/// Space around each panel and to the right of its plotting area (room for the last x label).
pub(super) const MARGIN: i32 = 10;
pub(super) const MARGIN_RIGHT: i32 = 22;
pub(super) const Y_LABEL_AREA: i32 = 64;
pub(super) const X_LABEL_AREA: i32 = 36;
