//! Bitmap text (8x8 glyphs, so no font files are needed): labels in the view, the title and
//! band text below it, and [`wrap`] for lines of a given width.

use crate::{colors, Canvas, Color};
use font8x8::UnicodeFonts;
use glam::DVec2;
use tiny_skia::Transform;

/// Glyph size of the bitmap font at scale 1 (px).
pub const GLYPH_PX: u32 = 8;

impl Canvas {
    /// Bitmap text with its top-left corner at pixel `(x, y)`, glyphs scaled by `scale`
    /// (1 = 8 px). Characters outside basic ASCII are drawn as `?`.
    pub fn text_px(&mut self, x: f32, y: f32, text: &str, color: Color, scale: u32) {
        self.glyphs(x, y, text, color, scale, false);
    }

    pub(crate) fn glyphs(
        &mut self,
        x: f32,
        y: f32,
        text: &str,
        color: Color,
        scale: u32,
        clipped: bool,
    ) {
        let scale = scale.max(1) as f32;
        let paint = Self::paint(color);
        let mut pen_x = x;
        for ch in text.chars() {
            let glyph = font8x8::BASIC_FONTS
                .get(ch)
                .or_else(|| font8x8::BASIC_FONTS.get('?'))
                .unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        if let Some(r) = tiny_skia::Rect::from_xywh(
                            pen_x + col as f32 * scale,
                            y + row as f32 * scale,
                            scale,
                            scale,
                        ) {
                            let clip = clipped.then_some(&self.clip);
                            self.pixmap
                                .fill_rect(r, &paint, Transform::identity(), clip);
                        }
                    }
                }
            }
            pen_x += GLYPH_PX as f32 * scale;
        }
    }

    /// Bitmap text anchored at a field point (top-left corner of the text at `p`), with a
    /// dark shadow so it reads on the carpet.
    pub fn text(&mut self, p: DVec2, text: &str, color: Color, scale: u32) {
        if !p.is_finite() {
            return;
        }
        let (x, y) = self.to_px(p);
        self.glyphs(x + 1.0, y + 1.0, text, colors::BLACK, scale, true);
        self.glyphs(x, y, text, color, scale, true);
    }

    /// The picture's title, as a caption at the top of the band below the view (so it
    /// covers nothing drawn in the view; call it before the band's other text); double size
    /// when it fits the width.
    pub fn title(&mut self, text: &str) {
        let chars = text.chars().count() as u32;
        let scale = if chars * GLYPH_PX * 2 + 16 <= self.width() {
            2
        } else {
            1
        };
        let y = self.legend_cursor_y as f32;
        self.text_px(8.0, y, text, colors::WHITE, scale);
        self.legend_cursor_y += GLYPH_PX * scale + 8;
    }

    /// Text in the band below the view, below what the band already holds, wrapped at
    /// spaces to the picture width.
    pub fn band_text(&mut self, text: &str) {
        let max_chars = ((self.width().saturating_sub(16)) / GLYPH_PX).max(1) as usize;
        for line in wrap(text, max_chars) {
            let y = self.legend_cursor_y as f32;
            self.text_px(8.0, y, &line, colors::WHITE, 1);
            self.legend_cursor_y += GLYPH_PX + 5;
        }
    }
}

/// Splits `text` into lines of at most `max_chars` characters, at spaces where possible.
pub fn wrap(text: &str, max_chars: usize) -> Vec<String> {
    let max_chars = max_chars.max(1);
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let mut word = word.to_string();
        loop {
            let need = line.chars().count() + usize::from(!line.is_empty()) + word.chars().count();
            if need <= max_chars {
                if !line.is_empty() {
                    line.push(' ');
                }
                line.push_str(&word);
                break;
            }
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
                continue;
            }
            // A word longer than a line: cut it.
            let head: String = word.chars().take(max_chars).collect();
            word = word.chars().skip(max_chars).collect();
            lines.push(head);
            if word.is_empty() {
                break;
            }
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}
