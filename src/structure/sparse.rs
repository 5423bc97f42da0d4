//! Square sparse matrices of the solvers: [`Triplets`] (assembly by triplets, duplicates summed)
//! and their LU solve with faer, the symbolic factorization cached across Newton iterations and
//! steps ([`LuCache`]).

use super::StructureError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat, Triplet};
use faer::Mat;
use faer::Par;
use nalgebra::DMatrix;

/// Square sparse matrix under construction (triplets; duplicates are summed).
#[derive(Debug, Default, Clone)]
pub struct Triplets {
    /// Size.
    pub n: usize,
    /// Entries.
    pub t: Vec<Triplet<usize, usize, f64>>,
}

impl Triplets {
    /// Empty n x n.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            t: Vec::with_capacity(64 * n),
        }
    }
    /// Add `v` at (i, j) (zeros are kept, so that the pattern is the same at every iteration).
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        self.t.push(Triplet::new(i, j, v));
    }
    /// Add an element block (6n x 6n) scattered to its nodes.
    pub fn add_block(&mut self, nodes: &[usize], m: &DMatrix<f64>, scale: f64) {
        for (a, &ia) in nodes.iter().enumerate() {
            for (b, &ib) in nodes.iter().enumerate() {
                for i in 0..6 {
                    for j in 0..6 {
                        self.add(6 * ia + i, 6 * ib + j, scale * m[(6 * a + i, 6 * b + j)]);
                    }
                }
            }
        }
    }
    /// Dense copy.
    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut d = DMatrix::zeros(self.n, self.n);
        for e in &self.t {
            d[(e.row, e.col)] += e.val;
        }
        d
    }
    /// Solve `A x = b` with faer's sparse LU (partial pivoting).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, StructureError> {
        self.solve_cached(b, &mut LuCache::default())
    }

    /// As [`Triplets::solve`], reusing the symbolic structure and the symbolic LU factorization
    /// (COLAMD ordering, supernodal) of `cache` when the entries' pattern (in order) is the one it
    /// was built for.
    pub fn solve_cached(&self, b: &[f64], cache: &mut LuCache) -> Result<Vec<f64>, StructureError> {
        let same = cache.sym.is_some()
            && cache.key.len() == self.t.len()
            && cache.n == self.n
            && cache
                .key
                .iter()
                .zip(&self.t)
                .all(|(k, t)| k.row == t.row && k.col == t.col);
        let fail = |what: &str, e: String| StructureError::Singular(format!("{what}: {e}"));
        if !same {
            let key: Vec<Pair<usize, usize>> =
                self.t.iter().map(|t| Pair::new(t.row, t.col)).collect();
            let (sym, argsort) =
                SymbolicSparseColMat::<usize>::try_new_from_indices(self.n, self.n, &key)
                    .map_err(|e| fail("building the sparse matrix", format!("{e:?}")))?;
            let params = LuSymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold(cache_threshold()),
                ..Default::default()
            };
            let slu = factorize_symbolic_lu(sym.as_ref(), params)
                .map_err(|e| fail("symbolic LU", format!("{e:?}")))?;
            let req = slu
                .factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default())
                .or(slu.solve_in_place_scratch::<f64>(1, Par::Seq));
            cache.key = key;
            cache.n = self.n;
            cache.scratch = MemBuffer::new(req);
            cache.numeric = NumericLu::new();
            cache.sym = Some((sym, argsort, slu));
        }
        let (sym, argsort, slu) = cache.sym.as_ref().expect("built above");
        cache.vals.clear();
        cache.vals.extend(self.t.iter().map(|t| t.val));
        let a = SparseColMat::<usize, f64>::new_from_argsort(sym.clone(), argsort, &cache.vals)
            .map_err(|e| fail("filling the sparse matrix", format!("{e:?}")))?;
        let stack = MemStack::new(&mut cache.scratch);
        let lu = slu
            .factorize_numeric_lu(
                &mut cache.numeric,
                a.as_ref(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(|e| fail("sparse LU", format!("{e:?}")))?;
        let mut x = Mat::<f64>::from_fn(self.n, 1, |i, _| b[i]);
        let stack = MemStack::new(&mut cache.scratch);
        lu.solve_in_place_with_conj(faer::Conj::No, x.as_mut(), Par::Seq, stack);
        let out: Vec<f64> = (0..self.n).map(|i| x[(i, 0)]).collect();
        if out.iter().any(|v| !v.is_finite()) {
            return Err(StructureError::Singular(
                "the LU solution is not finite (a node without mass or stiffness, or redundant constraints?)".into(),
            ));
        }
        Ok(out)
    }
}

/// Symbolic structure and symbolic LU of a sparse matrix pattern, reused across Newton
/// iterations and steps.
pub struct LuCache {
    n: usize,
    key: Vec<Pair<usize, usize>>,
    vals: Vec<f64>,
    scratch: MemBuffer,
    numeric: NumericLu<usize, f64>,
    sym: Option<(
        SymbolicSparseColMat<usize>,
        Argsort<usize>,
        SymbolicLu<usize>,
    )>,
}

impl Default for LuCache {
    fn default() -> Self {
        Self {
            n: 0,
            key: Vec::new(),
            vals: Vec::new(),
            scratch: MemBuffer::new(faer::dyn_stack::StackReq::empty()),
            numeric: NumericLu::new(),
            sym: None,
        }
    }
}

impl Clone for LuCache {
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// Supernodal threshold of the sparse LU (`HHC_SPARSE_LU=simplicial|supernodal|auto`, default
/// supernodal, which is the fastest on beam models).
fn cache_threshold() -> f64 {
    match std::env::var("HHC_SPARSE_LU").as_deref() {
        Ok("simplicial") => SupernodalThreshold::FORCE_SIMPLICIAL.0,
        Ok("auto") => SupernodalThreshold::AUTO.0,
        _ => SupernodalThreshold::FORCE_SUPERNODAL.0,
    }
}

impl std::fmt::Debug for LuCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "LuCache {{ n: {}, nnz entries: {} }}",
            self.n,
            self.key.len()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sparse_solve_sums_duplicates() {
        let mut t = Triplets::new(2);
        t.add(0, 0, 1.0);
        t.add(0, 0, 1.0);
        t.add(1, 1, 4.0);
        t.add(0, 1, 1.0);
        let x = t.solve(&[3.0, 8.0]).unwrap();
        assert!((x[0] - 0.5).abs() < 1e-14 && (x[1] - 2.0).abs() < 1e-14);
    }
}
