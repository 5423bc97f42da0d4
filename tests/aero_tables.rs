//! Airfoil tables: the built-in C81 files are exactly what the documented generator produces,
//! C81 round trip, bilinear interpolation, published characteristics of the tables, malformed
//! files and out-of-range lookups give errors that name the file, line and field.
//!
//! Regenerate the built-in files with `HHC_REGEN_AIRFOILS=1 cargo test --test aero_tables`.

use hhc::aero::airfoil::{builtin_characteristics, synthesize, AirfoilTable, Table2};
use hhc::aero::c81;
use hhc::aero::c81::by_name;
use std::path::Path;

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/airfoils")
        .join(name)
}

#[test]
fn builtin_files_are_the_generator_output() {
    let path_of = |n: &str| data(&format!("{}.c81", n.to_ascii_lowercase()));
    if std::env::var_os("HHC_REGEN_AIRFOILS").is_some() {
        for ch in builtin_characteristics() {
            std::fs::write(path_of(ch.name), c81::write(&synthesize(&ch))).unwrap();
        }
    }
    for ch in builtin_characteristics() {
        let text = c81::write(&synthesize(&ch));
        let path = path_of(ch.name);
        let file = std::fs::read_to_string(&path).unwrap();
        assert!(
            file == text,
            "{} differs from the generator; regenerate",
            path.display()
        );
        let t = by_name(ch.name).unwrap();
        assert_eq!(t.cl.mach.len(), 10);
        assert_eq!(t.cl.alpha_deg[0], -180.0);
        assert_eq!(*t.cl.alpha_deg.last().unwrap(), 180.0);
    }
}

#[test]
fn c81_round_trip() {
    for ch in builtin_characteristics() {
        let t = synthesize(&ch);
        let text = c81::write(&t);
        let back = c81::parse(&text, "mem").unwrap();
        // Values were rounded to the 4 decimals an F7 field holds: the round trip is exact.
        assert_eq!(back, t, "{}", ch.name);
        assert_eq!(c81::write(&back), text);
    }
    // A table with wide values and more than 9 Mach numbers (continuation lines).
    let mach: Vec<f64> = (0..12).map(|k| 0.05 * k as f64).collect();
    let alpha = vec![-180.0, -10.5, 0.0, 12.25, 180.0];
    let vals: Vec<f64> = (0..60).map(|k| (k as f64 - 30.0) * 1.2345).collect();
    let tb = Table2::new(mach, alpha, vals).unwrap();
    let t = AirfoilTable {
        name: "WIDE".into(),
        cl: tb.clone(),
        cd: tb.clone(),
        cm: tb,
    };
    let back = c81::parse(&c81::write(&t), "mem").unwrap();
    for (a, b) in back.cl.values.iter().zip(&t.cl.values) {
        // 3 decimals fit for |v| >= 10: half a unit of the last place.
        assert!((a - b).abs() <= 5.0001e-4, "{a} {b}");
    }
}

#[test]
fn bilinear_interpolation_is_exact_on_bilinear_data() {
    let mach = vec![0.0, 0.5, 0.8];
    let alpha = vec![-180.0, -5.0, 0.0, 7.0, 180.0];
    let f = |a: f64, m: f64| 0.1 * a - 2.0 * m + 0.03 * a * m + 0.4;
    let mut v = Vec::new();
    for a in &alpha {
        for m in &mach {
            v.push(f(*a, *m));
        }
    }
    let tb = Table2::new(mach, alpha, v).unwrap();
    for (a, m) in [(-3.0, 0.2), (5.5, 0.65), (0.0, 0.5), (100.0, 0.79)] {
        assert!((tb.at(a, m).unwrap() - f(a, m)).abs() < 1e-12);
    }
    // Mach above the table uses the last column.
    assert!((tb.at(1.0, 0.95).unwrap() - f(1.0, 0.8)).abs() < 1e-12);
}

/// Published characteristics the tables must carry (sources in data/airfoils/README.md):
/// NACA 0012 lift slope ~0.105/deg at M = 0.3 (Abbott & von Doenhoff: 0.1/deg low speed,
/// Prandtl-Glauert 1/sqrt(1 - 0.09)), symmetric (c_l(0) = 0, c_l(-a) = -c_l(a)), c_l,max 1.2 at
/// M = 0.4 (sampled by the 1 deg grid), c_d0 ~0.008; SC1094R8 has a higher c_l,max than SC1095 at M = 0.4 (Bousman 2003).
#[test]
fn tables_carry_published_characteristics() {
    let n = by_name("naca0012").unwrap();
    let d = |a: f64| a.to_radians();
    let c = |t: &AirfoilTable, a: f64, m: f64| t.coeffs(d(a), m).unwrap();
    let slope = (c(&n, 4.0, 0.3).cl - c(&n, -4.0, 0.3).cl) / 8.0;
    assert!(
        (slope - 6.10 / (1.0f64 - 0.09).sqrt() * d(1.0)).abs() < 1e-3,
        "{slope}"
    );
    assert!(c(&n, 0.0, 0.5).cl.abs() < 1e-12);
    assert!((c(&n, 9.0, 0.4).cl + c(&n, -9.0, 0.4).cl).abs() < 1e-9);
    let peak = (0..300)
        .map(|k| c(&n, k as f64 * 0.1, 0.4).cl)
        .fold(f64::MIN, f64::max);
    // The 1 deg grid samples the peak: within 0.05 of c_l,max (the slope is 0.116/deg).
    assert!(peak <= 1.20 + 1e-9 && peak > 1.15, "{peak}");
    assert!((c(&n, 0.0, 0.3).cd - 0.008).abs() < 1e-4);
    // Drag divergence: c_d rises past M_dd = 0.74.
    assert!(c(&n, 0.0, 0.9).cd > 5.0 * c(&n, 0.0, 0.5).cd);
    // Flat plate at 90 deg: c_d ~2, c_l ~0.
    assert!((c(&n, 90.0, 0.3).cd - 2.02).abs() < 0.05 && c(&n, 90.0, 0.3).cl.abs() < 0.05);
    let s95 = by_name("SC1095").unwrap();
    let s94 = by_name("SC1094R8").unwrap();
    let pk = |t: &AirfoilTable| {
        (0..300)
            .map(|k| c(t, k as f64 * 0.1, 0.4).cl)
            .fold(f64::MIN, f64::max)
    };
    assert!(pk(&s94) > pk(&s95) + 0.1);
    assert!(
        c(&s94, 0.0, 0.3).cl > 0.0,
        "cambered: positive lift at zero angle"
    );
}

#[test]
fn malformed_tables_name_file_line_and_field() {
    let good = c81::write(&synthesize(&builtin_characteristics()[0]));
    let lines: Vec<&str> = good.lines().collect();
    // 1. A non-number in a data field (line 4, first value column).
    let mut l = lines.clone();
    let bad = format!("{}  abc  {}", &l[3][..7], &l[3][14..]);
    l[3] = &bad;
    let e = c81::parse(&l.join("\n"), "t.c81").unwrap_err().to_string();
    assert!(
        e.contains("t.c81")
            && e.contains("line 4")
            && e.contains("columns 8-14")
            && e.contains("abc"),
        "{e}"
    );
    // 2. Truncated file.
    let e = c81::parse(&lines[..40].join("\n"), "t.c81")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unexpected end of file"), "{e}");
    // 3. Bad header count.
    let h = format!("{}xx{}", &lines[0][..30], &lines[0][32..]);
    let mut l = lines.clone();
    l[0] = &h;
    let e = c81::parse(&l.join("\n"), "t.c81").unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("NML"), "{e}");
    // 3b. Lines before the header (OpenCOPTER's HART II table starts with five: "1 0 0", "0",
    // "0", a comment, a blank) are skipped; the table reads as without them. A file whose
    // first PREAMBLE_LINES + 1 lines hold no header says so and why its first line is none.
    let with_preamble = format!("1 0 0\n0\n0\nTAKEN FROM A TEST\n\n{good}");
    let a = c81::parse(&with_preamble, "p.c81").unwrap();
    let b = c81::parse(&good, "t.c81").unwrap();
    assert_eq!(
        (a.name.clone(), a.cl.values.clone()),
        (b.name.clone(), b.cl.values.clone())
    );
    assert_eq!(
        (a.cd.values.clone(), a.cm.values.clone()),
        (b.cd.values, b.cm.values)
    );
    let junk = "not a header\n".repeat(c81::PREAMBLE_LINES + 1) + &good;
    let e = c81::parse(&junk, "j.c81").unwrap_err().to_string();
    assert!(
        e.contains("j.c81") && e.contains("no C81 header") && e.contains("line 1"),
        "{e}"
    );
    // 4. Decreasing angle of attack.
    let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    // Line 6 is the second lift row (each row takes two lines with 10 Mach numbers).
    let row = l[5].clone();
    l[5] = format!("{}{}", c81::f7(5000.0), &row[7..]);
    let e = c81::parse(&l.join("\n"), "t.c81").unwrap_err().to_string();
    assert!(
        e.contains("lift block") && e.contains("does not increase"),
        "{e}"
    );
    // 5. Missing file and unknown name.
    assert!(by_name("/nonexistent/x.c81")
        .unwrap_err()
        .to_string()
        .contains("not a built-in"));
}

#[test]
fn out_of_range_lookups_are_errors_not_nans() {
    let t = by_name("SC1095").unwrap();
    assert!(t.coeffs(f64::NAN, 0.3).is_err());
    assert!(t.coeffs(0.1, -0.1).is_err());
    assert!(t.coeffs(0.1, f64::INFINITY).is_err());
    // Angles wrap: 370 deg is 10 deg.
    let a = t.coeffs(370f64.to_radians(), 0.3).unwrap();
    let b = t.coeffs(10f64.to_radians(), 0.3).unwrap();
    assert!((a.cl - b.cl).abs() < 1e-9);
    // A partial-range table refuses angles outside it.
    let tb = Table2::new(vec![0.0], vec![-10.0, 10.0], vec![-1.0, 1.0]).unwrap();
    assert!(tb.at(20.0, 0.0).is_err());
    assert!(Table2::new(vec![0.0], vec![0.0, 1.0], vec![f64::NAN, 1.0]).is_err());
}
