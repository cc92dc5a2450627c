//! Small drawing helpers for sslplan's pictures (figures, heatmaps): a [`Canvas`] over a
//! rectangle of the field plane with a field-to-pixel transform, field markings, robots,
//! ball, paths, dots and rings, a green-to-red [`color_scale`], bitmap text (8x8 glyphs, so
//! no font files are needed) for labels and a [`Legend`], and PNG output.
//!
//! World coordinates are the field's (m, x to the right, y up); pixels have y down. Sizes in
//! metres (robot radius, ring radius) are drawn to scale; line widths and marker sizes that
//! must stay readable are given in pixels.
//!
//! ```
//! use sslplan_draw::{Canvas, Legend, Symbol, colors};
//! use sslplan_world::{DVec2, Field};
//! let field = Field::DIVISION_B;
//! let mut c = Canvas::for_field(&field, 40.0, 40).unwrap();
//! c.field(&field);
//! c.robot(DVec2::new(-1.0, 0.5), Some(3), colors::YELLOW);
//! c.ball(DVec2::ZERO);
//! c.polyline(&[DVec2::new(-1.0, 0.5), DVec2::new(1.0, -0.5)], colors::ORANGE, 2.0);
//! let mut legend = Legend::new();
//! legend.add(Symbol::Line(colors::ORANGE), "path");
//! c.legend(&legend);
//! let png = c.encode_png().unwrap();
//! assert!(png.starts_with(b"\x89PNG"));
//! ```

#![warn(missing_docs)]

use font8x8::UnicodeFonts;
use glam::DVec2;
use sslplan_world::{Field, Rect, BALL_RADIUS, ROBOT_RADIUS};
use std::path::Path;
use tiny_skia::{
    Color as SkColor, FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Stroke,
    Transform,
};

/// Errors of the drawing crate.
#[derive(Debug, thiserror::Error)]
pub enum DrawError {
    /// The requested picture has a non-finite or empty view, or is too large (over 16k px).
    #[error("invalid canvas: {0}")]
    InvalidCanvas(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// Writing the file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// An RGBA colour (8 bits per channel, alpha 255 = opaque).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
    /// Alpha (opacity).
    pub a: u8,
}

impl Color {
    /// A colour from its channels.
    pub const fn rgba(r: u8, g: u8, b: u8, a: u8) -> Color {
        Color { r, g, b, a }
    }

    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b, a: 255 }
    }

    fn sk(self) -> SkColor {
        SkColor::from_rgba8(self.r, self.g, self.b, self.a)
    }
}

/// Colours used across sslplan's pictures.
pub mod colors {
    use super::Color;
    /// Field carpet.
    pub const CARPET: Color = Color::rgba(30, 110, 50, 255);
    /// Field lines.
    pub const LINE: Color = Color::rgba(240, 240, 240, 255);
    /// Yellow team.
    pub const YELLOW: Color = Color::rgba(245, 215, 20, 255);
    /// Blue team.
    pub const BLUE: Color = Color::rgba(40, 90, 230, 255);
    /// Ball.
    pub const BALL: Color = Color::rgba(255, 120, 0, 255);
    /// Orange (for example unchecked trajectory parts).
    pub const ORANGE: Color = Color::rgba(255, 150, 30, 255);
    /// Green.
    pub const GREEN: Color = Color::rgba(40, 220, 60, 255);
    /// Red.
    pub const RED: Color = Color::rgba(230, 30, 30, 255);
    /// Magenta (for example a marked collision).
    pub const MAGENTA: Color = Color::rgba(230, 40, 220, 255);
    /// Cyan.
    pub const CYAN: Color = Color::rgba(40, 220, 230, 255);
    /// White.
    pub const WHITE: Color = Color::rgba(255, 255, 255, 255);
    /// Black.
    pub const BLACK: Color = Color::rgba(0, 0, 0, 255);
    /// Dark grey (legend band).
    pub const DARK: Color = Color::rgba(25, 25, 30, 255);
    /// Grey.
    pub const GREY: Color = Color::rgba(150, 150, 150, 255);
    /// Light blue (intermediate destinations).
    pub const LIGHT_BLUE: Color = Color::rgba(90, 160, 255, 255);
    /// Translucent red (obstacle zones).
    pub const OBSTACLE: Color = Color::rgba(230, 60, 60, 90);
    /// The team colour convention of every sslplan picture (evaluation figures, heatmaps):
    /// our team (the planner's, the rater's) is blue ...
    pub const OURS: Color = BLUE;
    /// ... and the opponents are yellow. Legends say so: [`OURS_LABEL`], [`OPPONENTS_LABEL`].
    pub const OPPONENTS: Color = YELLOW;
    /// Legend label of [`OURS`].
    pub const OURS_LABEL: &str = "ours (blue)";
    /// Legend label of [`OPPONENTS`].
    pub const OPPONENTS_LABEL: &str = "opponents (yellow)";
    /// A destination marker (ring and cross), apart from both team colours.
    pub const DESTINATION: Color = CYAN;
}

/// The green-to-red colour scale: `t = 0` is green (good), `0.5` yellow, `1` red (bad);
/// `t` is clamped to `[0, 1]`, NaN gives red.
pub fn color_scale(t: f64) -> Color {
    let t = if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) };
    let (r, g) = if t < 0.5 {
        (2.0 * t, 1.0)
    } else {
        (1.0, 2.0 * (1.0 - t))
    };
    Color::rgb((255.0 * r) as u8, (217.0 * g) as u8, 25)
}

/// `c` with its alpha replaced by `alpha` in `[0, 1]`.
pub fn with_alpha(c: Color, alpha: f32) -> Color {
    let a = if alpha.is_nan() {
        1.0
    } else {
        alpha.clamp(0.0, 1.0)
    };
    Color {
        a: (255.0 * a).round() as u8,
        ..c
    }
}

/// Glyph size of the bitmap font at scale 1 (px).
pub const GLYPH_PX: u32 = 8;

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

/// A picture of a rectangle of the field plane, plus an optional band of `band_px` pixels
/// below it for a title, legend and colour bar.
pub struct Canvas {
    pixmap: Pixmap,
    view: Rect,
    px_per_m: f64,
    view_h_px: u32,
    band_px: u32,
    legend_cursor_y: u32,
    /// Limits world drawing to the view (not the band).
    clip: Mask,
}

impl std::fmt::Debug for Canvas {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Canvas")
            .field("view", &self.view)
            .field("px_per_m", &self.px_per_m)
            .field("width", &self.pixmap.width())
            .field("height", &self.pixmap.height())
            .finish()
    }
}

const MAX_PX: f64 = 16384.0;

impl Canvas {
    /// A canvas showing `view` (m) at `px_per_m` pixels per metre, with a band of `band_px`
    /// pixels below it. The whole picture starts dark grey.
    pub fn new(view: Rect, px_per_m: f64, band_px: u32) -> Result<Canvas, DrawError> {
        let size = view.size();
        let valid = view.min.is_finite()
            && view.max.is_finite()
            && px_per_m.is_finite()
            && px_per_m > 0.0
            && size.x > 0.0
            && size.y > 0.0;
        if !valid {
            return Err(DrawError::InvalidCanvas(format!(
                "view {:?} at {px_per_m} px/m",
                view
            )));
        }
        let w = (size.x * px_per_m).ceil();
        let h = (size.y * px_per_m).ceil();
        if w > MAX_PX || h + band_px as f64 > MAX_PX {
            return Err(DrawError::InvalidCanvas(format!(
                "{w} x {} px is too large",
                h + band_px as f64
            )));
        }
        let (w, h) = (w.max(1.0) as u32, h.max(1.0) as u32);
        let mut pixmap = Pixmap::new(w, h + band_px)
            .ok_or_else(|| DrawError::InvalidCanvas(format!("{w} x {h} px")))?;
        pixmap.fill(colors::DARK.sk());
        let mut data = vec![0u8; (w * (h + band_px)) as usize];
        data[..(w * h) as usize].fill(255);
        let clip = tiny_skia::IntSize::from_wh(w, h + band_px)
            .and_then(|size| Mask::from_vec(data, size))
            .ok_or_else(|| DrawError::InvalidCanvas(format!("{w} x {h} px mask")))?;
        Ok(Canvas {
            pixmap,
            view,
            px_per_m,
            view_h_px: h,
            band_px,
            legend_cursor_y: h + 6,
            clip,
        })
    }

    /// A canvas showing the whole field including the run-off area.
    pub fn for_field(field: &Field, px_per_m: f64, band_px: u32) -> Result<Canvas, DrawError> {
        Self::new(field.boundary(), px_per_m, band_px)
    }

    /// Picture width (px).
    pub fn width(&self) -> u32 {
        self.pixmap.width()
    }

    /// Picture height including the band (px).
    pub fn height(&self) -> u32 {
        self.pixmap.height()
    }

    /// Pixels per metre.
    pub fn px_per_m(&self) -> f64 {
        self.px_per_m
    }

    /// The field rectangle shown (m).
    pub fn view(&self) -> Rect {
        self.view
    }

    /// Pixel coordinates (x right, y down) of a field point (m).
    pub fn to_px(&self, p: DVec2) -> (f32, f32) {
        let x = (p.x - self.view.min.x) * self.px_per_m;
        let y = (self.view.max.y - p.y) * self.px_per_m;
        (x as f32, y as f32)
    }

    /// The raw pixels (premultiplied RGBA), for tests and further processing.
    pub fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }

    fn paint(color: Color) -> Paint<'static> {
        let mut p = Paint::default();
        p.set_color(color.sk());
        p.anti_alias = true;
        p
    }

    fn stroke(width_px: f32) -> Stroke {
        Stroke {
            width: width_px.max(0.1),
            line_cap: LineCap::Round,
            line_join: LineJoin::Round,
            ..Stroke::default()
        }
    }

    /// Fills the whole view area (not the band) with one colour. World drawing (everything
    /// but the title, band text, legend and colour bar) is clipped to the view.
    pub fn fill_view(&mut self, color: Color) {
        if let Some(r) =
            tiny_skia::Rect::from_xywh(0.0, 0.0, self.width() as f32, self.view_h_px as f32)
        {
            self.pixmap.fill_rect(
                r,
                &Self::paint(color),
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// Fills a field rectangle (m).
    pub fn fill_rect(&mut self, r: Rect, color: Color) {
        let (x0, y0) = self.to_px(DVec2::new(r.min.x, r.max.y));
        let (x1, y1) = self.to_px(DVec2::new(r.max.x, r.min.y));
        if let Some(rr) = tiny_skia::Rect::from_ltrb(x0, y0, x1, y1) {
            self.pixmap.fill_rect(
                rr,
                &Self::paint(color),
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// Outlines a field rectangle (m) with a line of `width_px` pixels.
    pub fn stroke_rect(&mut self, r: Rect, color: Color, width_px: f32) {
        let c = [
            r.min,
            DVec2::new(r.max.x, r.min.y),
            r.max,
            DVec2::new(r.min.x, r.max.y),
            r.min,
        ];
        self.polyline(&c, color, width_px);
    }

    /// A polyline through field points (m), `width_px` pixels wide. Non-finite points are
    /// skipped.
    pub fn polyline(&mut self, points: &[DVec2], color: Color, width_px: f32) {
        let mut pb = PathBuilder::new();
        let mut started = false;
        for p in points.iter().filter(|p| p.is_finite()) {
            let (x, y) = self.to_px(*p);
            if started {
                pb.line_to(x, y);
            } else {
                pb.move_to(x, y);
                started = true;
            }
        }
        if points.iter().filter(|p| p.is_finite()).count() == 1 {
            // A single point: draw a dot so it is visible.
            let (x, y) = self.to_px(points[0]);
            pb.line_to(x + 0.01, y);
        }
        if let Some(path) = pb.finish() {
            self.pixmap.stroke_path(
                &path,
                &Self::paint(color),
                &Self::stroke(width_px),
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// A dashed polyline (dash and gap in pixels).
    pub fn dashed_polyline(&mut self, points: &[DVec2], color: Color, width_px: f32, dash: f32) {
        let mut pb = PathBuilder::new();
        let mut started = false;
        for p in points.iter().filter(|p| p.is_finite()) {
            let (x, y) = self.to_px(*p);
            if started {
                pb.line_to(x, y);
            } else {
                pb.move_to(x, y);
                started = true;
            }
        }
        if let Some(path) = pb.finish() {
            let mut s = Self::stroke(width_px);
            s.line_cap = LineCap::Butt;
            s.dash = tiny_skia::StrokeDash::new(vec![dash.max(1.0), dash.max(1.0)], 0.0);
            self.pixmap.stroke_path(
                &path,
                &Self::paint(color),
                &s,
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// A straight line between two field points (m).
    pub fn line(&mut self, a: DVec2, b: DVec2, color: Color, width_px: f32) {
        self.polyline(&[a, b], color, width_px);
    }

    fn circle_path(&self, c: DVec2, radius_px: f32) -> Option<tiny_skia::Path> {
        if !(c.is_finite() && radius_px.is_finite() && radius_px > 0.0) {
            return None;
        }
        let (x, y) = self.to_px(c);
        PathBuilder::from_circle(x, y, radius_px)
    }

    /// A filled disc of `radius_m` metres (to scale).
    pub fn disc(&mut self, c: DVec2, radius_m: f64, color: Color) {
        self.dot(c, (radius_m * self.px_per_m) as f32, color);
    }

    /// A ring of `radius_m` metres (to scale), `width_px` pixels wide.
    pub fn ring(&mut self, c: DVec2, radius_m: f64, color: Color, width_px: f32) {
        if let Some(path) = self.circle_path(c, (radius_m * self.px_per_m) as f32) {
            self.pixmap.stroke_path(
                &path,
                &Self::paint(color),
                &Self::stroke(width_px),
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// A dot of fixed pixel radius (a marker that stays visible at any scale).
    pub fn dot(&mut self, c: DVec2, radius_px: f32, color: Color) {
        if let Some(path) = self.circle_path(c, radius_px) {
            self.pixmap.fill_path(
                &path,
                &Self::paint(color),
                FillRule::Winding,
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// A cross marker of `size_px` half-size.
    pub fn cross(&mut self, c: DVec2, size_px: f32, color: Color, width_px: f32) {
        if !c.is_finite() {
            return;
        }
        let d = size_px as f64 / self.px_per_m;
        self.line(
            c + DVec2::new(-d, -d),
            c + DVec2::new(d, d),
            color,
            width_px,
        );
        self.line(
            c + DVec2::new(-d, d),
            c + DVec2::new(d, -d),
            color,
            width_px,
        );
    }

    /// The field: carpet, field lines, center circle, defense areas and goals.
    pub fn field(&mut self, field: &Field) {
        self.fill_rect(field.boundary(), colors::CARPET);
        let lw = (0.01 * self.px_per_m).max(1.5) as f32;
        let play = field.playing_area();
        self.stroke_rect(play, colors::LINE, lw);
        self.line(
            DVec2::new(0.0, play.min.y),
            DVec2::new(0.0, play.max.y),
            colors::LINE,
            lw,
        );
        self.line(
            DVec2::new(play.min.x, 0.0),
            DVec2::new(play.max.x, 0.0),
            colors::LINE,
            lw,
        );
        self.ring(DVec2::ZERO, field.center_circle_radius, colors::LINE, lw);
        for da in [field.own_defense_area(), field.opponent_defense_area()] {
            // Only the part inside the field lines is marked.
            let r = Rect::from_corners(
                DVec2::new(da.min.x.max(play.min.x), da.min.y),
                DVec2::new(da.max.x.min(play.max.x), da.max.y),
            );
            self.stroke_rect(r, colors::LINE, lw);
        }
        for sign in [-1.0, 1.0] {
            let x = sign * field.length / 2.0;
            let xb = x + sign * field.goal_depth;
            let g = field.goal_width / 2.0;
            let pts = [
                DVec2::new(x, -g),
                DVec2::new(xb, -g),
                DVec2::new(xb, g),
                DVec2::new(x, g),
            ];
            self.polyline(&pts, colors::BLACK, (lw * 2.0).max(3.0));
        }
    }

    /// A defense area (or any forbidden rectangle) shaded as an obstacle zone.
    pub fn zone(&mut self, r: Rect) {
        self.fill_rect(r, colors::OBSTACLE);
    }

    /// A robot to scale (radius [`ROBOT_RADIUS`]) in a team colour, with its id if given.
    pub fn robot(&mut self, pos: DVec2, id: Option<u32>, team: Color) {
        self.disc(pos, ROBOT_RADIUS, team);
        self.ring(pos, ROBOT_RADIUS, colors::BLACK, 1.0);
        if let Some(id) = id {
            let s = id.to_string();
            let scale = if self.px_per_m * ROBOT_RADIUS >= 12.0 {
                2
            } else {
                1
            };
            let (x, y) = self.to_px(pos);
            let w = (s.len() as u32 * GLYPH_PX * scale) as f32;
            let h = (GLYPH_PX * scale) as f32;
            let dark = team.r as u32 + team.g as u32 > 300;
            let color = if dark { colors::BLACK } else { colors::WHITE };
            self.glyphs(x - w / 2.0, y - h / 2.0, &s, color, scale, true);
        }
    }

    /// The ball to scale (radius [`BALL_RADIUS`], drawn at least 3 px wide).
    pub fn ball(&mut self, pos: DVec2) {
        let r = (BALL_RADIUS * self.px_per_m).max(3.0) as f32;
        self.dot(pos, r, colors::BALL);
        if let Some(path) = self.circle_path(pos, r) {
            self.pixmap.stroke_path(
                &path,
                &Self::paint(colors::BLACK),
                &Self::stroke(1.0),
                Transform::identity(),
                Some(&self.clip),
            );
        }
    }

    /// Bitmap text with its top-left corner at pixel `(x, y)`, glyphs scaled by `scale`
    /// (1 = 8 px). Characters outside basic ASCII are drawn as `?`.
    pub fn text_px(&mut self, x: f32, y: f32, text: &str, color: Color, scale: u32) {
        self.glyphs(x, y, text, color, scale, false);
    }

    fn glyphs(&mut self, x: f32, y: f32, text: &str, color: Color, scale: u32, clipped: bool) {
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
                        self.pixmap.stroke_path(
                            &p,
                            &Self::paint(colors::BLACK),
                            &Self::stroke(1.0),
                            Transform::identity(),
                            None,
                        );
                    }
                }
            }
            Symbol::Ring(c) => {
                if let Some(p) = p {
                    self.pixmap.stroke_path(
                        &p,
                        &Self::paint(c),
                        &Self::stroke(2.0),
                        Transform::identity(),
                        None,
                    );
                }
            }
            Symbol::Line(c) => {
                let mut pb = PathBuilder::new();
                pb.move_to(x, y + 6.0);
                pb.line_to(x + 16.0, y + 6.0);
                if let Some(p) = pb.finish() {
                    self.pixmap.stroke_path(
                        &p,
                        &Self::paint(c),
                        &Self::stroke(3.0),
                        Transform::identity(),
                        None,
                    );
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
                    self.pixmap.stroke_path(
                        &p,
                        &Self::paint(c),
                        &Self::stroke(2.0),
                        Transform::identity(),
                        None,
                    );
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

    /// A heatmap over `area` (m): `nx` by `ny` cells, each filled with
    /// `color_scale(value(center))`; `value` should return values in `[0, 1]` (0 green).
    pub fn heatmap(
        &mut self,
        area: Rect,
        nx: u32,
        ny: u32,
        alpha: f32,
        mut value: impl FnMut(DVec2) -> f64,
    ) {
        let (nx, ny) = (nx.max(1), ny.max(1));
        let cell = area.size() / DVec2::new(nx as f64, ny as f64);
        for j in 0..ny {
            for i in 0..nx {
                let min = area.min + cell * DVec2::new(i as f64, j as f64);
                let r = Rect {
                    min,
                    max: min + cell,
                };
                let c = with_alpha(color_scale(value(r.center())), alpha);
                self.fill_rect(r, c);
            }
        }
    }

    /// The picture as PNG bytes.
    pub fn encode_png(&self) -> Result<Vec<u8>, DrawError> {
        self.pixmap
            .encode_png()
            .map_err(|e| DrawError::Encode(e.to_string()))
    }

    /// Writes the picture as a PNG file.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), DrawError> {
        let path = path.as_ref();
        let bytes = self.encode_png()?;
        std::fs::write(path, bytes).map_err(|source| DrawError::Io {
            path: path.display().to_string(),
            source,
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn rgba(c: &Canvas, x: u32, y: u32) -> (u8, u8, u8) {
        let p = c.pixmap().pixel(x, y).unwrap().demultiply();
        (p.red(), p.green(), p.blue())
    }

    #[test]
    fn transform_maps_view_corners_to_pixel_corners() {
        let view = Rect::from_corners(DVec2::new(-6.0, -4.5), DVec2::new(0.0, 4.5));
        let c = Canvas::new(view, 50.0, 0).unwrap();
        assert_eq!((c.width(), c.height()), (300, 450));
        assert_eq!(c.to_px(DVec2::new(-6.0, 4.5)), (0.0, 0.0));
        assert_eq!(c.to_px(DVec2::new(0.0, -4.5)), (300.0, 450.0));
        // y up in the field is y down in the picture
        let (_, y_hi) = c.to_px(DVec2::new(-3.0, 1.0));
        let (_, y_lo) = c.to_px(DVec2::new(-3.0, -1.0));
        assert!(y_hi < y_lo);
    }

    #[test]
    fn the_title_covers_nothing_in_the_view() {
        // A robot in the top-left corner, where a title box used to sit.
        let view = Rect::from_corners(DVec2::new(0.0, 0.0), DVec2::new(4.0, 2.0));
        let mut c = Canvas::new(view, 100.0, 60).unwrap();
        let p = DVec2::new(0.3, 1.9);
        c.robot(p, None, colors::OURS);
        let before: Vec<u8> = c.pixmap().data()[..(c.width() * 200 * 4) as usize].to_vec();
        c.title("Fig. 9: a long title that would have covered the robot");
        let after = &c.pixmap().data()[..(c.width() * 200 * 4) as usize];
        assert!(before == after, "the title changed pixels of the view");
        // ... and it is drawn: the band below the view has white text pixels.
        let band_white = (200..c.height())
            .flat_map(|y| (0..c.width()).map(move |x| (x, y)))
            .any(|(x, y)| rgba(&c, x, y) == (255, 255, 255));
        assert!(band_white, "no title text in the band");
    }

    #[test]
    fn robot_is_drawn_to_scale_at_its_place() {
        let view = Rect::from_corners(DVec2::new(0.0, 0.0), DVec2::new(1.0, 1.0));
        let mut c = Canvas::new(view, 200.0, 0).unwrap();
        c.robot(DVec2::new(0.5, 0.5), None, colors::BLUE);
        // center (100,100); radius 0.09 m = 18 px: inside at 12 px, outside at 24 px
        assert_eq!(rgba(&c, 112, 100), (40, 90, 230));
        assert_ne!(rgba(&c, 124, 100), (40, 90, 230));
        assert_ne!(rgba(&c, 100, 76), (40, 90, 230));
    }

    #[test]
    fn color_scale_runs_green_yellow_red() {
        let g = color_scale(0.0);
        let y = color_scale(0.5);
        let r = color_scale(1.0);
        assert!(g.g > 200 && g.r == 0);
        assert!(y.g > 200 && y.r == 255);
        assert!(r.r == 255 && r.g == 0);
        assert_eq!(color_scale(-3.0), g);
        assert_eq!(color_scale(f64::NAN), r);
    }

    #[test]
    fn text_sets_pixels_of_the_glyph() {
        let view = Rect::from_corners(DVec2::ZERO, DVec2::new(1.0, 1.0));
        let mut c = Canvas::new(view, 40.0, 0).unwrap();
        c.fill_view(colors::BLACK);
        c.text_px(0.0, 0.0, "I", colors::WHITE, 1);
        let lit = (0..8)
            .flat_map(|y| (0..8).map(move |x| (x, y)))
            .filter(|&(x, y)| rgba(&c, x, y) == (255, 255, 255))
            .count();
        let expected: u32 = font8x8::BASIC_FONTS
            .get('I')
            .unwrap()
            .iter()
            .map(|b| b.count_ones())
            .sum();
        assert_eq!(lit as u32, expected);
        assert!(expected > 0);
    }

    #[test]
    fn wrap_keeps_words_and_width() {
        let text = "the quick brown fox jumps over the lazy dog abcdefghijklmnop";
        let lines = wrap(text, 10);
        assert!(lines.iter().all(|l| l.chars().count() <= 10), "{lines:?}");
        // No characters lost: joining gives back the text without spaces.
        let joined: String = lines.concat().split(' ').collect();
        let orig: String = text.split(' ').collect();
        assert_eq!(joined, orig);
        assert_eq!(lines[0], "the quick");
        assert_eq!(wrap("", 5), Vec::<String>::new());
    }

    #[test]
    fn bad_views_are_errors_not_panics() {
        let bad = Rect::from_corners(DVec2::ZERO, DVec2::new(f64::NAN, 1.0));
        assert!(Canvas::new(bad, 10.0, 0).is_err());
        let flat = Rect::from_corners(DVec2::ZERO, DVec2::new(1.0, 0.0));
        assert!(Canvas::new(flat, 10.0, 0).is_err());
        let ok = Rect::from_corners(DVec2::ZERO, DVec2::new(1.0, 1.0));
        assert!(Canvas::new(ok, 0.0, 0).is_err());
        assert!(Canvas::new(ok, 1e9, 0).is_err());
        let mut c = Canvas::new(ok, 10.0, 0).unwrap();
        c.polyline(&[DVec2::NAN, DVec2::ZERO], colors::RED, 1.0);
        c.robot(DVec2::NAN, Some(1), colors::RED);
    }

    #[test]
    fn field_picture_encodes_as_png() {
        let f = Field::DIVISION_A;
        let mut c = Canvas::for_field(&f, 30.0, 60).unwrap();
        c.field(&f);
        let mut l = Legend::new();
        l.add(Symbol::Robot(colors::YELLOW), "own")
            .add(Symbol::Robot(colors::BLUE), "opponent");
        c.legend(&l);
        c.color_bar("0", "1", "penalty");
        let png = c.encode_png().unwrap();
        assert!(png.len() > 1000);
        // The half-way line is light, the carpet beside it green.
        let (x, y) = c.to_px(DVec2::new(0.0, 1.0));
        let on_line = rgba(&c, x as u32, y as u32);
        assert!(on_line.0 > 150 && on_line.2 > 150, "{on_line:?}");
        let (x, y) = c.to_px(DVec2::new(1.0, 1.0));
        assert_eq!(rgba(&c, x as u32, y as u32), (30, 110, 50));
    }
}
