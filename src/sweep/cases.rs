//! Parameter axes, their combination into cases, and overrides of a TOML value tree by dotted
//! path.
//!
//! - `values = [...]`, `linspace = [a, b, n]` (`a + k (b - a) / (n - 1)`), `logspace = [a, b, n]`
//!   (`a (b / a)^(k / (n - 1))`, a, b > 0: numpy's `geomspace`), each rounded to 15 significant
//!   digits so that `linspace = [0.0, 1.2, 13]` gives 0.8, not 0.7999999999999999.
//! - Grid: the Cartesian product, the first axis varying slowest (nested loops in file order).
//!   Zip: the k-th value of every axis together (equal lengths).
//! - Latin hypercube (McKay, Beckman & Conover 1979): each axis's range is cut into `samples`
//!   equal strata (equal in log with `log = true`); each axis takes one uniform point in every
//!   stratum, in an order given by an independent random permutation per axis. The generator is
//!   ChaCha8 seeded with `seed`, so a seed gives the same cases on every machine.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use toml::Value;

/// How axes combine into cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// Cartesian product (first axis slowest).
    Grid,
    /// Element-wise (equal lengths).
    Zip,
    /// Seeded Latin hypercube of `samples` points over the axes' ranges.
    Lhs {
        /// Number of cases.
        samples: usize,
        /// Generator seed.
        seed: u64,
    },
}

impl Combine {
    /// Name as written in the sweep file.
    pub fn name(&self) -> &'static str {
        match self {
            Combine::Grid => "grid",
            Combine::Zip => "zip",
            Combine::Lhs { .. } => "lhs",
        }
    }
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted path.
    pub path: String,
    /// Its values (grid, zip), empty for a Latin hypercube axis.
    pub values: Vec<Value>,
    /// Latin hypercube range `(low, high, log)`.
    pub range: Option<(f64, f64, bool)>,
    /// Line in the sweep file.
    pub line: usize,
}

fn num(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// `x` rounded to 15 significant digits (below f64's 15.95, so decimal steps stay decimal).
fn round15(x: f64) -> f64 {
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// `[first, last, n]` of linspace/logspace.
fn triple(v: &[Value], what: &str) -> Result<(f64, f64, usize, bool), String> {
    let bad = || format!("{what} = [first, last, n] with finite first, last and 1 <= n <= 100000");
    if v.len() != 3 {
        return Err(bad());
    }
    let (a, b) = (num(&v[0]).ok_or_else(bad)?, num(&v[1]).ok_or_else(bad)?);
    let n = v[2].as_integer().ok_or_else(bad)?;
    if !(a.is_finite() && b.is_finite() && (1..=100_000).contains(&n)) {
        return Err(bad());
    }
    let ints = v[0].is_integer() && v[1].is_integer();
    Ok((a, b, n as usize, ints))
}

/// One `[[axis]]` table as written.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAxis {
    /// Dotted path of the swept value.
    pub path: String,
    /// Explicit values.
    #[serde(default)]
    pub values: Option<Vec<Value>>,
    /// `[first, last, n]`: n evenly spaced values.
    #[serde(default)]
    pub linspace: Option<Vec<Value>>,
    /// `[first, last, n]`: n geometrically spaced values (first, last > 0).
    #[serde(default)]
    pub logspace: Option<Vec<Value>>,
    /// Latin hypercube: `[low, high]`.
    #[serde(default)]
    pub range: Option<Vec<Value>>,
    /// Latin hypercube: sample the range uniformly in log (low, high > 0).
    #[serde(default)]
    pub log: bool,
}

impl Axis {
    /// Check one `[[axis]]`; `lhs` says whether the sweep is a Latin hypercube.
    pub(super) fn from_raw(r: &RawAxis, lhs: bool, line: usize) -> Result<Self, String> {
        if r.path.is_empty() || r.path.split('.').any(str::is_empty) {
            return Err("path must be a dotted path such as \"wake.trailers\"".into());
        }
        let given = [
            r.values.is_some(),
            r.linspace.is_some(),
            r.logspace.is_some(),
            r.range.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err("give exactly one of values, linspace, logspace, range".into());
        }
        if lhs != r.range.is_some() {
            return Err(if lhs {
                "combine = \"lhs\" samples ranges: give range = [low, high]".into()
            } else {
                "range = [low, high] is for combine = \"lhs\"; give values, linspace or logspace"
                    .into()
            });
        }
        if r.log && r.range.is_none() {
            return Err("log = true belongs to a range (combine = \"lhs\")".into());
        }
        let mut axis = Axis {
            path: r.path.clone(),
            values: Vec::new(),
            range: None,
            line,
        };
        if let Some(v) = &r.values {
            if v.is_empty() {
                return Err("values is empty".into());
            }
            if let Some(x) = v.iter().filter_map(num).find(|x| !x.is_finite()) {
                return Err(format!("value {x} is not finite"));
            }
            axis.values = v.clone();
        } else if let Some(v) = &r.linspace {
            let (a, b, n, ints) = triple(v, "linspace")?;
            let xs: Vec<f64> = (0..n)
                .map(|k| {
                    if n == 1 {
                        a
                    } else {
                        round15(a + (b - a) * k as f64 / (n - 1) as f64)
                    }
                })
                .collect();
            let integral = ints && xs.iter().all(|x| x.fract() == 0.0);
            axis.values = xs
                .into_iter()
                .map(|x| {
                    if integral {
                        Value::Integer(x as i64)
                    } else {
                        Value::Float(x)
                    }
                })
                .collect();
        } else if let Some(v) = &r.logspace {
            let (a, b, n, _) = triple(v, "logspace")?;
            if !(a > 0.0 && b > 0.0) {
                return Err(format!("logspace needs first, last > 0 ({a}, {b} given)"));
            }
            axis.values = (0..n)
                .map(|k| {
                    let t = if n == 1 {
                        0.0
                    } else {
                        k as f64 / (n - 1) as f64
                    };
                    Value::Float(round15(a * (b / a).powf(t)))
                })
                .collect();
        } else if let Some(v) = &r.range {
            let (lo, hi) = match v.as_slice() {
                [l, h] => (num(l), num(h)),
                _ => (None, None),
            };
            let (Some(lo), Some(hi)) = (lo, hi) else {
                return Err("range = [low, high] with two numbers".into());
            };
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(format!("range [{lo}, {hi}] needs finite low < high"));
            }
            if r.log && lo <= 0.0 {
                return Err(format!("log = true needs low > 0 ({lo} given)"));
            }
            axis.range = Some((lo, hi, r.log));
        }
        Ok(axis)
    }
}

/// The cases as lists of values, one per axis (in axis order).
pub fn combine(axes: &[Axis], how: Combine) -> Vec<Vec<Value>> {
    if axes.is_empty() {
        return match how {
            Combine::Lhs { samples, .. } => vec![Vec::new(); samples],
            _ => vec![Vec::new()],
        };
    }
    match how {
        Combine::Grid => {
            let mut cases = vec![Vec::new()];
            for a in axes {
                cases = cases
                    .into_iter()
                    .flat_map(|c| {
                        a.values.iter().map(move |v| {
                            let mut c = c.clone();
                            c.push(v.clone());
                            c
                        })
                    })
                    .collect();
            }
            cases
        }
        Combine::Zip => (0..axes[0].values.len())
            .map(|k| axes.iter().map(|a| a.values[k].clone()).collect())
            .collect(),
        Combine::Lhs { samples, seed } => {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let columns: Vec<Vec<f64>> = axes
                .iter()
                .map(|a| {
                    let (lo, hi, log) = a.range.expect("lhs axes have ranges");
                    let mut strata: Vec<usize> = (0..samples).collect();
                    strata.shuffle(&mut rng);
                    strata
                        .into_iter()
                        .map(|s| {
                            let u = (s as f64 + rng.random::<f64>()) / samples as f64;
                            if log {
                                lo * (hi / lo).powf(u)
                            } else {
                                lo + (hi - lo) * u
                            }
                        })
                        .collect()
                })
                .collect();
            (0..samples)
                .map(|k| columns.iter().map(|c| Value::Float(c[k])).collect())
                .collect()
        }
    }
}

/// A value set at a dotted path.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted path as written.
    pub path: String,
    /// The value.
    pub value: Value,
    /// Line in the sweep file.
    pub line: usize,
}

impl Override {
    /// A new override.
    pub fn new(path: &str, value: Value, line: usize) -> Self {
        Self {
            path: path.to_string(),
            value,
            line,
        }
    }
}

/// Set `value` at the dotted `path` of `tree`. A numeric segment indexes an array (0-based).
/// Missing tables and keys are created when `create` is true (a typed model then rejects a
/// misspelled name when it is deserialized); otherwise every segment must exist.
pub fn apply(tree: &mut toml::Table, path: &str, value: Value, create: bool) -> Result<(), String> {
    let segs: Vec<&str> = path.split('.').collect();
    if !tree.contains_key(segs[0]) {
        if !create {
            return Err(format!("the model has no key {:?}", segs[0]));
        }
        let fresh = if segs.len() > 1 {
            Value::Table(toml::Table::new())
        } else {
            value.clone()
        };
        tree.insert(segs[0].to_string(), fresh);
    }
    let mut node: &mut Value = tree.get_mut(segs[0]).expect("present");
    let mut cur = String::from(segs[0]);
    for seg in &segs[1..] {
        node = match node {
            Value::Table(t) => {
                if !t.contains_key(*seg) {
                    if !create {
                        return Err(format!("the model has no key {seg:?} under {cur:?}"));
                    }
                    t.insert(seg.to_string(), Value::Table(toml::Table::new()));
                }
                t.get_mut(*seg).expect("present")
            }
            Value::Array(a) => {
                let len = a.len();
                let i: usize = seg.parse().map_err(|_| {
                    format!("{cur:?} is an array: index it with a number 0..{len}, not {seg:?}")
                })?;
                a.get_mut(i).ok_or_else(|| {
                    format!("{cur:?} has {len} entries; index {i} is out of range")
                })?
            }
            other => {
                return Err(format!(
                    "{cur:?} is a {}, not a table: it has no {seg:?}",
                    other.type_str()
                ))
            }
        };
        cur.push('.');
        cur.push_str(seg);
    }
    *node = value;
    Ok(())
}

/// True when `path` names an existing value of `tree`.
pub fn exists(tree: &toml::Table, path: &str) -> bool {
    let mut segs = path.split('.');
    let Some(mut node) = segs.next().and_then(|s| tree.get(s)) else {
        return false;
    };
    for seg in segs {
        node = match node {
            Value::Table(t) => match t.get(seg) {
                Some(n) => n,
                None => return false,
            },
            Value::Array(a) => match seg.parse::<usize>().ok().and_then(|i| a.get(i)) {
                Some(n) => n,
                None => return false,
            },
            _ => return false,
        };
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(values: &[i64]) -> Axis {
        Axis {
            path: "a".into(),
            values: values.iter().map(|&v| Value::Integer(v)).collect(),
            range: None,
            line: 1,
        }
    }

    #[test]
    fn grid_is_nested_loops_and_zip_pairs() {
        let (a, b) = (axis(&[1, 2]), axis(&[10, 20, 30]));
        let g = combine(&[a.clone(), b.clone()], Combine::Grid);
        assert_eq!(g.len(), 6);
        assert_eq!(g[1], vec![Value::Integer(1), Value::Integer(20)]);
        assert_eq!(g[3], vec![Value::Integer(2), Value::Integer(10)]);
        let z = combine(&[b.clone(), b], Combine::Zip);
        assert_eq!(z.len(), 3);
        assert_eq!(z[2], vec![Value::Integer(30), Value::Integer(30)]);
    }

    #[test]
    fn apply_sets_nested_and_indexed_values() {
        let mut t: toml::Table = toml::from_str("a = 1\n[b]\nc = [1, 2]\n[[s]]\nx = 1\n").unwrap();
        apply(&mut t, "b.c", Value::Integer(5), false).unwrap();
        apply(&mut t, "s.0.x", Value::Float(2.5), false).unwrap();
        assert_eq!(t["b"]["c"].as_integer(), Some(5));
        assert_eq!(t["s"][0]["x"].as_float(), Some(2.5));
        assert!(apply(&mut t.clone(), "b.d", Value::Integer(1), false).is_err());
        assert!(apply(&mut t.clone(), "s.1.x", Value::Integer(1), true).is_err());
        assert!(apply(&mut t.clone(), "a.z", Value::Integer(1), true).is_err());
        apply(&mut t, "w.trailers", Value::Integer(3), true).unwrap();
        assert!(exists(&t, "w.trailers") && exists(&t, "s.0.x") && !exists(&t, "s.2"));
    }
}
