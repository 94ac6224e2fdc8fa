//! The dense factorisations of the model path, generic over the scalar: one Cholesky factorisation
//! M = L Lᵀ without pivoting with its substitutions, for every numeric path (the simulator, the
//! linearization, forward dynamics, the static equilibrium's stiffness test), and its square-root-free
//! form M = L D Lᵀ ([`ldlt_solve`]) for expression graphs, whose generated code then has no square roots.
//!
//! The factor is row-major (L_ik at i·n + k, lower triangle), so that every dot product of the
//! factorisation runs over two contiguous row prefixes. The operations and their order are the textbook
//! row-by-row ones (Golub & Van Loan, Matrix Computations, 4th ed., Alg. 4.2.1 in its dot-product form):
//! d_j = m_jj − Σ_k L_jk², L_jj = √d_j, L_ij = (m_ij − Σ_k L_ik L_jk) / L_jj, every sum in ascending k. No
//! branch depends on a scalar's value except the positive-definiteness guard, which reads
//! [`Scalar::value`] and so never fires for a symbolic expression.
//!
//! Why two forms and not one: the numeric results depend on the order of the operations, bit for bit, and
//! L D Lᵀ in `f64` moves every simulated and linearized output (an adaptive run's steps included); L Lᵀ on
//! expressions would put a square root per pivot into the generated code.

use flexlink::Scalar;

/// A pivot d_j of the factorisation that is not positive and finite: the matrix is not (numerically)
/// positive definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NotPositiveDefinite {
    /// Row and column of the failing pivot.
    pub(crate) index: usize,
    /// Its value d_j.
    pub(crate) pivot: f64,
}

/// Factorises the symmetric n × n matrix whose lower-triangle entries (i ≥ j) `m(i, j)` returns into the
/// lower triangle of the row-major `l` (length ≥ n²; the strict upper triangle is not touched). No
/// allocation.
///
/// # Errors
/// The first pivot that is not positive and finite.
pub(crate) fn cholesky<S: Scalar>(
    n: usize,
    m: impl Fn(usize, usize) -> S,
    l: &mut [S],
) -> Result<(), NotPositiveDefinite> {
    for j in 0..n {
        let row_j = j * n;
        let mut d = m(j, j);
        for x in &l[row_j..row_j + j] {
            d -= x.clone() * x;
        }
        if let Some(pivot) = d.value()
            && !(pivot > 0.0 && pivot.is_finite())
        {
            return Err(NotPositiveDefinite { index: j, pivot });
        }
        let ljj = d.sqrt();
        for i in j + 1..n {
            let row_i = i * n;
            let mut v = m(i, j);
            let (upper, lower) = l.split_at(row_i);
            for (a, b) in lower[..j].iter().zip(&upper[row_j..row_j + j]) {
                v -= a.clone() * b;
            }
            l[row_i + j] = v / &ljj;
        }
        l[row_j + j] = ljj;
    }
    Ok(())
}

/// Solves L Lᵀ x = r in place (`x` holds r on entry) for the row-major factor `l` of [`cholesky`]: L z = r
/// by rows, then Lᵀ x = z by columns. No allocation.
pub(crate) fn cholesky_solve<S: Scalar>(l: &[S], n: usize, x: &mut [S]) {
    for i in 0..n {
        let row_i = i * n;
        let mut v = x[i].clone();
        for (a, b) in l[row_i..row_i + i].iter().zip(&x[..i]) {
            v -= a.clone() * b;
        }
        x[i] = v / &l[row_i + i];
    }
    for i in (0..n).rev() {
        let mut v = x[i].clone();
        for k in i + 1..n {
            v -= l[k * n + i].clone() * &x[k];
        }
        x[i] = v / &l[i * n + i];
    }
}

/// −(L Lᵀ)⁻¹ R for the m columns of R at once, R given transposed and negated: `xt` (row-major n × m,
/// row i holding −R's row i) is overwritten with the solution's rows. Each column sees the operations of
/// [`cholesky_solve`] in the same order (so the same results, −x of a right-hand side −r being exact),
/// run across the columns, which vectorises. No allocation.
pub(crate) fn cholesky_solve_rows(l: &[f64], n: usize, xt: &mut [f64], m: usize) {
    let step = |x: &mut [f64], i: usize, k: usize, lik: f64| {
        let (lo, hi) = (i.min(k), i.max(k));
        let (head, tail) = x.split_at_mut(hi * m);
        let (xi, xk) = if i < k {
            (&mut head[lo * m..(lo + 1) * m], &tail[..m])
        } else {
            (&mut tail[..m], &head[lo * m..(lo + 1) * m])
        };
        for (a, b) in xi.iter_mut().zip(xk) {
            *a -= lik * b;
        }
    };
    for i in 0..n {
        for k in 0..i {
            step(xt, i, k, l[i * n + k]);
        }
        let d = l[i * n + i];
        for a in &mut xt[i * m..(i + 1) * m] {
            *a /= d;
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            step(xt, i, k, l[k * n + i]);
        }
        let d = l[i * n + i];
        for a in &mut xt[i * m..(i + 1) * m] {
            *a /= d;
        }
    }
}

/// x = M⁻¹r for a row-major n × n symmetric positive definite `m`, by the square-root-free factorisation
/// M = L D Lᵀ (L unit lower triangular, D diagonal) without pivoting: the elimination of [`cholesky`] with
/// the pivots' square roots left out (Golub & Van Loan, Matrix Computations, 4th ed., §4.1.2). For
/// expression graphs (no pivot is checked: an expression's value is not known); numeric paths use
/// [`cholesky`]. Allocates the factor.
pub fn ldlt_solve<S: Scalar>(n: usize, m: &[S], r: &[S]) -> Vec<S> {
    // s_ij = l_ij d_j is kept beside l_ij, so that d_j = m_jj − Σ_k s_jk l_jk and s_ij = m_ij − Σ_k s_ik l_jk
    // need no more products than L Lᵀ; the pivots' reciprocals are formed once (n divisions, no square
    // roots), which in generated code shortens the chain of dependent operations through the pivots.
    let mut l = vec![S::zero(); n * n];
    let mut s = vec![S::zero(); n * n];
    let mut inv = vec![S::zero(); n];
    for j in 0..n {
        let mut d = m[j * n + j].clone();
        for k in 0..j {
            d -= s[j * n + k].clone() * &l[j * n + k];
        }
        inv[j] = d.recip();
        for i in j + 1..n {
            let mut x = m[i * n + j].clone();
            for k in 0..j {
                x -= s[i * n + k].clone() * &l[j * n + k];
            }
            l[i * n + j] = x.clone() * &inv[j];
            s[i * n + j] = x;
        }
    }
    // L y = r, z = D⁻¹y, Lᵀx = z.
    let mut x = r.to_vec();
    for i in 0..n {
        let mut acc = x[i].clone();
        for k in 0..i {
            acc -= l[i * n + k].clone() * &x[k];
        }
        x[i] = acc;
    }
    for i in 0..n {
        x[i] = x[i].clone() * &inv[i];
    }
    for i in (0..n).rev() {
        let mut acc = x[i].clone();
        for k in i + 1..n {
            acc -= l[k * n + i].clone() * &x[k];
        }
        x[i] = acc;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A = B Bᵀ + 4𝟙 for a fixed B is symmetric positive definite; x solves A x = b to round-off, and the
    /// multi-column solve equals the single one bit for bit.
    #[test]
    fn factor_and_solves() {
        let n = 4;
        let b = |i: usize, j: usize| ((i * 7 + j * 3) % 5) as f64 - 1.5;
        let a = |i: usize, j: usize| {
            (0..n).map(|k| b(i, k) * b(j, k)).sum::<f64>() + if i == j { 4.0 } else { 0.0 }
        };
        let mut l = vec![0.0; n * n];
        cholesky(n, a, &mut l).expect("positive definite");
        let rhs = [1.0, -2.0, 0.5, 3.0];
        let mut x = rhs;
        cholesky_solve(&l, n, &mut x);
        for (i, r) in rhs.iter().enumerate() {
            let ax: f64 = (0..n).map(|j| a(i, j) * x[j]).sum();
            assert!((ax - r).abs() < 1e-13, "row {i}: {ax} vs {r}");
        }
        let mut xt: Vec<f64> = rhs.iter().flat_map(|r| [-r, -2.0 * r]).collect();
        cholesky_solve_rows(&l, n, &mut xt, 2);
        let mut x2 = rhs.map(|r| 2.0 * r);
        cholesky_solve(&l, n, &mut x2);
        for i in 0..n {
            assert_eq!(xt[2 * i], -x[i]);
            assert_eq!(xt[2 * i + 1], -x2[i]);
        }
    }

    /// L D Lᵀ solves the same system as L Lᵀ (a different order of operations: equal to round-off, here
    /// 1e-14 relative), and A x = b to round-off.
    #[test]
    fn ldlt_agrees_with_cholesky() {
        let n = 5;
        let b = |i: usize, j: usize| ((i * 5 + j * 7) % 9) as f64 - 4.0;
        let a = |i: usize, j: usize| {
            (0..n).map(|k| b(i, k) * b(j, k)).sum::<f64>() + if i == j { 2.0 } else { 0.0 }
        };
        let full: Vec<f64> = (0..n * n).map(|k| a(k / n, k % n)).collect();
        let rhs = [0.5, -1.0, 2.0, 0.0, 3.5];
        let x = ldlt_solve(n, &full, &rhs);
        let mut l = vec![0.0; n * n];
        cholesky(n, a, &mut l).expect("positive definite");
        let mut y = rhs;
        cholesky_solve(&l, n, &mut y);
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            assert!(
                (x[i] - y[i]).abs() <= 1e-14 * scale,
                "{i}: {} vs {}",
                x[i],
                y[i]
            );
            let ax: f64 = (0..n).map(|j| a(i, j) * x[j]).sum();
            assert!((ax - rhs[i]).abs() < 1e-12, "row {i}: {ax} vs {}", rhs[i]);
        }
    }

    /// diag(1, −1) fails at its second pivot, with the pivot's value.
    #[test]
    fn names_the_failing_pivot() {
        let mut l = vec![0.0; 4];
        let e = cholesky(2, |i, j| if i != j { 0.0 } else { [1.0, -1.0][i] }, &mut l);
        assert_eq!(
            e,
            Err(NotPositiveDefinite {
                index: 1,
                pivot: -1.0
            })
        );
    }
}
