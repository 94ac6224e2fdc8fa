//! A finite-element beam written for the twist's tests as a reference that shares no code with the crate:
//! the clamped beam with a rigid tip body in a turning frame (see [`FiniteElementBeam`]).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use num_dual::{DualNum, HyperDual64};

type H = HyperDual64;

/// An independent finite-element model of the clamped beam with a rigid tip body, in a frame turning at a
/// constant ω: Hermite-cubic elements for w (EI_z), v (EI_y) and the twist θ (GJ, ρI_p), nodal unknowns
/// [w, w', v, v', θ, θ'], 4-point Gauss quadrature (exact for every product here). Its kinetic energy is
/// expanded to second order in the unknowns, with u(x) = −½∫₀ˣ(w'² + v'²) (inextensible) and r₀ = [h + x, 0, 0]:
///
/// ```text
/// beam:      ½ρA∫|ω × (r₀ + [u, w, v]) + [u̇, ẇ, v̇]|²
///            = ½ρA∫[ẇ² + v̇² + 2ω₁(wv̇ − vẇ) + |ω|²(w² + v²) − (ω₂w + ω₃v)²] − ½(ω₂² + ω₃²)∫P(w'² + v'²) + …,
///            P(x) = ½ρA[(h + L)² − (h + x)²] (the centrifugal tension; "…" are terms without effect);
/// sections:  ½ρI_p∫(ω·t + θ̇ + v'ẇ')²,  t = [1 − ½(w'² + v'²), w', v']  (axial spin of R_z(w')R_y(−v')R_x(θ));
/// tip body:  ½m|ω × r_c + ṙ_c|² + ½(ω + ω_r)ᵀRI_cRᵀ(ω + ω_r),  r_c = [h + L + u_L, w_L, v_L] + Rc,
///            [ω_r]× = ṘRᵀ, R = R_z(w'_L)R_y(−v'_L)R_x(θ_L) exactly,
/// ```
///
/// the tip body's second-order terms (and its coefficients of u_L and u̇_L) read from its exact energy by
/// hyper-dual numbers. With T = ½u̇ᵀMu̇ + u̇ᵀNu + ½uᵀK_ωu + …, the equations are
/// M ü + (N − Nᵀ)u̇ + (K − K_ω)u = f. Written for this test; shares no code with the crate.
pub struct FiniteElementBeam {
    /// K − K_ω.
    pub stiffness: DMatrix<f64>,
    pub mass: DMatrix<f64>,
    /// N − Nᵀ.
    pub gyro: DMatrix<f64>,
}

/// R_x, R_y, R_z and their derivatives with respect to the angle.
fn rotation(axis: usize, a: H, derivative: bool) -> Matrix3<H> {
    let (s, c) = (a.sin(), a.cos());
    let (o, z) = (H::from(1.0), H::from(0.0));
    let (s, c, o) = if derivative { (c, -s, z) } else { (s, c, o) };
    match axis {
        0 => Matrix3::new(o, z, z, z, c, -s, z, s, c),
        1 => Matrix3::new(c, z, s, z, o, z, -s, z, c),
        _ => Matrix3::new(c, -s, z, s, c, z, z, z, o),
    }
}

/// The tip body's exact kinetic energy at y = [w_L, v_L, W, V, Θ, u_L] and rates ẏ, frame rate ω, tip
/// point at ℓ + u_L along the axis.
fn tip_energy(y: &[H; 6], yd: &[H; 6], omega: &Vector3<f64>, ell: f64, body: &TipBodyData) -> H {
    let lift = |m: &Matrix3<f64>| m.map(H::from);
    let (w, v) = (y[2], -y[3]);
    let (wd, vd) = (yd[2], -yd[3]);
    let [rz, ry, rx] = [
        rotation(2, w, false),
        rotation(1, v, false),
        rotation(0, y[4], false),
    ];
    let r = rz * ry * rx;
    let r_dot = rotation(2, w, true) * ry * rx * wd
        + rz * rotation(1, v, true) * rx * vd
        + rz * ry * rotation(0, y[4], true) * yd[4];
    let wr = r_dot * r.transpose();
    let om = omega.map(H::from);
    let total = om + Vector3::new(wr[(2, 1)], wr[(0, 2)], wr[(1, 0)]);
    let cc = body.offset.map(H::from);
    let rc = Vector3::new(y[5] + ell, y[0], y[1]) + r * cc;
    let vel = om.cross(&rc) + Vector3::new(yd[5], yd[0], yd[1]) + r_dot * cc;
    vel.dot(&vel) * (0.5 * body.mass)
        + total.dot(&(r * lift(&body.inertia_cm) * r.transpose() * total)) * 0.5
}

/// The tip body: mass, centre-of-mass offset from the tip point, inertia about the centre of mass.
pub struct TipBodyData {
    pub mass: f64,
    pub offset: Vector3<f64>,
    pub inertia_cm: Matrix3<f64>,
}

/// Section data: (EI_z, EI_y, GJ) and (ρA, ρI_p).
pub type Sections = ((f64, f64, f64), (f64, f64));

impl FiniteElementBeam {
    pub fn new(
        length: f64,
        elements: usize,
        ((ei_w, ei_v, gj), (rho_a, rho_ip)): Sections,
        body: &TipBodyData,
        omega: Vector3<f64>,
        hub: f64,
    ) -> Self {
        let l = length;
        let h = l / elements as f64;
        let nd = 6 * (elements + 1);
        let (mut m, mut k, mut kw, mut n, mut slope) = (
            DMatrix::zeros(nd, nd),
            DMatrix::zeros(nd, nd),
            DMatrix::zeros(nd, nd),
            DMatrix::zeros(nd, nd),
            DMatrix::zeros(nd, nd),
        );
        let gauss = [
            (-0.8611363115940526, 0.3478548451374538),
            (-0.3399810435848563, 0.6521451548625461),
            (0.3399810435848563, 0.6521451548625461),
            (0.8611363115940526, 0.3478548451374538),
        ];
        let [o1, o2, o3] = [omega[0], omega[1], omega[2]];
        let o_sq = omega.norm_squared();
        let outer = |a: &DVector<f64>, b: &DVector<f64>| a * b.transpose();
        for e in 0..elements {
            let global: Vec<usize> = [0, 2, 4]
                .iter()
                .flat_map(|&f| {
                    [
                        6 * e + f,
                        6 * e + f + 1,
                        6 * (e + 1) + f,
                        6 * (e + 1) + f + 1,
                    ]
                })
                .collect();
            let z12 = || DMatrix::<f64>::zeros(12, 12);
            let (mut ml, mut kl, mut kwl, mut nl, mut sl) = (z12(), z12(), z12(), z12(), z12());
            for &(g, wt) in &gauss {
                let xi = 0.5 * (g + 1.0);
                let x = (e as f64 + xi) * h;
                let dx = 0.5 * h * wt;
                // Hermite values, slopes and curvatures of [N₁, hN₂, N₃, hN₄] at ξ.
                let n0 = [
                    1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
                    h * (xi - 2.0 * xi * xi + xi.powi(3)),
                    3.0 * xi * xi - 2.0 * xi.powi(3),
                    h * (xi.powi(3) - xi * xi),
                ];
                let n1 = [
                    6.0 * (xi * xi - xi) / h,
                    1.0 - 4.0 * xi + 3.0 * xi * xi,
                    6.0 * (xi - xi * xi) / h,
                    3.0 * xi * xi - 2.0 * xi,
                ];
                let n2 = [
                    (12.0 * xi - 6.0) / (h * h),
                    (6.0 * xi - 4.0) / h,
                    (6.0 - 12.0 * xi) / (h * h),
                    (6.0 * xi - 2.0) / h,
                ];
                // Local vectors over the element's unknowns [w (4), v (4), θ (4)].
                let field = |f: usize, shape: &[f64; 4]| {
                    let mut v = DVector::zeros(12);
                    v.rows_mut(2 * f, 4).copy_from_slice(shape);
                    v
                };
                let (w, w1, w2) = (field(0, &n0), field(0, &n1), field(0, &n2));
                let (v, v1, v2) = (field(2, &n0), field(2, &n1), field(2, &n2));
                let (th, th1) = (field(4, &n0), field(4, &n1));
                let tension = 0.5 * rho_a * ((hub + l).powi(2) - (hub + x).powi(2));
                let tilt = &w1 * o2 + &v1 * o3;
                let lateral = &w * o2 + &v * o3;
                let slopes = outer(&w1, &w1) + outer(&v1, &v1);
                ml += (outer(&w, &w) + outer(&v, &v)) * (rho_a * dx)
                    + outer(&th, &th) * (rho_ip * dx);
                kl +=
                    (outer(&w2, &w2) * ei_w + outer(&v2, &v2) * ei_v + outer(&th1, &th1) * gj) * dx;
                kwl += ((outer(&w, &w) + outer(&v, &v)) * o_sq - outer(&lateral, &lateral))
                    * (rho_a * dx)
                    - &slopes * ((o2 * o2 + o3 * o3) * tension * dx)
                    + (outer(&tilt, &tilt) - &slopes * (o1 * o1)) * (rho_ip * dx);
                nl += (outer(&v, &w) - outer(&w, &v)) * (rho_a * o1 * dx)
                    + (outer(&w1, &v1) * o1 + outer(&th, &tilt)) * (rho_ip * dx);
                sl += slopes * dx;
            }
            for (a, &i) in global.iter().enumerate() {
                for (b, &j) in global.iter().enumerate() {
                    m[(i, j)] += ml[(a, b)];
                    k[(i, j)] += kl[(a, b)];
                    kw[(i, j)] += kwl[(a, b)];
                    n[(i, j)] += nl[(a, b)];
                    slope[(i, j)] += sl[(a, b)];
                }
            }
        }
        // The tip body at rest by hyper-duals: y = [w_L, v_L, W, V, Θ, u_L] and ẏ.
        let tip = 6 * elements;
        let map = [tip, tip + 2, tip + 1, tip + 3, tip + 4];
        let derivative = |a: usize, b: Option<usize>| {
            let y: [H; 12] = std::array::from_fn(|i| {
                let e2 = b.map_or(0.0, |b| (i == b) as u8 as f64);
                H::new(0.0, (i == a) as u8 as f64, e2, 0.0)
            });
            let t = tip_energy(
                &std::array::from_fn(|i| y[i]),
                &std::array::from_fn(|i| y[6 + i]),
                &omega,
                hub + l,
                body,
            );
            if b.is_some() { t.eps1eps2 } else { t.eps1 }
        };
        for a in 0..5 {
            for b in 0..5 {
                m[(map[a], map[b])] += derivative(6 + a, Some(6 + b));
                n[(map[a], map[b])] += derivative(6 + a, Some(b));
                kw[(map[a], map[b])] += derivative(a, Some(b));
            }
        }
        // a₁u_L + a₂u̇_L with u_L = −½uᵀSu, u̇_L = −u̇ᵀSu.
        kw -= &slope * derivative(5, None);
        n -= &slope * derivative(11, None);
        // Clamp: w, w', v, v', θ vanish at x = 0 (θ' is free there).
        let keep: Vec<usize> = (5..nd).collect();
        let pick = |a: &DMatrix<f64>| {
            DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])])
        };
        Self {
            stiffness: pick(&(k - kw)),
            mass: pick(&m),
            gyro: pick(&(&n - n.transpose())),
        }
    }
}

/// Natural frequencies (rad/s, ascending) of M ü + G u̇ + K u = 0 with K positive definite: the eigenvalues
/// μ = 1/λ of the inverse state matrix [[−K⁻¹G, −K⁻¹M], [I, 0]] are ±i/ω, and the largest, the lowest
/// frequencies, come out accurately whatever the stiffest mode.
pub fn gyroscopic_frequencies(m: &DMatrix<f64>, g: &DMatrix<f64>, k: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let kinv = k.clone().cholesky().expect("K positive definite").inverse();
    let mut b = DMatrix::zeros(2 * n, 2 * n);
    b.view_mut((0, 0), (n, n)).copy_from(&(-&kinv * g));
    b.view_mut((0, n), (n, n)).copy_from(&(-&kinv * m));
    b.view_mut((n, 0), (n, n)).fill_with_identity();
    let mut w: Vec<f64> = b
        .complex_eigenvalues()
        .iter()
        .filter(|mu| mu.im < 0.0)
        .map(|mu| 1.0 / mu.norm())
        .collect();
    w.sort_by(|a, b| a.partial_cmp(b).unwrap());
    w
}
