//! `hhc ctrl care|dare|lyap|dlyap|hsvd|balred|gen`: the control toolbox over Matrix Market files.
//!
//! Matrices are read as `array` or `coordinate` Matrix Market; results are written as
//! `array real general` with 17 significant digits. A system folder holds `A.mtx B.mtx C.mtx`
//! and optionally `D.mtx` (absent = zero). Bad input (unreadable file, NaN, shape mismatch,
//! non-square, Q or R not symmetric within 1e-12 relative, singular R for care) exits 2 naming
//! the matrix and the problem; no stabilising solution or no convergence exits 1.

use hhc::control::{
    balred, care, check_shape, check_square, check_symmetric, dare, dlyap, hsvd, lyap,
    BalredMethod, ControlError, StateSpace,
};
use hhc::error::bad_input;
use hhc::io::mtx::{read_mtx, write_dense};
use hhc::io::write_atomic;
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

#[derive(clap::Subcommand, Debug)]
pub enum CtrlCommand {
    /// Continuous Riccati A'X + XA - (XB + S) R^-1 (B'X + S') + Q = 0 (stabilising X).
    Care(RiccatiArgs),
    /// Discrete Riccati A'XA - X - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q = 0.
    Dare(RiccatiArgs),
    /// Continuous Lyapunov A X + X A' + Q = 0.
    Lyap(LyapArgs),
    /// Discrete Lyapunov A X A' - X + Q = 0.
    Dlyap(LyapArgs),
    /// Hankel singular values of a system folder (CSV column `hsv`; inf = unstable mode).
    Hsvd(HsvdArgs),
    /// Balanced reduction of a system folder to `--order` states.
    Balred(BalredArgs),
    /// Write the seeded benchmark problem of order N (A B C D Q R) to a folder.
    Gen(GenArgs),
}

#[derive(clap::Args, Debug)]
pub struct RiccatiArgs {
    /// State matrix A (n x n).
    #[arg(long)]
    pub a: PathBuf,
    /// Input matrix B (n x m).
    #[arg(long)]
    pub b: PathBuf,
    /// State weight Q (n x n, symmetric).
    #[arg(long)]
    pub q: PathBuf,
    /// Input weight R (m x m, symmetric).
    #[arg(long)]
    pub r: PathBuf,
    /// Cross weight S (n x m).
    #[arg(long)]
    pub s: Option<PathBuf>,
    /// Output X (n x n).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct LyapArgs {
    /// A (n x n).
    #[arg(long)]
    pub a: PathBuf,
    /// Q (n x n).
    #[arg(long)]
    pub q: PathBuf,
    /// Output X (n x n).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct HsvdArgs {
    /// System folder with A.mtx B.mtx C.mtx [D.mtx].
    #[arg(long)]
    pub sys: PathBuf,
    /// Sample time in s (discrete system); absent = continuous.
    #[arg(long)]
    pub dt: Option<f64>,
    /// Output CSV (column `hsv`).
    #[arg(long)]
    pub out: PathBuf,
    /// Also plot log10 of the values against their index (SVG) here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Balanced truncation.
    Truncate,
    /// Singular perturbation (DC gain kept).
    Matchdc,
}

#[derive(clap::Args, Debug)]
pub struct BalredArgs {
    /// System folder with A.mtx B.mtx C.mtx [D.mtx].
    #[arg(long)]
    pub sys: PathBuf,
    /// Sample time in s (discrete system); absent = continuous.
    #[arg(long)]
    pub dt: Option<f64>,
    /// Reduced order (states).
    #[arg(long)]
    pub order: usize,
    /// Reduction method.
    #[arg(long, value_enum, default_value_t = Method::Truncate)]
    pub method: Method,
    /// Output folder (A.mtx B.mtx C.mtx D.mtx hsv.csv hsv.svg).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct GenArgs {
    /// Order n.
    #[arg(long)]
    pub n: usize,
    /// RNG seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Shift A to a spectral abscissa <= -0.05 (the stable model of the balred benchmark).
    #[arg(long)]
    pub stable: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(c: CtrlCommand) -> anyhow::Result<i32> {
    match c {
        CtrlCommand::Care(a) => riccati(a, false),
        CtrlCommand::Dare(a) => riccati(a, true),
        CtrlCommand::Lyap(a) => lyapunov(a, false),
        CtrlCommand::Dlyap(a) => lyapunov(a, true),
        CtrlCommand::Hsvd(a) => run_hsvd(a),
        CtrlCommand::Balred(a) => run_balred(a),
        CtrlCommand::Gen(a) => gen(a),
    }
}

/// Read a matrix; the label `NAME (path)` names it in every later message.
fn read(name: &str, path: &Path) -> anyhow::Result<(DMatrix<f64>, String)> {
    let m = read_mtx(path).map_err(|e| bad_input(format!("{name}: {e}")))?;
    Ok((m.to_dense(), format!("{name} ({})", path.display())))
}

/// Map a toolbox error: input problems (shape, NaN, asymmetry, singular R) exit 2.
fn ctrl_err(e: ControlError) -> anyhow::Error {
    if e.is_input() || matches!(e, ControlError::SingularR(_)) {
        bad_input(e.to_string())
    } else {
        anyhow::Error::new(e)
    }
}

fn input<T>(r: Result<T, ControlError>) -> anyhow::Result<T> {
    r.map_err(|e| bad_input(e.to_string()))
}

fn riccati(a: RiccatiArgs, discrete: bool) -> anyhow::Result<i32> {
    let (am, an) = read("A", &a.a)?;
    let (bm, bn) = read("B", &a.b)?;
    let (qm, qn) = read("Q", &a.q)?;
    let (rm, rn) = read("R", &a.r)?;
    let n = input(check_square(&an, &am))?;
    input(check_shape(&bn, &bm, n, bm.ncols()))?;
    let m = bm.ncols();
    input(check_shape(&qn, &qm, n, n))?;
    input(check_shape(&rn, &rm, m, m))?;
    input(check_symmetric(&qn, &qm))?;
    input(check_symmetric(&rn, &rm))?;
    let sm = match &a.s {
        Some(p) => {
            let (sm, sn) = read("S", p)?;
            input(check_shape(&sn, &sm, n, m))?;
            Some(sm)
        }
        None => None,
    };
    let solve = if discrete { dare } else { care };
    let (x, eig, _k) = solve(&am, &bm, &qm, &rm, sm.as_ref()).map_err(ctrl_err)?;
    let what = if discrete { "dare" } else { "care" };
    write_dense(
        &a.out,
        &x,
        &format!("hhc ctrl {what}: stabilizing solution X"),
    )?;
    println!("closed-loop eigenvalues (re, im):");
    for z in &eig {
        println!("{:.16e},{:.16e}", z.re, z.im);
    }
    eprintln!("X ({n} x {n}) -> {}", a.out.display());
    Ok(0)
}

fn lyapunov(a: LyapArgs, discrete: bool) -> anyhow::Result<i32> {
    let (am, an) = read("A", &a.a)?;
    let (qm, qn) = read("Q", &a.q)?;
    let n = input(check_square(&an, &am))?;
    input(check_shape(&qn, &qm, n, n))?;
    let x = if discrete {
        dlyap(&am, &qm)
    } else {
        lyap(&am, &qm)
    }
    .map_err(ctrl_err)?;
    write_dense(&a.out, &x, "hhc ctrl lyap/dlyap: solution X")?;
    eprintln!("X ({n} x {n}) -> {}", a.out.display());
    Ok(0)
}

fn read_sys(dir: &Path, dt: Option<f64>) -> anyhow::Result<StateSpace> {
    if !dir.is_dir() {
        return Err(bad_input(format!(
            "{}: not a folder (a system folder holds A.mtx B.mtx C.mtx [D.mtx])",
            dir.display()
        )));
    }
    let (a, an) = read("A", &dir.join("A.mtx"))?;
    let (b, bn) = read("B", &dir.join("B.mtx"))?;
    let (c, cn) = read("C", &dir.join("C.mtx"))?;
    let n = input(check_square(&an, &a))?;
    input(check_shape(&bn, &b, n, b.ncols()))?;
    input(check_shape(&cn, &c, c.nrows(), n))?;
    let dpath = dir.join("D.mtx");
    let d = if dpath.exists() {
        let (d, dn) = read("D", &dpath)?;
        input(check_shape(&dn, &d, c.nrows(), b.ncols()))?;
        d
    } else {
        DMatrix::zeros(c.nrows(), b.ncols())
    };
    if let Some(t) = dt {
        if !(t.is_finite() && t > 0.0) {
            return Err(bad_input(format!(
                "--dt {t}: the sample time must be > 0 s"
            )));
        }
    }
    input(StateSpace::new(a, b, c, d, dt))
}

fn write_hsv(path: &Path, hsv: &[f64]) -> anyhow::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "hsv")?;
        for v in hsv {
            if v.is_infinite() {
                writeln!(w, "inf")?;
            } else {
                writeln!(w, "{v:.16e}")?;
            }
        }
        Ok(())
    })
}

fn run_hsvd(a: HsvdArgs) -> anyhow::Result<i32> {
    super::check_plot_path(a.plot.as_deref(), &a.out)?;
    let sys = read_sys(&a.sys, a.dt)?;
    let h = hsvd(&sys).map_err(ctrl_err)?;
    write_hsv(&a.out, &h)?;
    eprintln!("{} Hankel singular values -> {}", h.len(), a.out.display());
    if let Some(p) = &a.plot {
        hhc::report::svg::write(&[hhc::report::control::hsv_panel(&h, None)], p)?;
        eprintln!("plot -> {}", p.display());
    }
    Ok(0)
}

fn run_balred(a: BalredArgs) -> anyhow::Result<i32> {
    let sys = read_sys(&a.sys, a.dt)?;
    if a.order > sys.nstates() {
        return Err(bad_input(format!(
            "--order {}: exceeds the {} states of the system",
            a.order,
            sys.nstates()
        )));
    }
    let method = match a.method {
        Method::Truncate => BalredMethod::Truncate,
        Method::Matchdc => BalredMethod::MatchDc,
    };
    let red = balred(&sys, a.order, method).map_err(|e| match e {
        ControlError::Invalid(msg) => bad_input(msg),
        other => ctrl_err(other),
    })?;
    super::create_out_dir(&a.out)?;
    let note = format!(
        "hhc ctrl balred --order {} --method {:?}; a-priori bound ||G - Gr||_inf <= {:.6e}",
        a.order, a.method, red.bound
    );
    for (name, m) in [
        ("A", &red.sys.a),
        ("B", &red.sys.b),
        ("C", &red.sys.c),
        ("D", &red.sys.d),
    ] {
        write_dense(&a.out.join(format!("{name}.mtx")), m, &note)?;
    }
    write_hsv(&a.out.join("hsv.csv"), &red.hsv)?;
    hhc::report::svg::write(
        &[hhc::report::control::hsv_panel(&red.hsv, Some(a.order))],
        &a.out.join("hsv.svg"),
    )?;
    println!("error_bound,{:.16e}", red.bound);
    eprintln!(
        "{} -> {} states -> {}",
        sys.nstates(),
        red.sys.nstates(),
        a.out.display()
    );
    Ok(0)
}

fn gen(a: GenArgs) -> anyhow::Result<i32> {
    if a.n == 0 {
        return Err(bad_input("--n 0: the order must be >= 1"));
    }
    let (mut sys, q, r) = hhc::control::verify::bench_problem(a.n, a.seed);
    if a.stable {
        sys = hhc::control::verify::bench_problem_stable(a.n, a.seed);
    }
    super::create_out_dir(&a.out)?;
    let note = format!(
        "hhc ctrl gen --n {} --seed {}{}",
        a.n,
        a.seed,
        if a.stable { " --stable" } else { "" }
    );
    for (name, m) in [
        ("A", &sys.a),
        ("B", &sys.b),
        ("C", &sys.c),
        ("D", &sys.d),
        ("Q", &q),
        ("R", &r),
    ] {
        write_dense(&a.out.join(format!("{name}.mtx")), m, &note)?;
    }
    eprintln!("benchmark problem n = {} -> {}", a.n, a.out.display());
    Ok(0)
}
