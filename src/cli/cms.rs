//! `hhc cms modes|reduce|boxbeam`: component mode synthesis over Matrix Market files.
//!
//! - `hhc cms modes --mass M.mtx --stiffness K.mtx [--fixed F.txt] --count N --out freqs.csv`
//! - `hhc cms reduce --method herting|craig-bampton|guyan --mass M.mtx --stiffness K.mtx
//!   --boundary B.txt [--fixed F.txt] --modes N --out DIR` (writes M.mtx, K.mtx, T.mtx, freqs.csv)
//! - `hhc cms boxbeam --out DIR [--mesh NX | NXxNYxNZ] [--outer-dims]`
//!
//! DOF lists: one 0-based index per line (blank lines and lines starting with `#` or `%` are
//! skipped).

use anyhow::Context;
use hhc::cms::boxbeam::{build, remove_dofs, BoxBeamSpec};
use hhc::cms::reduce::check_dofs;
use hhc::cms::{hz, lowest_modes, reduce, rigid_threshold, Csc, EigenOptions, Method};
use hhc::error::bad_input;
use hhc::io::mtx::{read_mtx, write_coordinate, write_dense, MtxMatrix};
use hhc::io::write_atomic;
use std::path::{Path, PathBuf};

#[derive(clap::Subcommand, Debug)]
pub enum CmsCommand {
    /// Lowest natural frequencies of M x'' + K x = 0 (shift-invert block Lanczos).
    Modes(ModesArgs),
    /// Reduce onto boundary DOFs plus modes (Herting, Craig-Bampton or Guyan).
    Reduce(ReduceArgs),
    /// Write the thesis's shell box-beam model (M.mtx, K.mtx, boundary.txt, fixed.txt).
    Boxbeam(BoxbeamArgs),
}

#[derive(clap::Args, Debug)]
pub struct ModesArgs {
    /// Mass matrix (Matrix Market, square symmetric).
    #[arg(long)]
    pub mass: PathBuf,
    /// Stiffness matrix (Matrix Market, square symmetric).
    #[arg(long)]
    pub stiffness: PathBuf,
    /// Fixed DOFs (one 0-based index per line), removed before the solve.
    #[arg(long)]
    pub fixed: Option<PathBuf>,
    /// Number of modes.
    #[arg(long)]
    pub count: usize,
    /// Spectral shift as a frequency (Hz): sigma = -(2 pi shift)^2.
    #[arg(long, default_value_t = 1.0)]
    pub shift_hz: f64,
    /// Output CSV: mode,frequency_hz.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct ReduceArgs {
    /// herting, craig-bampton or guyan.
    #[arg(long)]
    pub method: Method,
    /// Mass matrix (Matrix Market).
    #[arg(long)]
    pub mass: PathBuf,
    /// Stiffness matrix (Matrix Market).
    #[arg(long)]
    pub stiffness: PathBuf,
    /// Boundary DOFs (one 0-based index per line, full-model numbering).
    #[arg(long)]
    pub boundary: PathBuf,
    /// Fixed DOFs removed before the reduction (T has zero rows there).
    #[arg(long)]
    pub fixed: Option<PathBuf>,
    /// Number of modes (fixed-interface for craig-bampton, free-interface for herting; ignored
    /// by guyan).
    #[arg(long, default_value_t = 0)]
    pub modes: usize,
    /// Spectral shift (Hz) of the free-interface eigen solve.
    #[arg(long, default_value_t = 1.0)]
    pub shift_hz: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct BoxbeamArgs {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Mesh: NX (elements across the 1 m width; NX/2 across the height, 10 NX along the length)
    /// or NXxNYxNZ.
    #[arg(long, default_value = "8")]
    pub mesh: String,
    /// Take 1 m x 0.5 m as outer dimensions (mid-surface 0.95 m x 0.45 m).
    #[arg(long)]
    pub outer_dims: bool,
}

pub fn run(c: CmsCommand) -> anyhow::Result<i32> {
    match c {
        CmsCommand::Modes(a) => modes(a),
        CmsCommand::Reduce(a) => reduce_cmd(a),
        CmsCommand::Boxbeam(a) => boxbeam(a),
    }
}

/// Read a square symmetric Matrix Market matrix.
fn read_sym(path: &Path) -> anyhow::Result<Csc> {
    let m = read_mtx(path)?;
    if m.nrows != m.ncols {
        return Err(bad_input(format!(
            "{}: matrix is {} x {}; it must be square",
            path.display(),
            m.nrows,
            m.ncols
        )));
    }
    if let Some(&(i, j, _)) = m.triplets.iter().find(|t| !t.2.is_finite()) {
        return Err(bad_input(format!(
            "{}: entry ({}, {}) is not finite",
            path.display(),
            i + 1,
            j + 1
        )));
    }
    let c = Csc::from_triplets(m.nrows, &m.triplets).map_err(|e| bad_input(e.to_string()))?;
    let (rel, i, j) = c.asymmetry();
    if rel > 1e-8 {
        return Err(bad_input(format!(
            "{}: matrix is not symmetric: entries ({}, {}) = {:e} and ({}, {}) = {:e} (relative \
             difference {rel:.2e} of the largest entry; limit 1e-8)",
            path.display(),
            i + 1,
            j + 1,
            c.get(i, j),
            j + 1,
            i + 1,
            c.get(j, i)
        )));
    }
    Ok(c)
}

fn read_pair(mass: &Path, stiffness: &Path) -> anyhow::Result<(Csc, Csc)> {
    let m = read_sym(mass)?;
    let k = read_sym(stiffness)?;
    if m.n != k.n {
        return Err(bad_input(format!(
            "{} is {} x {} but {} is {} x {}",
            mass.display(),
            m.n,
            m.n,
            stiffness.display(),
            k.n,
            k.n
        )));
    }
    Ok((k, m))
}

/// Read a DOF list and check it against the model size.
fn read_dofs(path: &Path, n: usize) -> anyhow::Result<Vec<usize>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let mut v = Vec::new();
    let mut lines = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let s = line.trim();
        if s.is_empty() || s.starts_with('#') || s.starts_with('%') {
            continue;
        }
        let d: usize = s.parse().map_err(|_| {
            bad_input(format!(
                "{}: line {}: '{s}' is not a 0-based DOF index",
                path.display(),
                ln + 1
            ))
        })?;
        if d >= n {
            return Err(bad_input(format!(
                "{}: line {}: DOF {d} out of range (the model has DOFs 0..{})",
                path.display(),
                ln + 1,
                n - 1
            )));
        }
        v.push(d);
        lines.push(ln + 1);
    }
    if let Err(e) = check_dofs(&v, n, &path.display().to_string()) {
        return Err(bad_input(e.to_string()));
    }
    Ok(v)
}

fn shift(hz_: f64) -> anyhow::Result<f64> {
    if !(hz_ > 0.0 && hz_.is_finite()) {
        return Err(bad_input(format!("--shift-hz {hz_} must be > 0")));
    }
    Ok(-(2.0 * std::f64::consts::PI * hz_).powi(2))
}

fn write_freqs(path: &Path, f: &[f64]) -> anyhow::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "mode,frequency_hz")?;
        for (i, v) in f.iter().enumerate() {
            writeln!(w, "{},{:.10e}", i + 1, v)?;
        }
        Ok(())
    })
}

fn modes(a: ModesArgs) -> anyhow::Result<i32> {
    let (k, m) = read_pair(&a.mass, &a.stiffness)?;
    let fixed = match &a.fixed {
        Some(p) => read_dofs(p, k.n)?,
        None => Vec::new(),
    };
    let (kf, mf, _) = remove_dofs(&k, &m, &fixed);
    if a.count == 0 || a.count > kf.n {
        return Err(bad_input(format!(
            "--count {}: the model has {} free DOFs (1..={})",
            a.count, kf.n, kf.n
        )));
    }
    let mut o = EigenOptions::new(a.count);
    o.shift = shift(a.shift_hz)?;
    let md = lowest_modes(&kf, &mf, &o).map_err(|e| e.into_anyhow())?;
    if let (Some(fp), true) = (&a.fixed, md.lambda[0] < rigid_threshold(&kf, &mf)) {
        return Err(bad_input(format!(
            "K is singular once the fixed DOFs of {} are removed (lowest eigenvalue {:.3e} \
             rad^2/s^2 is a rigid-body mode): the supports do not restrain the structure",
            fp.display(),
            md.lambda[0]
        )));
    }
    write_freqs(&a.out, &md.frequencies_hz())?;
    Ok(0)
}

fn reduce_cmd(a: ReduceArgs) -> anyhow::Result<i32> {
    let (k, m) = read_pair(&a.mass, &a.stiffness)?;
    let n = k.n;
    let boundary = read_dofs(&a.boundary, n)?;
    let fixed = match &a.fixed {
        Some(p) => read_dofs(p, n)?,
        None => Vec::new(),
    };
    if let Some(d) = boundary.iter().find(|d| fixed.contains(d)) {
        return Err(bad_input(format!(
            "DOF {d} is both a boundary and a fixed DOF"
        )));
    }
    if a.method != Method::Guyan && a.modes == 0 {
        return Err(bad_input(
            "--modes must be >= 1 for herting and craig-bampton",
        ));
    }
    let (kf, mf, map) = remove_dofs(&k, &m, &fixed);
    let bnew: Vec<usize> = boundary
        .iter()
        .map(|&d| map[d].expect("not fixed"))
        .collect();
    let mut o = EigenOptions::new(a.modes.max(1));
    o.shift = shift(a.shift_hz)?;
    let red = reduce(&kf, &mf, &bnew, a.method, a.modes, &o).map_err(|e| e.into_anyhow())?;
    let freqs = red
        .modes_free(red.mass.nrows())
        .map_err(|e| e.into_anyhow())
        .context("modes of the reduced model")?;
    super::create_out_dir(&a.out)?;
    let note = format!(
        "{:?} reduction: {} boundary DOFs then {} modal coordinates",
        a.method,
        red.n_boundary(),
        red.n_modal()
    );
    write_dense(&a.out.join("M.mtx"), &red.mass, &note)?;
    write_dense(&a.out.join("K.mtx"), &red.stiffness, &note)?;
    // T in the input numbering (zero rows at fixed DOFs)
    let mut trip = Vec::new();
    for (old, new) in map.iter().enumerate() {
        if let Some(r) = new {
            for c in 0..red.t.ncols() {
                let v = red.t[(*r, c)];
                if v != 0.0 {
                    trip.push((old, c, v));
                }
            }
        }
    }
    let tm = MtxMatrix {
        nrows: n,
        ncols: red.t.ncols(),
        triplets: trip,
        sparse: true,
    };
    write_coordinate(
        &a.out.join("T.mtx"),
        &tm,
        false,
        &format!("x = T x_hat; {note}"),
    )?;
    let f: Vec<f64> = freqs.lambda.iter().map(|&l| hz(l)).collect();
    write_freqs(&a.out.join("freqs.csv"), &f)?;
    Ok(0)
}

fn parse_mesh(s: &str) -> anyhow::Result<(usize, usize, usize)> {
    let bad = || {
        bad_input(format!(
            "--mesh '{s}': give NX (2..=64) or NXxNYxNZ (each 1..=1000)"
        ))
    };
    let parts: Vec<&str> = s.split('x').collect();
    let nums: Vec<usize> = parts
        .iter()
        .map(|p| p.trim().parse::<usize>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    match nums.as_slice() {
        [nx] if (2..=64).contains(nx) => Ok((*nx, (*nx / 2).max(1), 10 * nx)),
        [nx, ny, nz] if [*nx, *ny, *nz].iter().all(|v| (1..=1000).contains(v)) => {
            Ok((*nx, *ny, *nz))
        }
        _ => Err(bad()),
    }
}

fn write_list(path: &Path, v: &[usize]) -> anyhow::Result<()> {
    write_atomic(path, |w| {
        for d in v {
            writeln!(w, "{d}")?;
        }
        Ok(())
    })
}

fn boxbeam(a: BoxbeamArgs) -> anyhow::Result<i32> {
    let (nx, ny, nz) = parse_mesh(&a.mesh)?;
    let mut spec = BoxBeamSpec::thesis(nx);
    spec.ny = ny;
    spec.nz = nz;
    spec.outer_dims = a.outer_dims;
    let bb = build(&spec).map_err(|e| e.into_anyhow())?;
    super::create_out_dir(&a.out)?;
    let note =
        format!("hhc box beam {nx}x{ny}x{nz}, 6 DOFs per node (ux uy uz rx ry rz), SI units");
    for (name, mat) in [("K.mtx", &bb.k), ("M.mtx", &bb.m)] {
        let mm = MtxMatrix {
            nrows: mat.n,
            ncols: mat.n,
            triplets: mat.triplets(),
            sparse: true,
        };
        write_coordinate(&a.out.join(name), &mm, true, &note)?;
    }
    write_list(&a.out.join("boundary.txt"), &bb.boundary)?;
    write_list(&a.out.join("fixed.txt"), &bb.fixed)?;
    println!(
        "box beam {nx}x{ny}x{nz}: {} DOFs ({} free), boundary = load node DOFs {}..{}",
        bb.ndof(),
        bb.ndof() - bb.fixed.len(),
        bb.boundary[0],
        bb.boundary[5]
    );
    Ok(0)
}
