//! Colours: [`Color`], the palette [`colors`] and the green-to-red [`color_scale`].

use tiny_skia::Color as SkColor;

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

    pub(crate) fn sk(self) -> SkColor {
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
