//! The sweep's plots and `report.md`, drawn from `manifest.toml` and `summary.csv` alone (so
//! `hhc plot DIR` redraws them for a finished, interrupted or merged run).
//!
//! Each kept result is plotted against one swept parameter (`plots/RESULT.svg`, via
//! [`crate::report::svg`]): by default the first numeric parameter with more than one value; in a
//! grid with further parameters, one line per combination of the others when there are at most
//! six, else one line through every case ordered by the parameter. Failed and pending cases are
//! left out. `report.md` lists the plots, the counts, the failures and the summary table.

use super::summary::{self, status, Manifest};
use crate::error::InputError;
use crate::io::write_atomic;
use crate::report::svg::{Panel, Series};
use std::path::{Path, PathBuf};

/// Rows shown in report.md's table.
pub const TABLE_ROWS: usize = 200;

/// What to plot.
#[derive(Debug, Clone, Default)]
pub struct PlotOptions {
    /// The parameter on the x axis (default: the first numeric swept parameter with more than
    /// one value, else the case number).
    pub x: Option<String>,
    /// Results to plot (default: every kept result).
    pub y: Vec<String>,
}

fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Draw the plots and write `report.md` in `dir`; returns the plot files.
pub fn write(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>, InputError> {
    let m = Manifest::read(dir)?;
    let sp = dir.join(summary::SUMMARY);
    let (header, rows) = summary::read(&sp)?;
    // a hand-edited or foreign summary: every column the manifest names, in its order
    if header != m.header() {
        return Err(InputError(format!(
            "{}: line 1: the header ({}) is not the sweep's ({}, from manifest.toml)",
            sp.display(),
            header.join(","),
            m.header().join(",")
        )));
    }
    let col = |name: &str| header.iter().position(|h| h == name);
    let ok: Vec<&Vec<String>> = rows.iter().filter(|r| r[1] == status::OK).collect();
    let numeric = |c: usize| -> Vec<f64> {
        ok.iter()
            .map(|r| r[c].parse::<f64>().unwrap_or(f64::NAN))
            .collect()
    };
    let distinct = |v: &[f64]| {
        let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        s.sort_by(f64::total_cmp);
        s.dedup();
        s.len()
    };
    let x_name = match &opts.x {
        Some(x) => {
            if !m.params.contains(x) {
                return Err(InputError(format!(
                    "--x {x:?} is not a swept parameter of {} (parameters: {})",
                    dir.display(),
                    m.params.join(", ")
                )));
            }
            x.clone()
        }
        None => m
            .params
            .iter()
            .find(|p| col(p).is_some_and(|c| distinct(&numeric(c)) > 1))
            .cloned()
            .unwrap_or_else(|| "case".into()),
    };
    for y in &opts.y {
        if !m.results.contains(y) {
            return Err(InputError(format!(
                "--y {y:?} is not a result of {} (results: {})",
                dir.display(),
                m.results.join(", ")
            )));
        }
    }
    let ys: Vec<String> = if opts.y.is_empty() {
        m.results.clone()
    } else {
        opts.y.clone()
    };
    let xc = col(&x_name).expect("x is a column");
    let xs = numeric(xc);
    let others: Vec<usize> = m
        .params
        .iter()
        .filter(|p| **p != x_name)
        .filter_map(|p| col(p))
        .collect();
    let key = |r: &Vec<String>| {
        others
            .iter()
            .map(|&c| format!("{} = {}", header[c], r[c]))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut groups: Vec<String> = Vec::new();
    if m.combine == "grid" && !others.is_empty() {
        for r in &ok {
            let k = key(r);
            if !groups.contains(&k) {
                groups.push(k);
            }
        }
        if groups.len() > 6 {
            groups.clear();
        }
    }
    let plots_dir = dir.join("plots");
    let mut files = Vec::new();
    for y in &ys {
        let yv = numeric(col(y).expect("result is a column"));
        if yv.iter().all(|v| !v.is_finite()) {
            continue;
        }
        let series_of = |pick: &dyn Fn(&Vec<String>) -> bool, label: String| {
            let mut pts: Vec<(f64, f64)> = ok
                .iter()
                .enumerate()
                .filter(|(_, r)| pick(r))
                .map(|(k, _)| (xs[k], yv[k]))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                label,
                points: pts,
                dashed: false,
                markers: false,
                reference: false,
            }
        };
        let series = if groups.is_empty() {
            vec![series_of(&|_| true, format!("{} cases", ok.len()))]
        } else {
            groups
                .iter()
                .map(|g| series_of(&|r| key(r) == *g, g.clone()))
                .collect()
        };
        let panel = Panel {
            title: format!("{y} against {x_name}"),
            x_label: x_name.clone(),
            y_label: y.clone(),
            series,
        };
        std::fs::create_dir_all(&plots_dir)
            .map_err(|e| InputError(format!("cannot create {}: {e}", plots_dir.display())))?;
        let f = plots_dir.join(format!("{}.svg", file_stem(y)));
        crate::report::svg::write(&[panel], &f)
            .map_err(|e| InputError(format!("{}: {e:#}", f.display())))?;
        files.push(f);
    }
    write_markdown(dir, &m, &header, &rows, &files, &x_name)?;
    Ok(files)
}

fn write_markdown(
    dir: &Path,
    m: &Manifest,
    header: &[String],
    rows: &[Vec<String>],
    plots: &[PathBuf],
    x_name: &str,
) -> Result<(), InputError> {
    let count = |s: &str| rows.iter().filter(|r| r[1] == s).count();
    let mut t = String::new();
    t.push_str(&format!("# Sweep {}\n\n", m.sweep));
    // a merged folder has no case folders: they stay in the shards' folders
    let where_cases = if dir.join("cases").is_dir() {
        "each case's files in `cases/NNNN/`"
    } else {
        "the case folders are in the output folders of the runs (`cases/NNNN/` of each shard's)"
    };
    t.push_str(&format!(
        "{} cases ({}; shard {}/{}): {} ok, {} failed, {} pending. Sweep hash {}. Data: [`summary.csv`](summary.csv); {where_cases}.\n\n",
        rows.len(),
        m.combine,
        m.shard[0],
        m.shard[1],
        count(status::OK),
        count(status::FAILED),
        count(status::PENDING),
        m.hash
    ));
    if !plots.is_empty() {
        t.push_str(&format!("## Results against {x_name}\n\n"));
        for p in plots {
            let rel = p.strip_prefix(dir).unwrap_or(p).display().to_string();
            t.push_str(&format!("![{rel}]({rel})\n\n"));
        }
    }
    let failed: Vec<&Vec<String>> = rows.iter().filter(|r| r[1] == status::FAILED).collect();
    if !failed.is_empty() {
        t.push_str("## Failed cases\n\n");
        for r in failed.iter().take(TABLE_ROWS) {
            t.push_str(&format!(
                "- case {}: {}\n",
                r[0],
                r.last().map_or("", |s| s.as_str())
            ));
        }
        t.push('\n');
    }
    t.push_str("## Summary\n\n");
    let cells = |r: &[String]| {
        format!(
            "| {} |\n",
            r.iter()
                .map(|c| c.replace('|', "\\|").replace('\n', " "))
                .collect::<Vec<_>>()
                .join(" | ")
        )
    };
    t.push_str(&cells(header));
    t.push_str(&format!("|{}\n", "---|".repeat(header.len())));
    for r in rows.iter().take(TABLE_ROWS) {
        t.push_str(&cells(r));
    }
    if rows.len() > TABLE_ROWS {
        t.push_str(&format!(
            "\n({} more rows in summary.csv)\n",
            rows.len() - TABLE_ROWS
        ));
    }
    let path = dir.join("report.md");
    write_atomic(&path, |w| Ok(w.write_all(t.as_bytes())?))
        .map_err(|e| InputError(format!("{}: {e:#}", path.display())))
}
