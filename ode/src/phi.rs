//! The matrix φ-functions of exponential integrators, φ₀(Z) = e^Z and
//! φ_k(Z) = ∫₀¹ e^{(1−θ)Z} θ^{k−1}/(k−1)! dθ (k ≥ 1), for k = 0…4, of a small dense matrix.
//!
//! Computed by *scaling and modified squaring* (Skaflestad & Wright, "The scaling and modified squaring
//! method for matrix functions related to the exponential", Appl. Numer. Math. 59, 2009):
//!
//! 1. balance Z by a diagonal similarity of powers of two, B = D⁻¹ZD (Parlett & Reinsch 1969, as in
//!    LAPACK's `dgebal` without permutations), so that φ_k(Z) = D φ_k(B) D⁻¹. A mechanical state matrix
//!    [[0, I], [−M⁻¹K, −M⁻¹C]] has ‖·‖₁ ≈ ω_max², its balanced form about ω_max, which saves about
//!    log₂ ω_max squarings;
//! 2. scale A = B/2ˢ with ‖A‖₁ ≤ 4 (s ≥ 1, so that φ_k(Z/2) is always one of the levels);
//! 3. φ₄(A) by its Taylor series Σ_j A^j/(j+4)! to 28 terms (the first omitted term is below
//!    4²⁸/32! ≈ 3e-19, 7e-18 relative to φ₄'s leading term 1/24, for ‖A‖₁ ≤ 4; the terms 4^j/(j+4)!
//!    decrease from the first, so there is no cancellation), evaluated by Paterson & Stockmeyer's scheme
//!    (SIAM J. Comput. 2, 1973) in blocks of seven, 9 matrix products instead of Horner's 27; then
//!    φ₃ … φ₀ by φ_k(A) = A φ_{k+1}(A) + I/k!. Each doubling costs five products, each extra Taylor
//!    block one: ‖A‖₁ ≤ 4 rather than ≤ 1 saves two doublings for two blocks (12 % fewer instructions
//!    than ≤ 2 on the rig's 10-state matrices, by callgrind);
//! 4. s doublings φ_k(2A) = 2^{−k} [φ₀(A) φ_k(A) + Σ_{j=1}^{k} φ_j(A)/(k−j)!], which follows from
//!    φ_k's integral form split at θ = ½.
//!
//! Written by hand: nalgebra has the exponential (`Matrix::exp`) but not φ₁…φ₄, and no Rust crate has
//! them. Row-major storage, reused buffers: nothing is allocated after [`PhiFunctions::new`].

/// The highest φ-function computed.
pub const ORDER: usize = 4;
/// Taylor terms for φ₄ (see the module docs): Paterson-Stockmeyer blocks of `BLOCK` terms.
const TAYLOR_TERMS: usize = 28;
/// Paterson-Stockmeyer block size (powers A¹ … A⁷ are formed).
const BLOCK: usize = 7;
/// The scaled norm bound ‖A‖₁ ≤ `THETA`.
const THETA: f64 = 4.0;

/// φ₀…φ₄ of an n×n matrix Z and of Z/2, row-major. Build once per dimension, call [`Self::compute`].
#[derive(Debug, Clone)]
pub struct PhiFunctions {
    n: usize,
    /// φ_k(Z), k = 0…4, row-major.
    full: [Vec<f64>; ORDER + 1],
    /// φ_k(Z/2), k = 0…4, row-major.
    half: [Vec<f64>; ORDER + 1],
    /// The balancing scales D (powers of two).
    scale: Vec<f64>,
    /// Doublings s of the last [`Self::compute`].
    doublings: u32,
    a: Vec<f64>,
    /// A², …, A^BLOCK (index j holds A^(j+2)).
    powers: [Vec<f64>; BLOCK - 1],
    next: [Vec<f64>; ORDER + 1],
    tmp: Vec<f64>,
}

/// 1/k! for k = 0…`TAYLOR_TERMS` + `ORDER` (the Taylor coefficients and the doubling's weights), each
/// 1/(k−1)! divided by k.
const INVERSE_FACTORIALS: [f64; TAYLOR_TERMS + ORDER + 1] = {
    let mut t = [1.0; TAYLOR_TERMS + ORDER + 1];
    let mut k = 1;
    while k < t.len() {
        t[k] = t[k - 1] / k as f64;
        k += 1;
    }
    t
};

impl PhiFunctions {
    /// Buffers for n×n matrices.
    pub fn new(n: usize) -> Self {
        let m = || vec![0.0; n * n];
        Self {
            n,
            full: std::array::from_fn(|_| m()),
            half: std::array::from_fn(|_| m()),
            scale: vec![1.0; n],
            doublings: 0,
            a: m(),
            powers: std::array::from_fn(|_| m()),
            next: std::array::from_fn(|_| m()),
            tmp: m(),
        }
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The doublings s the last [`Self::compute`] took (‖D⁻¹ZD‖₁ ≤ 2^(s+1)).
    pub fn doublings(&self) -> u32 {
        self.doublings
    }

    /// φ_k(Z) (row-major), after [`Self::compute`].
    pub fn full(&self, k: usize) -> &[f64] {
        &self.full[k]
    }

    /// φ_k(Z/2) (row-major), after [`Self::compute`].
    pub fn half(&self, k: usize) -> &[f64] {
        &self.half[k]
    }

    /// Computes φ₀…φ₄ of `z` (n×n, row-major) and of `z`/2. Returns `false`, leaving the results
    /// unspecified, if `z` has a non-finite entry.
    pub fn compute(&mut self, z: &[f64]) -> bool {
        let n = self.n;
        debug_assert_eq!(z.len(), n * n);
        if z.iter().any(|v| !v.is_finite()) {
            return false;
        }
        self.a.copy_from_slice(z);
        balance(&mut self.a, &mut self.scale, n);
        // ‖B‖₁ and the number of doublings s ≥ 1 with ‖B/2ˢ‖₁ ≤ θ.
        let norm = (0..n)
            .map(|j| (0..n).map(|i| self.a[i * n + j].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let mut s = 1u32;
        let mut scaled = norm / 2.0;
        while scaled > THETA {
            scaled /= 2.0;
            s += 1;
        }
        self.doublings = s;
        let f = 0.5f64.powi(s as i32);
        self.a.iter_mut().for_each(|v| *v *= f);
        self.taylor();
        for level in 0..s {
            if level + 1 == s {
                for k in 0..=ORDER {
                    self.half[k].copy_from_slice(&self.full[k]);
                }
            }
            self.double();
        }
        // Undo the balancing: φ(Z) = D φ(B) D⁻¹, entry (i, j) times d_i/d_j.
        for i in 0..n {
            for j in 0..n {
                self.tmp[i * n + j] = self.scale[i] / self.scale[j];
            }
        }
        for buf in self.full.iter_mut().chain(self.half.iter_mut()) {
            for (x, r) in buf.iter_mut().zip(&self.tmp) {
                *x *= r;
            }
        }
        true
    }

    /// Advances the functions along their matrix: with φ_k(aW) in `self` (from [`Self::compute`] of aW,
    /// or an earlier `advance`) and φ_k(bW) in `by` (from [`Self::compute`] of bW), replaces `self`'s
    /// [`Self::full`] by φ_k((a + b)W), a, b > 0, by the addition formula
    ///
    /// (a + b)^k φ_k((a + b)W) = e^{bW} a^k φ_k(aW) + Σ_{i=1}^{k} a^{k−i}/(k−i)! · b^i φ_i(bW),
    ///
    /// φ_k's integral form split at a (the doubling step of [`Self::compute`] is a = b). Five products,
    /// where [`Self::compute`] of (a + b)W takes 13 + 5s; for dense output at many times inside one long
    /// step. Round-off adds up over repeated advances as over the doublings. [`Self::half`] is left
    /// unspecified.
    pub fn advance(&mut self, by: &PhiFunctions, a: f64, b: f64) {
        let n = self.n;
        debug_assert_eq!(by.n, n);
        let t = a + b;
        let (alpha, beta) = (a / t, b / t);
        for k in 0..=ORDER {
            mul(&by.full[0], &self.full[k], &mut self.next[k], n);
            let ak = alpha.powi(k as i32);
            self.next[k].iter_mut().for_each(|x| *x *= ak);
            for i in 1..=k {
                let c =
                    alpha.powi((k - i) as i32) * beta.powi(i as i32) * INVERSE_FACTORIALS[k - i];
                for (x, y) in self.next[k].iter_mut().zip(&by.full[i]) {
                    *x += c * y;
                }
            }
        }
        std::mem::swap(&mut self.full, &mut self.next);
    }

    /// φ₀…φ₄ of A (in `a`) into `full`: φ₄ by Paterson-Stockmeyer on its Taylor series, then the
    /// recurrence φ_k = A φ_{k+1} + I/k!.
    fn taylor(&mut self) {
        let n = self.n;
        // Powers A², …, A⁷.
        mul(&self.a, &self.a, &mut self.powers[0], n);
        for j in 1..BLOCK - 1 {
            let (done, rest) = self.powers.split_at_mut(j);
            mul(&self.a, &done[j - 1], &mut rest[0], n);
        }
        let [p0, p1, p2, p3, p4] = &mut self.full;
        // φ₄ = Σ_i (A⁷)^i B_i, B_i = Σ_{r<7} c_{7i+r} A^r, c_j = 1/(j+4)!, by Horner's rule in A⁷.
        let blocks = TAYLOR_TERMS / BLOCK;
        let block = |i: usize, out: &mut [f64], a: &[f64], powers: &[Vec<f64>]| {
            let c: [f64; BLOCK] =
                std::array::from_fn(|r| INVERSE_FACTORIALS[BLOCK * i + r + ORDER]);
            out.fill(0.0);
            add_identity(out, n, c[0]);
            for (x, y) in out.iter_mut().zip(a) {
                *x += c[1] * y;
            }
            for (p, cr) in powers[..BLOCK - 2].iter().zip(&c[2..]) {
                for (x, y) in out.iter_mut().zip(p) {
                    *x += cr * y;
                }
            }
        };
        block(blocks - 1, p4, &self.a, &self.powers);
        for i in (0..blocks - 1).rev() {
            mul(&self.powers[BLOCK - 2], p4, &mut self.tmp, n);
            block(i, p4, &self.a, &self.powers);
            for (x, y) in p4.iter_mut().zip(&self.tmp) {
                *x += y;
            }
        }
        mul(&self.a, p4, p3, n);
        add_identity(p3, n, INVERSE_FACTORIALS[3]);
        mul(&self.a, p3, p2, n);
        add_identity(p2, n, INVERSE_FACTORIALS[2]);
        mul(&self.a, p2, p1, n);
        add_identity(p1, n, 1.0);
        mul(&self.a, p1, p0, n);
        add_identity(p0, n, 1.0);
    }

    /// One doubling step φ_k(A) → φ_k(2A) on `full`.
    fn double(&mut self) {
        let n = self.n;
        for k in 0..=ORDER {
            mul(&self.full[0], &self.full[k], &mut self.next[k], n);
            for j in 1..=k {
                let c = INVERSE_FACTORIALS[k - j];
                for (x, y) in self.next[k].iter_mut().zip(&self.full[j]) {
                    *x += c * y;
                }
            }
            let c = 0.5f64.powi(k as i32);
            self.next[k].iter_mut().for_each(|x| *x *= c);
        }
        std::mem::swap(&mut self.full, &mut self.next);
    }
}

/// c = a·b for n×n row-major matrices (row by row, as axpys of b's rows: contiguous and bounds-check
/// free; zero entries of a, common in the early powers of a state matrix, are skipped). Dimensions up to
/// 16 (a flexible robot's state with a few modes) go to a kernel compiled for that n, whose row axpys the
/// compiler unrolls into whole vector instructions: the same operations in the same order, so the same
/// results, in fewer instructions (the products are most of the φ-functions' cost).
fn mul(a: &[f64], b: &[f64], c: &mut [f64], n: usize) {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match n {
                $($n => mul_fixed::<$n>(a, b, c),)*
                _ => mul_any(a, b, c, n),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
}

/// [`mul`] for a dimension known at compile time.
fn mul_fixed<const N: usize>(a: &[f64], b: &[f64], c: &mut [f64]) {
    for (crow, arow) in c.chunks_exact_mut(N).zip(a.chunks_exact(N)) {
        let mut acc = [0.0; N];
        for (&aik, brow) in arow.iter().zip(b.chunks_exact(N)) {
            if aik == 0.0 {
                continue;
            }
            for (x, y) in acc.iter_mut().zip(brow) {
                *x += aik * y;
            }
        }
        crow.copy_from_slice(&acc);
    }
}

/// [`mul`] for any dimension.
fn mul_any(a: &[f64], b: &[f64], c: &mut [f64], n: usize) {
    for (crow, arow) in c.chunks_exact_mut(n).zip(a.chunks_exact(n)) {
        crow.fill(0.0);
        for (&aik, brow) in arow.iter().zip(b.chunks_exact(n)) {
            if aik == 0.0 {
                continue;
            }
            for (x, y) in crow.iter_mut().zip(brow) {
                *x += aik * y;
            }
        }
    }
}

fn add_identity(m: &mut [f64], n: usize, c: f64) {
    for i in 0..n {
        m[i * n + i] += c;
    }
}

/// Balances `a` in place by a diagonal similarity D⁻¹AD with powers of two (Parlett & Reinsch; LAPACK
/// `dgebal`, job 'S'); D's diagonal is left in `scale`.
fn balance(a: &mut [f64], scale: &mut [f64], n: usize) {
    scale.fill(1.0);
    const RADIX: f64 = 2.0;
    let mut converged = false;
    // At most a fixed number of sweeps: each changes a scale by a power of two, and the norm reduction
    // condition (0.95) ends it long before.
    for _ in 0..64 {
        if converged {
            break;
        }
        converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[j * n + i].abs();
                    r += a[i * n + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / RADIX {
                cc *= RADIX;
                rr /= RADIX;
                f *= RADIX;
            }
            while cc >= rr * RADIX {
                cc /= RADIX;
                rr *= RADIX;
                f /= RADIX;
            }
            if cc + rr < 0.95 * total {
                converged = false;
                scale[i] *= f;
                // Column i times f, row i divided by f.
                for j in 0..n {
                    a[j * n + i] *= f;
                    a[i * n + j] /= f;
                }
            }
        }
    }
}
