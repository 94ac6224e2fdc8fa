use super::render::*;
use super::text::*;
use super::validate::*;

#[test]
fn tick_steps_are_one_two_five() {
    assert_eq!(tick_step(&(0.0..5.0), 12), 0.5);
    assert_eq!(tick_step(&(0.0..5.0), 5), 2.0);
    assert_eq!(tick_step(&(0.0..50.0), 12), 5.0);
    assert!((tick_step(&(-0.0165..0.0195), 10) - 0.005).abs() < 1e-15);
}

#[test]
fn tick_labels_share_their_decimals() {
    let f = tick_format(&(-0.0165..0.0195), 10);
    assert_eq!(f(0.015), "0.015");
    assert_eq!(f(0.01), "0.010");
    assert_eq!(f(-1e-19), "0.000");
    let f = tick_format(&(0.0..5.0), 12);
    assert_eq!([f(0.0), f(0.5), f(5.0)], ["0.0", "0.5", "5.0"]);
    let f = tick_format(&(0.0..50.0), 12);
    assert_eq!(f(45.0), "45");
    let f = tick_format(&(0.0..3e-4), 6);
    assert_eq!([f(0.0), f(1e-4), f(2.5e-4)], ["0.0", "1.0e-4", "2.5e-4"]);
    let f = tick_format(&(0.0..2e6), 6);
    assert_eq!(f(1.5e6), "1.5e6");
}

#[test]
fn degenerate_ranges_are_widened() {
    assert_eq!(padded_range([0.0, 0.0].into_iter(), true), -1.0..1.0);
    assert_eq!(padded_range([2.0].into_iter(), false), 1.0..3.0);
    assert_eq!(padded_range([0.0, 10.0].into_iter(), true), -0.5..10.5);
    assert_eq!(padded_range(std::iter::empty(), true), 0.0..1.0);
}

#[test]
fn text_layout_uses_the_svg_em_and_kerning() {
    let font = embedded_font().expect("embedded font parses");
    let line = layout_line(font, 24.8, "time (s)");
    // An em of 20 px; Open Sans' line box is about 1.36 em.
    assert!((line.height - 20.0 * 1.362).abs() < 0.1, "{}", line.height);
    assert!(line.width > 50.0 && line.width < 90.0, "{}", line.width);
    assert_eq!(layout_line(font, 24.8, "").width, 0.0);
}
