//! Tests of `flexrobot::plot`: PNG and SVG output, typed errors, and all-or-nothing writing.

use flexrobot::plot::{
    Panel, PlotError, SINGLE_SIZE, panels_size, plot_panels, plot_time_series, plot_xy,
};
use std::fs;
use std::path::{Path, PathBuf};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("plot-tests")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names of the entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn time(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

fn demo_series(t: &[f64]) -> Vec<(String, Vec<f64>)> {
    vec![
        (
            "tip deflection w(L, t)".to_owned(),
            t.iter()
                .map(|&t| 0.02 * (-0.8 * t).exp() * (9.0 * t).sin())
                .collect(),
        ),
        (
            "rigid-body reference".to_owned(),
            t.iter().map(|&t| 0.015 * (2.0 * t).cos()).collect(),
        ),
    ]
}

/// Decodes a PNG file fully; returns (width, height, RGB(A) pixels, channels).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let bytes = fs::read(path).unwrap();
    assert!(
        bytes.len() > 1000,
        "PNG suspiciously small: {} bytes",
        bytes.len()
    );
    assert_eq!(bytes[..8], PNG_SIGNATURE, "not a PNG signature");
    // IHDR is the first chunk: length 13, type, then big-endian width and height.
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (w, h));
    buf.truncate(info.buffer_size());
    (w, h, buf, info.color_type.samples())
}

fn count_pixels(pixels: &[u8], channels: usize, rgb: [u8; 3]) -> usize {
    pixels
        .chunks_exact(channels)
        .filter(|p| p[..3] == rgb)
        .count()
}

#[test]
fn time_series_png_has_the_expected_size_and_both_curves() {
    let dir = scratch("ts-png");
    let path = dir.join("tip.png");
    let t = time(501, 0.01);
    plot_time_series(
        &path,
        "Tip deflection",
        &demo_series(&t),
        &t,
        "tip deflection (m)",
    )
    .unwrap();
    let (w, h, pixels, channels) = decode_png(&path);
    assert_eq!((w, h), SINGLE_SIZE);
    // The first two palette colours (Tableau blue and orange) are drawn, and so is black text.
    assert!(count_pixels(&pixels, channels, [31, 119, 180]) > 500);
    assert!(count_pixels(&pixels, channels, [255, 127, 14]) > 500);
    assert!(count_pixels(&pixels, channels, [0, 0, 0]) > 500);
    assert_eq!(entries(&dir), ["tip.png"], "no temporary file left");
}

#[test]
fn time_series_svg_contains_title_labels_and_legend() {
    let dir = scratch("ts-svg");
    let path = dir.join("tip.svg");
    let t = time(201, 0.01);
    plot_time_series(
        &path,
        "Tip deflection & joint angle",
        &demo_series(&t),
        &t,
        "tip deflection (m)",
    )
    .unwrap();
    let svg = fs::read_to_string(&path).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        &svg[..60]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(
        svg.contains("Tip deflection &amp; joint angle"),
        "title, escaped"
    );
    assert!(svg.contains("tip deflection w(L, t)"), "legend entry 1");
    assert!(svg.contains("rigid-body reference"), "legend entry 2");
    assert!(svg.contains("time (s)"), "x axis label");
    assert!(svg.contains("tip deflection (m)"), "y axis label");
    assert!(svg.contains("<polyline"), "curves are drawn");
    assert_eq!(entries(&dir), ["tip.svg"]);
}

#[test]
fn extension_is_case_insensitive() {
    let dir = scratch("ext-case");
    let t = time(11, 0.1);
    plot_time_series(&dir.join("a.PNG"), "A", &demo_series(&t), &t, "y (m)").unwrap();
    plot_time_series(&dir.join("b.Svg"), "B", &demo_series(&t), &t, "y (m)").unwrap();
    assert_eq!(entries(&dir), ["a.PNG", "b.Svg"]);
    assert_eq!(fs::read(dir.join("a.PNG")).unwrap()[..8], PNG_SIGNATURE);
}

fn demo_panels(t: &[f64]) -> Vec<Panel> {
    let s = demo_series(t);
    vec![
        Panel {
            y_label: "joint angle (rad)".to_owned(),
            series: vec![(
                "θ(t)".to_owned(),
                t.iter().map(|&t| 0.5 * (1.0 - (-t).exp())).collect(),
            )],
            references: Vec::new(),
        },
        Panel {
            y_label: "tip deflection (m)".to_owned(),
            series: s,
            references: Vec::new(),
        },
        Panel {
            y_label: "torque (N m)".to_owned(),
            series: vec![(
                "τ(t)".to_owned(),
                t.iter().map(|&t| 3.0 * (-2.0 * t).exp()).collect(),
            )],
            references: Vec::new(),
        },
    ]
}

#[test]
fn panels_png_and_svg() {
    let dir = scratch("panels");
    let t = time(401, 0.01);
    let panels = demo_panels(&t);
    let png = dir.join("fig4.png");
    plot_panels(&png, "Fig. 4: response", &t, &panels).unwrap();
    let (w, h, pixels, channels) = decode_png(&png);
    assert_eq!((w, h), panels_size(3));
    assert!(h > SINGLE_SIZE.1, "three panels are taller than one");
    assert!(count_pixels(&pixels, channels, [31, 119, 180]) > 500);

    let svg_path = dir.join("fig4.svg");
    plot_panels(&svg_path, "Fig. 4: response", &t, &panels).unwrap();
    let svg = fs::read_to_string(&svg_path).unwrap();
    for text in [
        "Fig. 4: response",
        "joint angle (rad)",
        "tip deflection (m)",
        "torque (N m)",
        "θ(t)",
        "τ(t)",
        "rigid-body reference",
    ] {
        assert!(svg.contains(text), "{text:?} missing from the SVG");
    }
    // The time axis is labelled once, under the bottom panel.
    assert_eq!(svg.matches("time (s)").count(), 1);
    assert_eq!(entries(&dir), ["fig4.png", "fig4.svg"]);
}

#[test]
fn xy_png_and_svg() {
    let dir = scratch("xy");
    let speed: Vec<f64> = (0..=50).map(|i| i as f64).collect();
    let series: Vec<(String, Vec<f64>, Vec<f64>)> = (1..=3)
        .map(|k| {
            let k = k as f64;
            let f: Vec<f64> = speed
                .iter()
                .map(|&s| k * k * 3.5 + 0.002 * k * s * s)
                .collect();
            (format!("mode {k}"), speed.clone(), f)
        })
        .chain(std::iter::once((
            "1× speed".to_owned(),
            vec![0.0, 50.0],
            vec![0.0, 50.0 / (2.0 * std::f64::consts::PI)],
        )))
        .collect();
    let png = dir.join("campbell.png");
    plot_xy(
        &png,
        "Campbell diagram",
        "hub speed (rad/s)",
        "frequency (Hz)",
        &series,
    )
    .unwrap();
    let (w, h, _, _) = decode_png(&png);
    assert_eq!((w, h), SINGLE_SIZE);
    let svg_path = dir.join("campbell.svg");
    plot_xy(
        &svg_path,
        "Campbell diagram",
        "hub speed (rad/s)",
        "frequency (Hz)",
        &series,
    )
    .unwrap();
    let svg = fs::read_to_string(&svg_path).unwrap();
    for text in [
        "Campbell diagram",
        "hub speed (rad/s)",
        "frequency (Hz)",
        "mode 3",
        "1× speed",
    ] {
        assert!(svg.contains(text), "{text:?} missing from the SVG");
    }
}

#[test]
fn constant_and_single_sample_signals_plot() {
    let dir = scratch("degenerate");
    plot_time_series(
        &dir.join("one.png"),
        "One sample",
        &[("x".to_owned(), vec![2.0])],
        &[0.0],
        "x (m)",
    )
    .unwrap();
    let t = time(10, 0.1);
    plot_time_series(
        &dir.join("zero.svg"),
        "Zero",
        &[("x".to_owned(), vec![0.0; 10])],
        &t,
        "x (m)",
    )
    .unwrap();
    assert_eq!(entries(&dir), ["one.png", "zero.svg"]);
}

#[test]
fn extreme_magnitudes_and_many_curves_plot() {
    let dir = scratch("extreme");
    let t = time(101, 1e-3);
    let tiny: Vec<(String, Vec<f64>)> = (0..14)
        .map(|k| {
            let a = 1e-6 * (k + 1) as f64;
            (
                format!("strain {k}"),
                t.iter().map(|&t| a * (200.0 * t).sin()).collect(),
            )
        })
        .collect();
    let huge = vec![(
        "stiffness".to_owned(),
        t.iter().map(|&t| 2e7 + 5e6 * t).collect(),
    )];
    let panels = [
        Panel {
            y_label: "strain (-)".to_owned(),
            series: tiny.clone(),
            references: Vec::new(),
        },
        Panel {
            y_label: "stiffness (N/m)".to_owned(),
            series: huge,
            references: Vec::new(),
        },
    ];
    plot_panels(&dir.join("extreme.png"), "Extremes", &t, &panels).unwrap();
    plot_panels(&dir.join("extreme.svg"), "Extremes", &t, &panels).unwrap();
    plot_time_series(&dir.join("tiny.svg"), "Tiny", &tiny, &t, "strain (-)").unwrap();
    let (w, h, _, _) = decode_png(&dir.join("extreme.png"));
    assert_eq!((w, h), panels_size(2));
    // A panel's legend that cannot list every curve says how many it left out ...
    let svg = fs::read_to_string(dir.join("extreme.svg")).unwrap();
    assert!(svg.contains("strain 8") && !svg.contains("strain 9"));
    assert!(svg.contains("+ 5 more"));
    // ... and a taller one lists them all.
    let svg = fs::read_to_string(dir.join("tiny.svg")).unwrap();
    assert!(svg.contains("strain 13") && !svg.contains("more"));
    assert_eq!(entries(&dir), ["extreme.png", "extreme.svg", "tiny.svg"]);
}

#[test]
fn an_overflowing_axis_span_is_an_error_not_a_hang() {
    let dir = scratch("overflow");
    let series = [("x".to_owned(), vec![-1e308, 1e308])];
    let err = plot_time_series(&dir.join("a.png"), "T", &series, &[0.0, 1.0], "x").unwrap_err();
    assert!(matches!(err, PlotError::Backend { .. }), "{err:?}");
    // Huge values of one sign are fine.
    for (name, values) in [
        ("b.png", vec![1e300, 1.7e308]),
        ("c.png", vec![1e308, 1.79e308]),
        ("d.png", vec![-1.7e308, -1.7e308]),
    ] {
        let series = [("x".to_owned(), values)];
        plot_time_series(&dir.join(name), "T", &series, &[0.0, 1.0], "x").unwrap();
    }
    assert_eq!(entries(&dir), ["b.png", "c.png", "d.png"]);
}

#[test]
fn unsupported_extension_is_a_typed_error_and_writes_nothing() {
    let dir = scratch("bad-ext");
    let t = time(11, 0.1);
    for name in ["plot.jpg", "plot", "plot.png.txt", ".png"] {
        let path = dir.join(name);
        match plot_time_series(&path, "T", &demo_series(&t), &t, "y") {
            Err(PlotError::UnsupportedExtension { path: p }) => assert_eq!(p, path),
            other => panic!("{name}: expected UnsupportedExtension, got {other:?}"),
        }
    }
    let err = plot_xy(&dir.join("c.pdf"), "T", "x", "y", &[]).unwrap_err();
    assert!(
        matches!(err, PlotError::UnsupportedExtension { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("c.pdf"));
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[test]
fn length_mismatch_is_a_typed_error_and_writes_nothing() {
    let dir = scratch("mismatch");
    let t = time(11, 0.1);
    let mut series = demo_series(&t);
    series[1].1.pop();
    let err = plot_time_series(&dir.join("a.png"), "T", &series, &t, "y").unwrap_err();
    match &err {
        PlotError::LengthMismatch {
            series,
            expected,
            got,
        } => {
            assert_eq!(series, "rigid-body reference");
            assert_eq!((*expected, *got), (11, 10));
        }
        other => panic!("expected LengthMismatch, got {other:?}"),
    }
    assert!(err.to_string().contains("rigid-body reference"));

    let mut panels = demo_panels(&t);
    panels[2].series[0].1.push(0.0);
    let err = plot_panels(&dir.join("b.svg"), "T", &t, &panels).unwrap_err();
    assert!(
        matches!(&err, PlotError::LengthMismatch { series, expected: 11, got: 12 } if series == "τ(t)"),
        "{err:?}"
    );

    let xy = [("m".to_owned(), vec![0.0, 1.0, 2.0], vec![1.0, 2.0])];
    let err = plot_xy(&dir.join("c.png"), "T", "x", "y", &xy).unwrap_err();
    assert!(
        matches!(&err, PlotError::LengthMismatch { series, expected: 3, got: 2 } if series == "m"),
        "{err:?}"
    );
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[test]
fn non_finite_values_are_a_typed_error_and_write_nothing() {
    let dir = scratch("nan");
    let t = time(11, 0.1);
    let mut series = demo_series(&t);
    series[0].1[7] = f64::NAN;
    let err = plot_time_series(&dir.join("a.png"), "T", &series, &t, "y").unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFinite { series, index: 7 } if series == "tip deflection w(L, t)"),
        "{err:?}"
    );

    let mut bad_t = t.clone();
    bad_t[3] = f64::INFINITY;
    let err = plot_time_series(&dir.join("b.svg"), "T", &demo_series(&t), &bad_t, "y").unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFinite { series, index: 3 } if series == "time"),
        "{err:?}"
    );

    let mut panels = demo_panels(&t);
    panels[1].series[1].1[0] = f64::NEG_INFINITY;
    let err = plot_panels(&dir.join("c.png"), "T", &t, &panels).unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFinite { series, index: 0 } if series == "rigid-body reference"),
        "{err:?}"
    );

    let xy = [("m".to_owned(), vec![0.0, f64::NAN], vec![1.0, 2.0])];
    let err = plot_xy(&dir.join("d.svg"), "T", "x", "y", &xy).unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFinite { series, index: 1 } if series == "m (x)"),
        "{err:?}"
    );
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[test]
fn empty_inputs_are_typed_errors() {
    let dir = scratch("empty");
    let t = time(11, 0.1);
    let cases = [
        plot_time_series(&dir.join("a.png"), "T", &[], &t, "y"),
        plot_time_series(&dir.join("b.png"), "T", &[("x".into(), vec![])], &[], "y"),
        plot_panels(&dir.join("c.png"), "T", &t, &[]),
        plot_panels(
            &dir.join("d.png"),
            "T",
            &t,
            &[Panel {
                y_label: "y".into(),
                series: vec![],
                references: Vec::new(),
            }],
        ),
        plot_xy(&dir.join("e.png"), "T", "x", "y", &[]),
        plot_xy(
            &dir.join("f.png"),
            "T",
            "x",
            "y",
            &[("m".into(), vec![], vec![])],
        ),
    ];
    for (i, result) in cases.into_iter().enumerate() {
        assert!(
            matches!(result, Err(PlotError::Empty { .. })),
            "case {i}: {result:?}"
        );
    }
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[test]
fn existing_target_is_kept_when_plotting_fails_and_replaced_when_it_succeeds() {
    let dir = scratch("keep");
    let target = dir.join("fig.png");
    fs::write(&target, b"previous figure").unwrap();
    let t = time(11, 0.1);
    let mut series = demo_series(&t);
    series[0].1[2] = f64::NAN;
    assert!(plot_time_series(&target, "T", &series, &t, "y").is_err());
    assert_eq!(fs::read(&target).unwrap(), b"previous figure");
    assert_eq!(entries(&dir), ["fig.png"]);

    plot_time_series(&target, "T", &demo_series(&t), &t, "y (m)").unwrap();
    assert_eq!(fs::read(&target).unwrap()[..8], PNG_SIGNATURE);
    assert_eq!(entries(&dir), ["fig.png"]);
}

#[test]
fn io_failures_are_typed_and_leave_no_temporary_file() {
    let dir = scratch("io");
    let t = time(11, 0.1);
    // The directory does not exist.
    let missing = dir.join("no-such-dir").join("fig.png");
    let err = plot_time_series(&missing, "T", &demo_series(&t), &t, "y").unwrap_err();
    assert!(
        matches!(&err, PlotError::Io { path, .. } if *path == missing),
        "{err:?}"
    );
    // The target is a non-empty directory: the rename fails after the temporary file was written.
    let blocker = dir.join("fig.svg");
    fs::create_dir(&blocker).unwrap();
    fs::write(blocker.join("keep.txt"), b"x").unwrap();
    let err = plot_time_series(&blocker, "T", &demo_series(&t), &t, "y").unwrap_err();
    assert!(
        matches!(&err, PlotError::Io { path, .. } if *path == blocker),
        "{err:?}"
    );
    assert_eq!(entries(&dir), ["fig.svg"], "no temporary file left");
    assert_eq!(entries(&blocker), ["keep.txt"]);
}
