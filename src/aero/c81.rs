//! C81 airfoil tables: reader and writer.
//!
//! The C81 format (Boeing/US Army C81 rotor code, used by CAMRAD, MBDyn, DUST, RCAS) is fixed
//! width:
//! ```text
//! line 1      A30,6I2   title, then NML NAL NMD NAD NMM NAM (Mach and alpha counts of the
//!                       lift, drag and moment blocks)
//! block       7X,9F7.0  the NML Mach numbers, continued on further 7X,9F7.0 lines past nine
//!             10F7.0 / (7X,9F7.0)   one row per alpha: alpha (deg), then one coefficient per
//!                       Mach number, continued on lines that start with 7 blanks
//! ```
//! in the order lift, drag, moment (quarter-chord pitching moment, nose up positive). Errors
//! name the file, the line and the field (columns, 1-based).

use super::airfoil::{AirfoilTable, Table2};
use super::AeroError;
use std::fmt::Write as _;

const W: usize = 7;

struct Lines<'a> {
    label: &'a str,
    lines: Vec<&'a str>,
    pos: usize,
}

impl<'a> Lines<'a> {
    fn next(&mut self, what: &str) -> Result<(usize, &'a str), AeroError> {
        if self.pos >= self.lines.len() {
            return Err(AeroError::Input(format!(
                "{}: line {}: unexpected end of file, expected {what}",
                self.label,
                self.pos + 1
            )));
        }
        self.pos += 1;
        Ok((self.pos, self.lines[self.pos - 1]))
    }
}

fn field(
    label: &str,
    lineno: usize,
    line: &str,
    start: usize,
    what: &str,
) -> Result<f64, AeroError> {
    let end = start + W;
    let err = |m: String| {
        AeroError::Input(format!(
            "{label}: line {lineno}, columns {}-{end} ({what}): {m}",
            start + 1
        ))
    };
    if !line.is_ascii() {
        return Err(err("non-ASCII characters in a fixed-width table".into()));
    }
    if line.len() <= start {
        return Err(err("field missing (line too short)".into()));
    }
    let s = line[start..end.min(line.len())].trim();
    if s.is_empty() {
        return Err(err("empty field".into()));
    }
    let v: f64 = s
        .parse()
        .map_err(|_| err(format!("'{s}' is not a number")))?;
    if !v.is_finite() {
        return Err(err(format!("'{s}' is not finite")));
    }
    Ok(v)
}

/// Read `n` values laid out as 9 per line after 7 leading columns, the first line's leading 7
/// columns holding `lead` (alpha) when `lead` is true.
fn read_values(
    ls: &mut Lines,
    n: usize,
    lead: bool,
    what: &str,
) -> Result<(Option<f64>, Vec<f64>), AeroError> {
    let mut out = Vec::with_capacity(n);
    let mut first = None;
    let mut line_no = 0;
    while out.len() < n {
        let (k, line) = ls.next(what)?;
        if line_no == 0 && lead {
            first = Some(field(ls.label, k, line, 0, &format!("{what}: alpha"))?);
        } else if !line
            .get(..W.min(line.len()))
            .unwrap_or("")
            .trim()
            .is_empty()
        {
            return Err(AeroError::Input(format!(
                "{}: line {k}, columns 1-7 ({what}): continuation lines must start with 7 blanks",
                ls.label
            )));
        }
        let per_line = (n - out.len()).min(9);
        for c in 0..per_line {
            let idx = out.len();
            out.push(field(
                ls.label,
                k,
                line,
                W * (c + 1),
                &format!("{what}: value {}", idx + 1),
            )?);
        }
        line_no += 1;
    }
    Ok((first, out))
}

fn read_block(ls: &mut Lines, nm: usize, na: usize, name: &str) -> Result<Table2, AeroError> {
    let (_, mach) = read_values(ls, nm, false, &format!("{name} Mach numbers"))?;
    let mut alpha = Vec::with_capacity(na);
    let mut values = Vec::with_capacity(na * nm);
    let start_line = ls.pos + 1;
    for i in 0..na {
        let (a, row) = read_values(ls, nm, true, &format!("{name} row {}", i + 1))?;
        alpha.push(a.unwrap_or(0.0));
        values.extend(row);
    }
    Table2::new(mach, alpha, values).map_err(|m| {
        AeroError::Input(format!(
            "{}: {name} block (from line {start_line}): {m}",
            ls.label
        ))
    })
}

/// Lines that may come before the header line (OpenCOPTER's HART II table has five).
pub const PREAMBLE_LINES: usize = 20;

/// The title and the six counts of a header line, or why it is not one.
fn header(head: &str) -> Result<(String, [usize; 6]), String> {
    if !head.is_ascii() {
        return Err("non-ASCII header".into());
    }
    if head.len() < 42 {
        return Err(format!(
            "header must be 30 title columns then six 2-column counts (A30,6I2); it has {} columns",
            head.len()
        ));
    }
    let title = head[..30].trim().to_string();
    let names = ["NML", "NAL", "NMD", "NAD", "NMM", "NAM"];
    let mut n = [0usize; 6];
    for (i, nm) in names.iter().enumerate() {
        let s = head[30 + 2 * i..32 + 2 * i].trim();
        n[i] = s.parse().map_err(|_| {
            format!(
                "columns {}-{} ({nm}): '{s}' is not a count",
                31 + 2 * i,
                32 + 2 * i
            )
        })?;
        let limit = if i % 2 == 0 { 1 } else { 2 };
        if n[i] < limit {
            return Err(format!("{nm}: {} must be at least {limit}", n[i]));
        }
    }
    Ok((title, n))
}

/// Parse C81 text; `label` names the source in messages.
pub fn parse(text: &str, label: &str) -> Result<AirfoilTable, AeroError> {
    let mut ls = Lines {
        label,
        lines: text.lines().collect(),
        pos: 0,
    };
    // The header is the first line that reads as one: some files (OpenCOPTER's, C81 tables
    // written by other tools) carry a few lines of their own before it.
    let mut first_err = None;
    let (title, n) = loop {
        if ls.pos >= ls.lines.len().min(PREAMBLE_LINES + 1) {
            let why: String = first_err.unwrap_or_else(|| "the file is empty".into());
            return Err(AeroError::Input(format!(
                "{label}: no C81 header (A30,6I2: 30 title columns, then six 2-column counts NML NAL NMD NAD NMM NAM) in the first {} lines; line 1: {why}",
                PREAMBLE_LINES + 1
            )));
        }
        let (_, head) = ls.next("the header (A30,6I2)")?;
        match header(head) {
            Ok(h) => break h,
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    };
    let cl = read_block(&mut ls, n[0], n[1], "lift")?;
    let cd = read_block(&mut ls, n[2], n[3], "drag")?;
    let cm = read_block(&mut ls, n[4], n[5], "moment")?;
    Ok(AirfoilTable {
        name: title,
        cl,
        cd,
        cm,
    })
}

/// Read a C81 file.
pub fn read(path: &std::path::Path) -> Result<AirfoilTable, AeroError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| AeroError::Input(format!("{}: cannot read: {e}", path.display())))?;
    parse(&text, &path.display().to_string())
}

/// A number in at most 7 columns, right-aligned, with as many decimals as fit (<= 4).
pub fn f7(v: f64) -> String {
    for d in (0..=4).rev() {
        let s = format!("{v:7.d$}");
        if s.len() <= W {
            return s;
        }
    }
    format!("{:7.0}", v.clamp(-999999.0, 9999999.0))
}

fn write_values(out: &mut String, lead: Option<f64>, vals: &[f64]) {
    for (c, chunk) in vals.chunks(9).enumerate() {
        match (c, lead) {
            (0, Some(a)) => out.push_str(&f7(a)),
            _ => out.push_str("       "),
        }
        for v in chunk {
            out.push_str(&f7(*v));
        }
        out.push('\n');
    }
}

/// Write a table as C81 text.
pub fn write(t: &AirfoilTable) -> String {
    let mut out = String::new();
    let title: String = t.name.chars().filter(|c| c.is_ascii()).take(30).collect();
    let _ = write!(out, "{title:<30}");
    for b in [&t.cl, &t.cd, &t.cm] {
        let _ = write!(out, "{:2}{:2}", b.mach.len(), b.alpha_deg.len());
    }
    out.push('\n');
    for b in [&t.cl, &t.cd, &t.cm] {
        write_values(&mut out, None, &b.mach);
        let nm = b.mach.len();
        for (i, a) in b.alpha_deg.iter().enumerate() {
            write_values(&mut out, Some(*a), &b.values[i * nm..(i + 1) * nm]);
        }
    }
    out
}

/// The built-in tables by name.
pub const BUILTIN: [(&str, &str); 3] = [
    ("NACA0012", include_str!("../../data/airfoils/naca0012.c81")),
    ("SC1095", include_str!("../../data/airfoils/sc1095.c81")),
    ("SC1094R8", include_str!("../../data/airfoils/sc1094r8.c81")),
];

/// The table `name`: a C81 file of that name in `dir` (a model's folder) when one exists, else a
/// built-in table ([`by_name`]).
pub fn resolve_in(dir: &std::path::Path, name: &str) -> Result<AirfoilTable, AeroError> {
    let p = dir.join(name);
    if p.exists() {
        read(&p)
    } else {
        by_name(name)
    }
}

/// A built-in table by name (case-insensitive), or a C81 file when `name` is not built in.
pub fn by_name(name: &str) -> Result<AirfoilTable, AeroError> {
    if let Some((n, text)) = BUILTIN.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)) {
        return parse(text, &format!("built-in table {n}"));
    }
    let p = std::path::Path::new(name);
    if p.exists() {
        return read(p);
    }
    let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
    Err(AeroError::Input(format!(
        "airfoil '{name}': not a built-in table ({}) nor a C81 file",
        names.join(", ")
    )))
}
