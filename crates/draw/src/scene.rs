//! What a field picture shows: the field markings, zones, robots and the ball, to scale.

use crate::{colors, Canvas, Color, GLYPH_PX};
use glam::DVec2;
use sslplan_world::{Field, Rect, BALL_RADIUS, ROBOT_RADIUS};
use tiny_skia::Transform;

impl Canvas {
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
}
