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

mod canvas;
mod color;
mod legend;
mod scene;
#[cfg(test)]
mod tests;
mod text;

pub use canvas::Canvas;
pub use color::{color_scale, colors, with_alpha, Color};
pub use legend::{Legend, Symbol};
pub use text::{wrap, GLYPH_PX};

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
