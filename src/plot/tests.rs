use super::render::*;
use super::text::*;
use super::validate::*;
use plotters::style::RGBColor;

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

use super::stroke::Coverage;
use super::{Curve, CurveKind, PALETTE, Panel, PanelSpec, panels_by_magnitude, peaks_differ};

fn field(label: &str, name: &str, y: Vec<f64>) -> Panel {
    Panel {
        y_label: label.into(),
        series: vec![(name.into(), y)],
        references: Vec::new(),
    }
}

/// `simulate --plot` of the rolled two-link arm: w peaks at 0.16 m and v at 3.5e-5 m; in one panel v
/// would be a flat line on the zero axis, so each gets its own. Peaks within 10× share one panel, and
/// a field that is zero throughout (a planar run's v) never forces a split.
#[test]
fn fields_of_different_magnitude_get_panels_of_their_own() {
    assert!(peaks_differ(&[0.16, 3.5e-5], 10.0));
    assert!(!peaks_differ(&[0.16, 0.02], 10.0));
    assert!(!peaks_differ(&[0.16, 0.0], 10.0));
    assert!(!peaks_differ(&[0.0, 0.0], 10.0));
    assert!(peaks_differ(&[-0.16, 1e-3, 0.1], 10.0));
    let w = field("w (m)", "w", vec![0.0, 0.16, -0.1]);
    let split = panels_by_magnitude(
        vec![w.clone(), field("v (m)", "v", vec![0.0, -3.5e-5, 1e-5])],
        "tip deflection (m)",
        10.0,
    );
    assert_eq!(split.len(), 2);
    assert_eq!(split[1].y_label, "v (m)");
    let merged = panels_by_magnitude(
        vec![w, field("v (m)", "v", vec![0.0, -0.05, 0.02])],
        "tip deflection (m)",
        10.0,
    );
    assert_eq!(merged.len(), 1);
    assert_eq!(merged[0].y_label, "tip deflection (m)");
    let names: Vec<&str> = merged[0].series.iter().map(|s| s.0.as_str()).collect();
    assert_eq!(names, ["w", "v"]);
}

/// A scatter's legend entry is a dot, a curve's a line in its colour, a reference's a dashed line,
/// listed after the curves.
#[test]
fn legend_swatches_follow_the_curve_kind() {
    let x = [0.0, 1.0];
    let panel = PanelSpec {
        y_label: "y",
        curves: vec![
            Curve {
                name: "samples",
                x: &x,
                y: &x,
                kind: CurveKind::Markers,
            },
            Curve {
                name: "model",
                x: &x,
                y: &x,
                kind: CurveKind::Line,
            },
        ],
        references: vec![("set point", 0.5)],
        y_range: 0.0..1.0,
    };
    assert_eq!(
        legend_entries(&panel),
        vec![
            ("samples", Swatch::Dot(PALETTE[0])),
            ("model", Swatch::Line(PALETTE[1])),
            ("set point", Swatch::Dashed),
        ]
    );
}

#[test]
fn reference_dashes_span_the_axis() {
    let d = dashes(&(0.0..3.0), 300);
    // 9 px on, 6 px off at 100 px per unit: dashes of 0.09 every 0.15.
    assert_eq!(d.len(), 20);
    assert_eq!(d[0].0, 0.0);
    assert!((d[0].1 - 0.09).abs() < 1e-12);
    assert!((d[1].0 - 0.15).abs() < 1e-12);
    assert!(d.iter().all(|&(a, b)| a < b && b <= 3.0));
    assert_eq!(dashes(&(1.0..1.0), 300), vec![(1.0, 1.0)]);
}

/// A stroke that folds back on itself (a steep spike up and down again) is solid where its two legs
/// overlap: the coverage is the largest over the segments, not a parity that cancels. An edge pixel
/// half inside the stroke gets coverage 1/2.
#[test]
fn a_folded_stroke_is_solid_and_its_edges_are_partial() {
    let mut c = Coverage::new((20, 40));
    c.add_segment((10.0, 35.0), (10.5, 2.0), 1.0);
    c.add_segment((10.5, 2.0), (11.0, 35.0), 1.0);
    let mut px = std::collections::HashMap::new();
    c.drain(|x, y, v| {
        px.insert((x, y), v);
        Ok::<(), ()>(())
    })
    .unwrap();
    for y in 5..30 {
        assert_eq!(px.get(&(10, y)), Some(&1.0), "row {y}");
    }
    // A horizontal stroke of width 2 centred on row 20: rows 19..=21 at 1/2, 1, 1/2.
    let mut c = Coverage::new((20, 40));
    c.add_segment((2.0, 20.0), (18.0, 20.0), 1.0);
    let mut rows = std::collections::BTreeMap::new();
    c.drain(|x, y, v| {
        if x == 10 {
            rows.insert(y, v);
        }
        Ok::<(), ()>(())
    })
    .unwrap();
    assert_eq!(
        rows.into_iter().collect::<Vec<_>>(),
        [(19, 0.5), (20, 1.0), (21, 0.5)]
    );
    // Drained: a second shape starts from zero coverage.
    let mut none = true;
    c.drain(|_, _, _| {
        none = false;
        Ok::<(), ()>(())
    })
    .unwrap();
    assert!(none);
}

/// A diagonal line in a rendered PNG has anti-aliased pixels: blends of the curve's colour with the
/// white background (plotters' own bitmap lines have only the full colour).
#[test]
fn rendered_lines_are_anti_aliased() {
    let dir = std::env::temp_dir().join(format!("flexrobot-plot-aa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("line.png");
    let x: Vec<f64> = (0..=10).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|v| 0.7 * v).collect();
    super::plot_xy(&path, "line", "x", "y", &[("line".into(), x, y)]).unwrap();
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let RGBColor(r, g, b) = PALETTE[0];
    let (full, blends) = buf.chunks_exact(3).fold((0, 0), |(full, blends), p| {
        // The pixel as white·(1 − a) + colour·a: the same a from every channel.
        let a = |c: u8, p: u8| (255.0 - f64::from(p)) / (255.0 - f64::from(c));
        let (ar, ag, ab) = (a(r, p[0]), a(g, p[1]), a(b, p[2]));
        let same = (ar - ag).abs() < 0.06 && (ar - ab).abs() < 0.06;
        if p == [r, g, b] {
            (full + 1, blends)
        } else if same && (0.15..0.85).contains(&ar) {
            (full, blends + 1)
        } else {
            (full, blends)
        }
    });
    assert!(full > 500, "{full} pixels of the line's colour");
    assert!(blends > 500, "{blends} anti-aliased pixels");
}
