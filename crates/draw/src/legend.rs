//! The [`Legend`] and colour bar in the band below the view.

use crate::{color_scale, colors, Canvas, Color, GLYPH_PX};
use tiny_skia::{FillRule, PathBuilder, Transform};

/// A legend symbol.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Symbol {
    /// A filled dot.
    Dot(Color),
    /// A ring.
    Ring(Color),
    /// A line segment.
    Line(Color),
    /// A robot of a team colour.
    Robot(Color),
    /// A filled box.
    Box(Color),
    /// A cross.
    Cross(Color),
}

/// Legend entries, drawn by [`Canvas::legend`] in the band below the view.
#[derive(Debug, Clone, Default)]
pub struct Legend {
    entries: Vec<(Symbol, String)>,
}

impl Legend {
    /// An empty legend.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one entry.
    pub fn add(&mut self, symbol: Symbol, label: impl Into<String>) -> &mut Self {
        self.entries.push((symbol, label.into()));
        self
    }

    /// The entries.
    pub fn entries(&self) -> &[(Symbol, String)] {
        &self.entries
    }
}

impl Canvas {
    fn symbol_px(&mut self, x: f32, y: f32, s: Symbol) {
        let p = PathBuilder::from_circle(x + 8.0, y + 6.0, 5.0);
        match s {
            Symbol::Dot(c) | Symbol::Robot(c) => {
                if let Some(p) = p {
                    self.pixmap.fill_path(
                        &p,
                        &Self::paint(c),
                        FillRule::Winding,
                        Transform::identity(),
                        None,
                    );
                    if matches!(s, Symbol::Robot(_)) {
                        self.stroke_px(&p, colors::BLACK, 1.0);
                    }
                }
            }
            Symbol::Ring(c) => {
                if let Some(p) = p {
                    self.stroke_px(&p, c, 2.0);
                }
            }
            Symbol::Line(c) => {
                let mut pb = PathBuilder::new();
                pb.move_to(x, y + 6.0);
                pb.line_to(x + 16.0, y + 6.0);
                if let Some(p) = pb.finish() {
                    self.stroke_px(&p, c, 3.0);
                }
            }
            Symbol::Box(c) => {
                if let Some(r) = tiny_skia::Rect::from_xywh(x + 2.0, y + 1.0, 12.0, 10.0) {
                    self.pixmap
                        .fill_rect(r, &Self::paint(c), Transform::identity(), None);
                }
            }
            Symbol::Cross(c) => {
                let mut pb = PathBuilder::new();
                pb.move_to(x + 3.0, y + 1.0);
                pb.line_to(x + 13.0, y + 11.0);
                pb.move_to(x + 3.0, y + 11.0);
                pb.line_to(x + 13.0, y + 1.0);
                if let Some(p) = pb.finish() {
                    self.stroke_px(&p, c, 2.0);
                }
            }
        }
    }

    /// Draws the legend in the band below the view, entries laid out left to right and
    /// wrapped to the picture width. Entries that do not fit in the band are dropped.
    pub fn legend(&mut self, legend: &Legend) {
        let row_h = 18u32;
        let mut x = 8.0f32;
        let mut y = self.legend_cursor_y as f32;
        let limit = (self.view_h_px + self.band_px) as f32;
        for (sym, label) in legend.entries() {
            let w = 22.0 + (label.chars().count() as u32 * GLYPH_PX) as f32 + 18.0;
            if x > 8.0 && x + w > self.width() as f32 {
                x = 8.0;
                y += row_h as f32;
            }
            if y + 12.0 > limit {
                break;
            }
            self.symbol_px(x, y, *sym);
            self.text_px(x + 22.0, y + 2.0, label, colors::WHITE, 1);
            x += w;
        }
        self.legend_cursor_y = (y as u32) + row_h;
    }

    /// A horizontal green-to-red colour bar in the band, labelled at both ends and with a
    /// caption.
    pub fn color_bar(&mut self, low_label: &str, high_label: &str, caption: &str) {
        let y = self.legend_cursor_y as f32;
        let x0 = 8.0 + (low_label.chars().count() as u32 * GLYPH_PX) as f32 + 6.0;
        let w = 200.0f32;
        self.text_px(8.0, y + 2.0, low_label, colors::WHITE, 1);
        for i in 0..w as u32 {
            let c = color_scale(i as f64 / (w as f64 - 1.0));
            if let Some(r) = tiny_skia::Rect::from_xywh(x0 + i as f32, y, 1.0, 12.0) {
                self.pixmap
                    .fill_rect(r, &Self::paint(c), Transform::identity(), None);
            }
        }
        self.text_px(x0 + w + 6.0, y + 2.0, high_label, colors::WHITE, 1);
        let xc = x0 + w + 18.0 + (high_label.chars().count() as u32 * GLYPH_PX) as f32;
        let caption_w = (caption.chars().count() as u32 * GLYPH_PX) as f32;
        if xc + caption_w + 8.0 <= self.width() as f32 {
            self.text_px(xc, y + 2.0, caption, colors::WHITE, 1);
            self.legend_cursor_y += 18;
        } else {
            // Too wide beside the bar: on the lines below it.
            self.legend_cursor_y += 18;
            self.band_text(caption);
        }
    }
}
