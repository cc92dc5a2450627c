//! Tests of the drawing crate.

use crate::*;
use font8x8::UnicodeFonts;
use glam::DVec2;
use sslplan_world::{Field, Rect};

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
