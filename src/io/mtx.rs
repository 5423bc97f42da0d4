//! Matrix Market (`.mtx`) input and output, as written by scipy.io.mmwrite, MATLAB's mmwrite,
//! ANSYS `*SMAT ... *EXPORT,MMF` and Nastran DMAP exports.
//!
//! Reads `array` (dense, column-major) and `coordinate` (sparse triplets, 1-based) files with field
//! `real`, `integer` or `pattern` (entries = 1) and symmetry `general`, `symmetric` or
//! `skew-symmetric` (the stored triangle is mirrored). Writes `array real general` with 17
//! significant digits (round-trips f64 exactly) and `coordinate real general|symmetric`.
//! Reference: Boisvert, Pozo, Remington, *The Matrix Market Exchange Formats: Initial Design*,
//! NISTIR 5935, 1996.

use crate::error::InputError;
use nalgebra::DMatrix;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;

/// A matrix read from a Matrix Market file: its shape and its entries as triplets
/// (0-based row, 0-based column, value), symmetric storage already expanded.
/// Duplicate triplets are kept (they add, as in every sparse assembly).
#[derive(Debug, Clone, PartialEq)]
pub struct MtxMatrix {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// Entries (row, column, value), 0-based.
    pub triplets: Vec<(usize, usize, f64)>,
    /// True when the file was in `coordinate` (sparse) format.
    pub sparse: bool,
}

impl MtxMatrix {
    /// Dense copy (duplicates summed).
    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.nrows, self.ncols);
        for &(i, j, v) in &self.triplets {
            m[(i, j)] += v;
        }
        m
    }

    /// Triplets of a dense matrix (all entries, zeros included only where `keep_zeros`).
    pub fn from_dense(m: &DMatrix<f64>, keep_zeros: bool) -> Self {
        let mut triplets = Vec::new();
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                let v = m[(i, j)];
                if keep_zeros || v != 0.0 {
                    triplets.push((i, j, v));
                }
            }
        }
        Self {
            nrows: m.nrows(),
            ncols: m.ncols(),
            triplets,
            sparse: !keep_zeros,
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Symmetry {
    General,
    Symmetric,
    Skew,
}

impl Symmetry {
    /// Push entry `(i, j) = v` (0-based) and, off the diagonal, the mirrored entry this symmetry
    /// implies.
    fn push(self, triplets: &mut Vec<(usize, usize, f64)>, i: usize, j: usize, v: f64) {
        triplets.push((i, j, v));
        if i != j {
            match self {
                Symmetry::General => {}
                Symmetry::Symmetric => triplets.push((j, i, v)),
                Symmetry::Skew => triplets.push((j, i, -v)),
            }
        }
    }
}

/// Read a Matrix Market file. Errors are [`InputError`]s naming the file and the line.
pub fn read_mtx(path: &Path) -> Result<MtxMatrix, InputError> {
    let label = path.display().to_string();
    let file =
        std::fs::File::open(path).map_err(|e| InputError(format!("{label}: cannot open: {e}")))?;
    read_mtx_from(BufReader::new(file), &label)
}

/// The reduced model of a folder written by `hhc cms reduce`: its `M.mtx` and `K.mtx` as dense
/// matrices `(mass, stiffness)`, checked square and of the same size. The one reader of a
/// super-element folder (the multibody TOML's `[[superelement]]` and the rotor file's
/// `[fuselage]`); errors name the file.
pub fn read_reduced_folder(dir: &Path) -> Result<(DMatrix<f64>, DMatrix<f64>), InputError> {
    if !dir.is_dir() {
        return Err(InputError(format!(
            "{}: not a folder (expected M.mtx and K.mtx from `hhc cms reduce`)",
            dir.display()
        )));
    }
    let m = read_mtx(&dir.join("M.mtx"))?.to_dense();
    let k = read_mtx(&dir.join("K.mtx"))?.to_dense();
    if m.nrows() != m.ncols() || m.shape() != k.shape() {
        return Err(InputError(format!(
            "{}: M.mtx is {} x {} and K.mtx is {} x {} (both must be the same square size)",
            dir.display(),
            m.nrows(),
            m.ncols(),
            k.nrows(),
            k.ncols()
        )));
    }
    Ok((m, k))
}

/// Read Matrix Market text from any buffered reader; `label` names the source in messages.
pub fn read_mtx_from<R: BufRead>(reader: R, label: &str) -> Result<MtxMatrix, InputError> {
    let err = |line: usize, msg: String| InputError(format!("{label}: line {line}: {msg}"));
    let mut lines = reader.lines().enumerate().map(|(k, l)| (k + 1, l));
    let (_, banner) = lines.next().ok_or_else(|| {
        InputError(format!(
            "{label}: empty file (expected a %%MatrixMarket banner)"
        ))
    })?;
    let banner = banner.map_err(|e| err(1, format!("cannot read: {e}")))?;
    let words: Vec<String> = banner
        .split_whitespace()
        .map(|w| w.to_lowercase())
        .collect();
    if words.len() != 5 || words[0] != "%%matrixmarket" || words[1] != "matrix" {
        return Err(err(
            1,
            format!("expected '%%MatrixMarket matrix <array|coordinate> <field> <symmetry>', found '{banner}'"),
        ));
    }
    let sparse = match words[2].as_str() {
        "array" => false,
        "coordinate" => true,
        other => {
            return Err(err(
                1,
                format!("unknown format '{other}' (array or coordinate)"),
            ))
        }
    };
    let pattern = match words[3].as_str() {
        "real" | "integer" | "double" => false,
        "pattern" if sparse => true,
        other => {
            return Err(err(
                1,
                format!("unsupported field '{other}' (real, integer or pattern)"),
            ))
        }
    };
    let sym = match words[4].as_str() {
        "general" => Symmetry::General,
        "symmetric" => Symmetry::Symmetric,
        "skew-symmetric" => Symmetry::Skew,
        other => {
            return Err(err(
                1,
                format!("unsupported symmetry '{other}' (general, symmetric or skew-symmetric)"),
            ))
        }
    };
    // Data lines: skip comments and blanks.
    let mut data = lines.filter_map(|(k, l)| match l {
        Ok(s) => {
            let t = s.trim().to_string();
            if t.is_empty() || t.starts_with('%') {
                None
            } else {
                Some(Ok((k, t)))
            }
        }
        Err(e) => Some(Err(err(k, format!("cannot read: {e}")))),
    });
    let (size_line, size) = data
        .next()
        .ok_or_else(|| InputError(format!("{label}: missing the size line")))??;
    let dims: Vec<usize> = size
        .split_whitespace()
        .map(|w| w.parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            err(
                size_line,
                format!("size line '{size}' is not a list of integers"),
            )
        })?;
    let parse_val = |line: usize, w: &str| -> Result<f64, InputError> {
        let v: f64 = w
            .parse()
            .map_err(|_| err(line, format!("'{w}' is not a number")))?;
        if !v.is_finite() {
            return Err(err(line, format!("value {w} is not finite")));
        }
        Ok(v)
    };
    let mut triplets = Vec::new();
    let (nrows, ncols);
    if sparse {
        if dims.len() != 3 {
            return Err(err(
                size_line,
                "coordinate size line needs 'rows cols entries'".into(),
            ));
        }
        (nrows, ncols) = (dims[0], dims[1]);
        let nnz = dims[2];
        triplets.reserve(nnz * if sym == Symmetry::General { 1 } else { 2 });
        let mut count = 0usize;
        for item in data {
            let (line, text) = item?;
            let w: Vec<&str> = text.split_whitespace().collect();
            let need = if pattern { 2 } else { 3 };
            if w.len() < need {
                return Err(err(
                    line,
                    format!(
                        "expected {need} fields 'row col{}'",
                        if pattern { "" } else { " value" }
                    ),
                ));
            }
            let i: usize = w[0]
                .parse()
                .map_err(|_| err(line, format!("row index '{}' is not an integer", w[0])))?;
            let j: usize = w[1]
                .parse()
                .map_err(|_| err(line, format!("column index '{}' is not an integer", w[1])))?;
            if i == 0 || i > nrows || j == 0 || j > ncols {
                return Err(err(line, format!("index ({i}, {j}) outside the {nrows} x {ncols} matrix (indices are 1-based)")));
            }
            let v = if pattern { 1.0 } else { parse_val(line, w[2])? };
            sym.push(&mut triplets, i - 1, j - 1, v);
            count += 1;
        }
        if count != nnz {
            return Err(InputError(format!(
                "{label}: size line announces {nnz} entries, file has {count}"
            )));
        }
    } else {
        if dims.len() != 2 {
            return Err(err(size_line, "array size line needs 'rows cols'".into()));
        }
        (nrows, ncols) = (dims[0], dims[1]);
        if sym != Symmetry::General && nrows != ncols {
            return Err(err(size_line, "a symmetric array must be square".into()));
        }
        // Column-major; symmetric: lower triangle incl. diagonal; skew: strictly lower.
        let mut positions = Vec::new();
        for j in 0..ncols {
            let start = match sym {
                Symmetry::General => 0,
                Symmetry::Symmetric => j,
                Symmetry::Skew => j + 1,
            };
            for i in start..nrows {
                positions.push((i, j));
            }
        }
        let mut k = 0usize;
        for item in data {
            let (line, text) = item?;
            for w in text.split_whitespace() {
                if k >= positions.len() {
                    return Err(err(
                        line,
                        format!("more values than the {} expected", positions.len()),
                    ));
                }
                let v = parse_val(line, w)?;
                let (i, j) = positions[k];
                sym.push(&mut triplets, i, j, v);
                k += 1;
            }
        }
        if k != positions.len() {
            return Err(InputError(format!(
                "{label}: expected {} values, found {k}",
                positions.len()
            )));
        }
    }
    Ok(MtxMatrix {
        nrows,
        ncols,
        triplets,
        sparse,
    })
}

/// Write a dense matrix as `array real general` (column-major, 17 significant digits).
pub fn write_dense_to(w: &mut dyn Write, m: &DMatrix<f64>, comment: &str) -> std::io::Result<()> {
    writeln!(w, "%%MatrixMarket matrix array real general")?;
    for line in comment.lines() {
        writeln!(w, "% {line}")?;
    }
    writeln!(w, "{} {}", m.nrows(), m.ncols())?;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            writeln!(w, "{:.16e}", m[(i, j)])?;
        }
    }
    Ok(())
}

/// Write a dense matrix atomically to `path` as `array real general`.
pub fn write_dense(path: &Path, m: &DMatrix<f64>, comment: &str) -> anyhow::Result<()> {
    crate::io::write_atomic(path, |w| Ok(write_dense_to(w, m, comment)?))
}

/// Write sparse triplets as `coordinate real general` (or `symmetric`, in which case only
/// entries with row >= column are written; the caller guarantees symmetry).
pub fn write_coordinate_to(
    w: &mut dyn Write,
    m: &MtxMatrix,
    symmetric: bool,
    comment: &str,
) -> std::io::Result<()> {
    let keep: Vec<&(usize, usize, f64)> = m
        .triplets
        .iter()
        .filter(|(i, j, _)| !symmetric || i >= j)
        .collect();
    writeln!(
        w,
        "%%MatrixMarket matrix coordinate real {}",
        if symmetric { "symmetric" } else { "general" }
    )?;
    for line in comment.lines() {
        writeln!(w, "% {line}")?;
    }
    writeln!(w, "{} {} {}", m.nrows, m.ncols, keep.len())?;
    for (i, j, v) in keep {
        writeln!(w, "{} {} {:.16e}", i + 1, j + 1, v)?;
    }
    Ok(())
}

/// Write sparse triplets atomically to `path` (see [`write_coordinate_to`]).
pub fn write_coordinate(
    path: &Path,
    m: &MtxMatrix,
    symmetric: bool,
    comment: &str,
) -> anyhow::Result<()> {
    crate::io::write_atomic(path, |w| Ok(write_coordinate_to(w, m, symmetric, comment)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_round_trip_is_exact() {
        let m = DMatrix::from_fn(3, 2, |i, j| (i as f64 + 1.0) / 7.0 - (j as f64) * 1e-300);
        let mut buf = Vec::new();
        write_dense_to(&mut buf, &m, "test").unwrap();
        let r = read_mtx_from(buf.as_slice(), "buf").unwrap();
        assert_eq!(r.to_dense(), m);
    }

    #[test]
    fn symmetric_coordinate_is_expanded() {
        let text =
            "%%MatrixMarket matrix coordinate real symmetric\n% c\n2 2 2\n1 1 4.0\n2 1 -1.5\n";
        let m = read_mtx_from(text.as_bytes(), "s").unwrap().to_dense();
        assert_eq!(m[(0, 1)], -1.5);
        assert_eq!(m[(1, 0)], -1.5);
        assert_eq!(m[(1, 1)], 0.0);
    }

    #[test]
    fn symmetric_array_reads_lower_triangle() {
        let text = "%%MatrixMarket matrix array real symmetric\n2 2\n1\n2\n3\n";
        let m = read_mtx_from(text.as_bytes(), "a").unwrap().to_dense();
        assert_eq!(m, DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 3.0]));
    }

    #[test]
    fn bad_files_name_the_line() {
        let e = read_mtx_from(
            "%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1.0\n".as_bytes(),
            "f",
        )
        .unwrap_err();
        assert!(e.0.contains("line 3") && e.0.contains("outside"), "{}", e.0);
        let e = read_mtx_from(
            "%%MatrixMarket matrix array real general\n2 1\n1\nnan\n".as_bytes(),
            "f",
        )
        .unwrap_err();
        assert!(e.0.contains("line 4"), "{}", e.0);
        let e = read_mtx_from("hello\n".as_bytes(), "f").unwrap_err();
        assert!(e.0.contains("line 1"), "{}", e.0);
        let e = read_mtx_from(
            "%%MatrixMarket matrix array real general\n2 2\n1\n2\n".as_bytes(),
            "f",
        )
        .unwrap_err();
        assert!(e.0.contains("expected 4 values"), "{}", e.0);
    }
}
