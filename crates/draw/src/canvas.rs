//! The [`Canvas`]: a rectangle of the field plane in pixels, its field-to-pixel transform,
//! the drawing primitives (rectangles, lines, discs, rings, dots, crosses, heatmaps) and PNG
//! output.

use crate::{color_scale, colors, with_alpha, Color, DrawError};
use glam::DVec2;
use sslplan_world::{Field, Rect};
use std::path::Path;
use tiny_skia::{FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// A picture of a rectangle of the field plane, plus an optional band of `band_px` pixels
/// below it for a title, legend and colour bar.
pub struct Canvas {
    pub(crate) pixmap: Pixmap,
    pub(crate) view: Rect,
    pub(crate) px_per_m: f64,
    pub(crate) view_h_px: u32,
    pub(crate) band_px: u32,
    pub(crate) legend_cursor_y: u32,
    /// Limits world drawing to the view (not the band).
    pub(crate) clip: Mask,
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

    pub(crate) fn paint(color: Color) -> Paint<'static> {
        let mut p = Paint::default();
        p.set_color(color.sk());
        p.anti_alias = true;
        p
    }

    pub(crate) fn stroke(width_px: f32) -> Stroke {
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
        let mut pb = self.path_through(points);
        if points.iter().filter(|p| p.is_finite()).count() == 1 {
            // A single point: draw a dot so it is visible.
            let (x, y) = self.to_px(points[0]);
            pb.line_to(x + 0.01, y);
        }
        if let Some(path) = pb.finish() {
            self.stroke_clipped(&path, color, &Self::stroke(width_px));
        }
    }

    /// A dashed polyline (dash and gap in pixels).
    pub fn dashed_polyline(&mut self, points: &[DVec2], color: Color, width_px: f32, dash: f32) {
        if let Some(path) = self.path_through(points).finish() {
            let mut s = Self::stroke(width_px);
            s.line_cap = LineCap::Butt;
            s.dash = tiny_skia::StrokeDash::new(vec![dash.max(1.0), dash.max(1.0)], 0.0);
            self.stroke_clipped(&path, color, &s);
        }
    }

    /// Strokes a pixel path with `stroke`, clipped to the view.
    fn stroke_clipped(&mut self, path: &tiny_skia::Path, color: Color, stroke: &Stroke) {
        self.pixmap.stroke_path(
            path,
            &Self::paint(color),
            stroke,
            Transform::identity(),
            Some(&self.clip),
        );
    }

    /// A path through the finite ones of `points` (m), in pixels.
    fn path_through(&self, points: &[DVec2]) -> PathBuilder {
        let mut pb = PathBuilder::new();
        for (i, p) in points.iter().filter(|p| p.is_finite()).enumerate() {
            let (x, y) = self.to_px(*p);
            if i == 0 {
                pb.move_to(x, y);
            } else {
                pb.line_to(x, y);
            }
        }
        pb
    }

    /// Strokes a pixel path unclipped (the band below the view), `width_px` wide.
    pub(crate) fn stroke_px(&mut self, path: &tiny_skia::Path, color: Color, width_px: f32) {
        self.pixmap.stroke_path(
            path,
            &Self::paint(color),
            &Self::stroke(width_px),
            Transform::identity(),
            None,
        );
    }

    /// A straight line between two field points (m).
    pub fn line(&mut self, a: DVec2, b: DVec2, color: Color, width_px: f32) {
        self.polyline(&[a, b], color, width_px);
    }

    pub(crate) fn circle_path(&self, c: DVec2, radius_px: f32) -> Option<tiny_skia::Path> {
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
            self.stroke_clipped(&path, color, &Self::stroke(width_px));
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
