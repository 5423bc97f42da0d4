//! The project's verification table (`hhc verify`).
//!
//! Each module contributes [`Case`]s: a computation with a published or analytic answer. A case
//! returns one [`Check`] per quantity; the table prints
//! `case,quantity,reference,computed,rel_error,tolerance,pass`. The relative error is
//! `|computed - reference| / scale`, where `scale` is `|reference|` unless the check states another
//! scale (a reference of zero needs one: a tip displacement is measured against the beam length).
//! Informational quantities (the run's own C_T, say) are a separate kind ([`CheckKind::Info`]):
//! they are printed with `pass = info`, never count as passes and cannot fail. A reference value
//! carries its source in the code of the case.
//!
//! This module holds the types only; the list of every module's cases is `crate::registry`, at
//! the top of the crate (nothing below it imports it).

use std::io::Write;

/// Whether a row compares against a reference or only reports a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckKind {
    /// Computed against a published or analytic reference, within a tolerance.
    Compare,
    /// Reported for information (no reference); shown apart, never a pass or a failure.
    Info,
}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Quantity name (`v_ratio`, `mu1_l0`, ...).
    pub quantity: String,
    /// Published or analytic value.
    pub reference: f64,
    /// Value this build computes.
    pub computed: f64,
    /// Normalising scale of the error (defaults to |reference|).
    pub scale: f64,
    /// Largest acceptable relative error.
    pub tolerance: f64,
    /// Comparison or information.
    pub kind: CheckKind,
}

impl Check {
    /// A check whose error is relative to |reference| (absolute where the reference is zero).
    pub fn new(quantity: impl Into<String>, reference: f64, computed: f64, tolerance: f64) -> Self {
        let scale = if reference != 0.0 {
            reference.abs()
        } else {
            1.0
        };
        Self::with_scale(quantity, reference, computed, scale, tolerance)
    }

    /// A check whose error is normalised by `scale` (e.g. a length) rather than the reference.
    pub fn with_scale(
        quantity: impl Into<String>,
        reference: f64,
        computed: f64,
        scale: f64,
        tolerance: f64,
    ) -> Self {
        Self {
            quantity: quantity.into(),
            reference,
            computed,
            scale,
            tolerance,
            kind: CheckKind::Compare,
        }
    }

    /// A quantity reported for information (reference column = computed value); an
    /// [`CheckKind::Info`] row, neither a pass nor a failure.
    pub fn info(quantity: impl Into<String>, value: f64) -> Self {
        Self {
            kind: CheckKind::Info,
            ..Self::new(quantity, value, value, 0.0)
        }
    }

    /// True for an information row.
    pub fn is_info(&self) -> bool {
        self.kind == CheckKind::Info
    }

    /// |computed - reference| / scale; NaN or infinite values give infinity (and fail).
    pub fn rel_error(&self) -> f64 {
        let e = (self.computed - self.reference).abs() / self.scale;
        if e.is_finite() {
            e
        } else {
            f64::INFINITY
        }
    }

    /// Whether the error is within the tolerance (information rows: whether the value is
    /// finite — a NaN is still a failure).
    pub fn pass(&self) -> bool {
        match self.kind {
            CheckKind::Compare => self.rel_error() <= self.tolerance,
            CheckKind::Info => self.computed.is_finite(),
        }
    }
}

/// A built-in verification case.
pub struct Case {
    /// Name used by `hhc verify --case NAME`.
    pub name: &'static str,
    /// One line: what is compared with what, and the source of the reference.
    pub description: &'static str,
    /// Run time class: fast cases (< ~2 s in a debug build) run in the test suite.
    pub fast: bool,
    /// The computation.
    pub run: fn() -> anyhow::Result<Vec<Check>>,
}

/// One table row.
#[derive(Debug, Clone)]
pub struct Row {
    /// Case name.
    pub case: String,
    /// The check.
    pub check: Check,
}

/// Run those of `cases` whose name matches `filter` (all when `None`; only the fast ones when
/// `fast_only`). A case whose computation fails yields one failing row with quantity `error` so
/// that the table still shows it.
pub fn run_cases(
    cases: &[Case],
    filter: Option<&str>,
    fast_only: bool,
) -> Result<Vec<Row>, crate::error::InputError> {
    let chosen: Vec<&Case> = cases
        .iter()
        .filter(|c| filter.is_none_or(|f| c.name == f) && (!fast_only || c.fast))
        .collect();
    if chosen.is_empty() {
        let names: Vec<&str> = cases.iter().map(|c| c.name).collect();
        return Err(crate::error::InputError(format!(
            "no verification case named '{}' (cases: {})",
            filter.unwrap_or(""),
            names.join(", ")
        )));
    }
    let mut rows = Vec::new();
    for case in chosen {
        match (case.run)() {
            Ok(checks) => rows.extend(checks.into_iter().map(|check| Row {
                case: case.name.to_string(),
                check,
            })),
            Err(e) => {
                eprintln!("case {} failed to run: {e:#}", case.name);
                rows.push(Row {
                    case: case.name.to_string(),
                    check: Check::new("error", 0.0, f64::NAN, 0.0),
                })
            }
        }
    }
    Ok(rows)
}

/// Print the table as CSV (`csv = true`) or as aligned text.
pub fn print_table(rows: &[Row], csv: bool, out: &mut dyn Write) -> std::io::Result<()> {
    let header = [
        "case",
        "quantity",
        "reference",
        "computed",
        "rel_error",
        "tolerance",
        "pass",
    ];
    let cells: Vec<[String; 7]> = rows
        .iter()
        .map(|r| {
            [
                r.case.clone(),
                r.check.quantity.clone(),
                format!("{:.10e}", r.check.reference),
                format!("{:.10e}", r.check.computed),
                format!("{:.3e}", r.check.rel_error()),
                if r.check.is_info() {
                    "-".into()
                } else {
                    format!("{:.1e}", r.check.tolerance)
                },
                match (r.check.is_info(), r.check.pass()) {
                    (true, true) => "info".into(),
                    (_, p) => p.to_string(),
                },
            ]
        })
        .collect();
    if csv {
        writeln!(out, "{}", header.join(","))?;
        for c in &cells {
            writeln!(out, "{}", c.join(","))?;
        }
    } else {
        let mut width = header.map(|h| h.len());
        for c in &cells {
            for k in 0..7 {
                width[k] = width[k].max(c[k].len());
            }
        }
        let line = |c: &[String; 7]| {
            c.iter()
                .enumerate()
                .map(|(k, s)| format!("{s:<w$}", w = width[k]))
                .collect::<Vec<_>>()
                .join("  ")
        };
        writeln!(out, "{}", line(&header.map(String::from)))?;
        for c in &cells {
            writeln!(out, "{}", line(c))?;
        }
        let failed = rows.iter().filter(|r| !r.check.pass()).count();
        let info = rows.iter().filter(|r| r.check.is_info()).count();
        writeln!(
            out,
            "{} checks, {} failed; {} information rows",
            rows.len() - info,
            failed,
            info
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn info_rows_are_apart_and_nan_still_fails() {
        let i = Check::info("ct", 0.007);
        assert!(i.is_info() && i.pass());
        assert!(!Check::info("ct", f64::NAN).pass());
        assert!(!Check::new("x", 1.0, 1.1, 0.05).pass());
        let rows = vec![
            Row {
                case: "a".into(),
                check: i,
            },
            Row {
                case: "a".into(),
                check: Check::new("x", 1.0, 1.0, 1e-9),
            },
        ];
        let mut out = Vec::new();
        print_table(&rows, true, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains(",-,info"), "{text}");
        let mut out = Vec::new();
        print_table(&rows, false, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(
            text.contains("1 checks, 0 failed; 1 information rows"),
            "{text}"
        );
    }
}
