//! Dense LU factorisation with partial pivoting of a small square matrix, row-major, in reused buffers:
//! the linear algebra of the implicit methods (RODAS4's and ROS34PW2's W = I/(γh) − J, the reduced
//! second-order matrices of [`crate::tangent`], generalized-α's iteration matrix). Nothing is allocated
//! after [`Lu::new`].

/// The LU factors of an n×n matrix (row-major, unit lower triangle below the diagonal) and the row
/// permutation.
#[derive(Debug, Clone, Default)]
pub(crate) struct Lu {
    n: usize,
    lu: Vec<f64>,
    perm: Vec<usize>,
    tmp: Vec<f64>,
}

impl Lu {
    /// Buffers for n×n matrices.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            perm: vec![0; n],
            tmp: vec![0.0; n],
        }
    }

    /// The matrix to factor, row-major: fill it, then call [`Self::factor`].
    pub(crate) fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.lu
    }

    /// Factors the matrix in place with partial pivoting (the largest magnitude of each column below the
    /// diagonal); `false` if a pivot is zero or not finite.
    pub(crate) fn factor(&mut self) -> bool {
        let n = self.n;
        for (i, p) in self.perm.iter_mut().enumerate() {
            *p = i;
        }
        let lu = &mut self.lu;
        for c in 0..n {
            let p = (c..n)
                .max_by(|&a, &b| lu[a * n + c].abs().total_cmp(&lu[b * n + c].abs()))
                .unwrap_or(c);
            let pivot = lu[p * n + c];
            if pivot == 0.0 || !pivot.is_finite() {
                return false;
            }
            if p != c {
                for j in 0..n {
                    lu.swap(p * n + j, c * n + j);
                }
                self.perm.swap(p, c);
            }
            for r in c + 1..n {
                let l = lu[r * n + c] / pivot;
                lu[r * n + c] = l;
                for j in c + 1..n {
                    lu[r * n + j] -= l * lu[c * n + j];
                }
            }
        }
        true
    }

    /// Solves A x = b in place (b in `x`) with the factors of the last successful [`Self::factor`].
    pub(crate) fn solve(&mut self, x: &mut [f64]) {
        let n = self.n;
        let lu = &self.lu;
        let b = &mut self.tmp;
        for (r, &p) in self.perm.iter().enumerate() {
            b[r] = x[p];
        }
        for r in 0..n {
            let mut v = b[r];
            for j in 0..r {
                v -= lu[r * n + j] * b[j];
            }
            b[r] = v;
        }
        for r in (0..n).rev() {
            let mut v = b[r];
            for j in r + 1..n {
                v -= lu[r * n + j] * b[j];
            }
            b[r] = v / lu[r * n + r];
        }
        x.copy_from_slice(b);
    }
}
