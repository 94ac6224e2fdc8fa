//! Modal analysis out of the chain linearization: the clamped-free and pinned-free limits of a hub-beam as
//! the hub inertia grows or vanishes, the rotating-beam results (Southwell coefficients, the published flap
//! table, in-plane² = out-of-plane² − Ω²), modal damping recovered by the general (complex) path, and the
//! kinetic-energy attribution to link and plane.

use chain::{
    ChainModel, ModeGroup, ModeMethod, ModeOptions, RobotDescription, campbell_diagram,
    modal_analysis,
};
use flexlink::Plane;

/// A uniform beam on a hub turning about z: E I = 1 (both planes), ρA = 1, L = 1, so that ω is in units
/// of √(EI/ρAL⁴) (rad/s); hub inertia `jh` about z (kg·m²), clamp offset 0, `n` modes per plane.
fn hub_beam(jh: f64, n: usize) -> RobotDescription {
    chain::from_str(&testkit::fixtures::unit_beam_on_hub(
        "hub_beam",
        "hub_joint",
        "0 0 1",
        jh,
        n,
    ))
    .unwrap()
}

fn no_gravity(r: &RobotDescription) -> ChainModel {
    ChainModel::new(r, [0.0; 3]).unwrap()
}

/// Squared angular frequencies (rad²/s²) of the modes living mostly in `plane` of the beam.
fn plane_omega_sq(r: &RobotDescription, options: &ModeOptions, plane: Plane) -> Vec<f64> {
    let m = no_gravity(r);
    let a = modal_analysis(&m, options).unwrap();
    a.modes
        .iter()
        .filter(|md| !md.rigid_body)
        .filter(|md| matches!(md.dominant().0, ModeGroup::Link { plane: p, .. } if *p == plane))
        .map(|md| (md.frequency_hz * std::f64::consts::TAU).powi(2))
        .collect()
}

fn spin(omega: f64) -> ModeOptions {
    ModeOptions {
        spin: vec![("hub_joint".into(), omega)],
        ..ModeOptions::default()
    }
}

fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(a) * f(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn held_hub_gives_the_clamped_free_frequencies() {
    // Reference: clamped-free roots of cos λ cosh λ = −1, λ₁ = 1.8751, λ₂ = 4.6941 (Blevins, table 8-1);
    // ω = λ² √(EI/ρAL⁴). The basis functions are these eigenfunctions, so the chain must return them to
    // round-off.
    let r = hub_beam(1.0, 3);
    let w = plane_omega_sq(&r, &ModeOptions::default(), Plane::W);
    let v = plane_omega_sq(&r, &ModeOptions::default(), Plane::V);
    assert_eq!((w.len(), v.len()), (3, 3));
    for (k, table) in [1.8751, 4.6941].into_iter().enumerate() {
        let exact = bisect(|l| l.cos() * l.cosh() + 1.0, table - 0.1, table + 0.1);
        assert!((exact - table).abs() < 5e-5);
        for om2 in [w[k], v[k]] {
            let lam = om2.sqrt().sqrt();
            assert!((lam - exact).abs() < 1e-10 * exact, "λ = {lam} vs {exact}");
        }
    }
}

#[test]
fn free_hub_tends_to_clamped_free_as_its_inertia_grows_and_to_pinned_free_as_it_vanishes() {
    // References: J_h → ∞ clamps the beam (λ₁ = 1.8751, clamped-free); J_h = 0 with the clamp on the axis
    // leaves it pinned (first nonzero root of tan λ = tanh λ, λ = 3.9266, Blevins table 8-1). In between
    // the first flexible in-plane frequency rises monotonically as J_h falls; at J_h = 0 the basis
    // {rigid rotation, clamped-free modes} is a Ritz basis for the pinned-free beam, so the estimate
    // converges from above as modes are added.
    let free = ModeOptions {
        free: vec!["hub_joint".into()],
        ..ModeOptions::default()
    };
    let lam_cf = bisect(|l| l.cos() * l.cosh() + 1.0, 1.7, 2.0);
    let lam_pf = bisect(|l| l.sin() * l.cosh() - l.cos() * l.sinh(), 3.5, 4.2);
    assert!((lam_pf - 3.9266).abs() < 5e-5 && (lam_cf - 1.8751).abs() < 5e-5);
    let mut last = 0.0;
    let mut trend = Vec::new();
    for jh in [1e8, 1e3, 10.0, 1.0, 0.3, 0.1, 0.0] {
        let lam = plane_omega_sq(&hub_beam(jh, 6), &free, Plane::W)[0]
            .sqrt()
            .sqrt();
        assert!(lam > last, "J_h = {jh}: λ₁ = {lam} not above {last}");
        last = lam;
        trend.push(lam);
    }
    println!("λ₁ over J_h = 1e8 … 0 (6 modes): {trend:?}");
    assert!(
        (trend[0] - lam_cf).abs() < 1e-7 * lam_cf,
        "{} vs {lam_cf}",
        trend[0]
    );
    let mut prev = f64::INFINITY;
    let mut errs = Vec::new();
    for n in [1, 2, 4, 8] {
        let r = hub_beam(0.0, n);
        let m = no_gravity(&r);
        let a = modal_analysis(&m, &free).unwrap();
        // Exactly one rigid-body mode, the hub's rotation.
        let rigid: Vec<_> = a.modes.iter().filter(|md| md.rigid_body).collect();
        assert_eq!(rigid.len(), 1, "n = {n}");
        let lam = plane_omega_sq(&r, &free, Plane::W)[0].sqrt().sqrt();
        assert!(
            lam > lam_pf && lam < prev,
            "n = {n}: λ = {lam}, pinned-free {lam_pf}"
        );
        prev = lam;
        errs.push((lam - lam_pf) / lam_pf);
    }
    println!("pinned-free relative errors (1, 2, 4, 8 modes): {errs:?}");
    assert!(errs[3] < 1e-6, "{errs:?}");
}

/// λ₁ and σ₁ of the first clamped-free mode.
fn clamped_free_first() -> (f64, f64) {
    let lam = bisect(|l| l.cos() * l.cosh() + 1.0, 1.7, 2.0);
    (lam, (lam.cosh() + lam.cos()) / (lam.sinh() + lam.sin()))
}

#[test]
fn one_mode_per_plane_gives_the_southwell_coefficients_exactly() {
    // Reference: with one clamped-free mode and zero hub radius, ω² = ω₀² + K_S Ω² out of plane (flap, v)
    // and ω² = ω₀² + (K_S − 1)Ω² in plane (lead-lag, w), K_S = 5/4 − σλ/2 + (σλ)²/3 = 1.1933 (Southwell
    // coefficient; docs/model.md §3, §8.4). Both must come out of the chain linearization at steady spin.
    let (lam, sigma) = clamped_free_first();
    let sl = sigma * lam;
    let ks = 1.25 - sl / 2.0 + sl * sl / 3.0;
    assert!((ks - 1.1933).abs() < 5e-5, "K_S = {ks}");
    let w0sq = lam.powi(4);
    let r = hub_beam(1.0, 1);
    let mut worst: f64 = 0.0;
    for omega in [1.0, 3.0, 10.0] {
        let v = plane_omega_sq(&r, &spin(omega), Plane::V);
        let w = plane_omega_sq(&r, &spin(omega), Plane::W);
        let o2 = omega * omega;
        let (kv, kw) = ((v[0] - w0sq) / o2, (w[0] - w0sq) / o2);
        worst = worst
            .max((kv - ks).abs() / ks)
            .max((kw - (ks - 1.0)).abs() / ks);
        assert!(
            (kv - ks).abs() < 1e-9 * ks,
            "Ω = {omega}: flap K = {kv}, K_S = {ks}"
        );
        assert!(
            (kw - (ks - 1.0)).abs() < 1e-9 * ks,
            "Ω = {omega}: lead-lag K = {kw}, K_S − 1 = {}",
            ks - 1.0
        );
    }
    println!("Southwell residual (relative to K_S): {worst:.2e}");
}

#[test]
fn flap_frequency_converges_to_the_published_table() {
    // Reference: first flapwise frequency of a uniform rotating cantilever at zero hub radius,
    // ω/√(EI/ρAL⁴) = 4.1373 at λ = Ω√(ρAL⁴/EI) = 2 and 11.2023 at λ = 10 (Wright, Smith, Thresher & Wang
    // 1982, J. Appl. Mech. 49; Hodges & Rutkowski 1981, AIAA J. 19). Ritz on nested bases converges from
    // above, monotonically; the tables are given to ±5e-5.
    for (lam, table) in [(2.0, 4.1373), (10.0, 11.2023)] {
        let mut last = f64::INFINITY;
        let mut seq = Vec::new();
        for n in [1, 2, 4, 8] {
            let w1 = plane_omega_sq(&hub_beam(1.0, n), &spin(lam), Plane::V)[0].sqrt();
            assert!(w1 < last, "λ = {lam}, n = {n}: not monotone");
            last = w1;
            seq.push(w1);
        }
        println!("λ = {lam}: ω₁ for 1, 2, 4, 8 modes = {seq:?}");
        let err = (last - table) / table;
        assert!(err.abs() < 1e-4, "λ = {lam}: {last} vs {table} ({err:e})");
        assert!(last > table - 5e-5, "λ = {lam}: {last} below the table");
    }
}

#[test]
fn in_plane_squared_is_out_of_plane_squared_minus_spin_squared() {
    // Reference: for equal bending stiffness the in-plane operator is the out-of-plane one minus Ω² times
    // the mass (the in-plane centrifugal softening, docs/model.md §2, §8.4), for every mode and truncation.
    let mut worst: f64 = 0.0;
    for n in 1..=5 {
        let r = hub_beam(1.0, n);
        for omega in [0.5, 2.0, 10.0] {
            let v = plane_omega_sq(&r, &spin(omega), Plane::V);
            let w = plane_omega_sq(&r, &spin(omega), Plane::W);
            assert_eq!((v.len(), w.len()), (n, n));
            for (ww, vv) in w.iter().zip(&v) {
                let rel = (ww - (vv - omega * omega)).abs() / vv;
                worst = worst.max(rel);
                assert!(
                    rel < 1e-9,
                    "n = {n}, Ω = {omega}: {ww} vs {}",
                    vv - omega * omega
                );
            }
        }
    }
    println!("max |ω_w² − (ω_v² − Ω²)| / ω_v²: {worst:.2e}");
}

#[test]
fn general_path_agrees_with_the_symmetric_one_and_shapes_live_in_one_plane() {
    // Reference: the same undamped spinning beam by both eigen-solvers (Schur + inverse iteration against
    // Cholesky + symmetric eigen); each mode's kinetic energy lies wholly in one plane (w and v decouple at
    // q = 0 under a spin about z).
    let r = hub_beam(1.0, 3);
    let m = no_gravity(&r);
    let mut o = spin(3.0);
    let sym = modal_analysis(&m, &o).unwrap();
    assert_eq!(sym.method, ModeMethod::Symmetric);
    o.method = ModeMethod::General;
    let gen_ = modal_analysis(&m, &o).unwrap();
    assert_eq!(gen_.modes.len(), sym.modes.len());
    for (a, b) in sym.modes.iter().zip(&gen_.modes) {
        assert!((a.frequency_hz - b.frequency_hz).abs() < 1e-9 * a.frequency_hz);
        assert!(b.damping_ratio.abs() < 1e-9);
        assert!(a.dominant().1 > 1.0 - 1e-9 && b.dominant().1 > 1.0 - 1e-9);
        assert_eq!(a.dominant().0, b.dominant().0);
    }
}

#[test]
fn rig_modal_damping_and_frequencies_come_back_from_the_complex_path() {
    // Reference: the rig's URDF derived numbers (clamped-free, non-rotating): f_w = 1.142, 7.159 Hz and
    // f_v = 22.85, 143.2 Hz, and its modal damping ratios 1 % (w) and 0.5 % (v): with the hub held and no
    // gravity the modes decouple and A's eigenvalues are −ζω ± iω√(1 − ζ²) exactly.
    let r = chain::from_file(testkit::robots::robot_path("paper_rig_roll0.urdf")).unwrap();
    let m = no_gravity(&r);
    let a = modal_analysis(&m, &ModeOptions::default()).unwrap();
    assert_eq!(a.method, ModeMethod::General);
    let want: [(f64, f64, Plane); 4] = [
        (1.142, 0.01, Plane::W),
        (7.159, 0.01, Plane::W),
        (22.85, 0.005, Plane::V),
        (143.2, 0.005, Plane::V),
    ];
    assert_eq!(a.modes.len(), 4);
    for (md, (f, zeta, plane)) in a.modes.iter().zip(want) {
        let tol = 0.5 * 10f64.powi(f.log10().floor() as i32 - 3);
        assert!(
            (md.frequency_hz - f).abs() < tol,
            "{} Hz vs {f}",
            md.frequency_hz
        );
        assert!(
            (md.damping_ratio - zeta).abs() < 1e-9,
            "ζ = {}",
            md.damping_ratio
        );
        assert!(
            matches!(md.dominant().0, ModeGroup::Link { plane: p, link } if *p == plane && link == "beam")
        );
    }
}

/// A Campbell diagram of the shipped Kane-Ryan-Banerjee beam (4 modes per plane, equal bending stiffness in
/// both planes): at every spin speed, each lead-lag (w) frequency and its flap (v) partner obey
/// f_v² − f_w² = (Ω/2π)² (docs/model.md §8.4: in-plane² = out-of-plane² − Ω²), the flap frequencies rise
/// with Ω (centrifugal stiffening), and at Ω = 0 they are the clamped-free values (βL = 1.8751, 4.6941).
#[test]
fn campbell_diagram_obeys_the_lead_lag_law_at_every_speed() {
    let robot = chain::from_file(testkit::robots::robot_path("rotating_beam.urdf")).unwrap();
    let model = no_gravity(&robot);
    let speeds: Vec<f64> = (0..=8).map(|k| 1.5 * k as f64).collect();
    let d = campbell_diagram(&model, "hub_joint", &speeds, &ModeOptions::default()).unwrap();
    assert_eq!(d.modes(), 8);
    let mut previous_flap = 0.0;
    for (k, &omega) in speeds.iter().enumerate() {
        let pick = |plane: &str| -> Vec<f64> {
            let mut f: Vec<f64> = d.frequencies[k]
                .iter()
                .zip(&d.dominant[k])
                .filter(|(_, g)| g.contains(plane))
                .map(|(f, _)| *f)
                .collect();
            f.sort_by(f64::total_cmp);
            f
        };
        let (w, v) = (pick("w (along y)"), pick("v (along z)"));
        assert_eq!(
            (w.len(), v.len()),
            (4, 4),
            "Ω = {omega}: {:?}",
            d.dominant[k]
        );
        let spin_hz2 = (omega / std::f64::consts::TAU).powi(2);
        for m in 0..4 {
            let residual = v[m] * v[m] - w[m] * w[m] - spin_hz2;
            assert!(
                residual.abs() <= 1e-9 * v[m] * v[m],
                "Ω = {omega}, mode {m}: {residual:e}"
            );
        }
        assert!(v[0] >= previous_flap, "flap frequency falls at Ω = {omega}");
        previous_flap = v[0];
        // The groups behind the text, and their legend names: link and plane.
        let names: Vec<String> = d.dominant_groups[k]
            .iter()
            .map(ModeGroup::short_name)
            .collect();
        for (name, text) in names.iter().zip(&d.dominant[k]) {
            assert!(["beam w", "beam v"].contains(&name.as_str()), "{name}");
            assert!(text.starts_with(name.as_str()), "{text} / {name}");
        }
    }
    assert_eq!(
        ModeGroup::Twist {
            link: "forearm".into()
        }
        .short_name(),
        "forearm twist"
    );
    assert_eq!(
        ModeGroup::Joint {
            joint: "elbow".into()
        }
        .short_name(),
        "joint elbow"
    );
    // Ω = 0: clamped-free, f = (βL)²/(2π) √(EI/ρAL⁴) with L = 10 m, EI = 1.4e4 N·m², ρA = 1.2 kg/m.
    let scale = (1.4e4f64 / (1.2 * 1e4)).sqrt() / std::f64::consts::TAU;
    for (m, beta) in [(0, 1.875104068711961f64), (2, 4.694091132974175)] {
        let f = d.frequencies[0][m];
        assert!(
            (f / (beta * beta * scale) - 1.0).abs() < 1e-6,
            "mode {m}: {f}"
        );
    }
}
