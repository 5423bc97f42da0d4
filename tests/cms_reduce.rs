//! Reduction tests: Herting exact for retained free-interface modes of a free structure (rigid
//! and elastic) to 1e-8, Lanczos against dense eigen (nalgebra), Guyan exact statics, reduced
//! matrices symmetric and positive (semi-)definite, super-element rigid-body mass and modal
//! damping, bad input.

#![allow(clippy::needless_range_loop)]

use hhc::cms::shell::{shell_matrices, ShellSection};
use hhc::cms::sparse::Csc;
use hhc::cms::superelement::SuperElement;
use hhc::cms::{dense_lowest, lowest_modes, reduce, CmsError, EigenOptions, Method};
use hhc::structure::NodeId;
use nalgebra::{DMatrix, DVector};

/// A free square steel plate (1 m, t = 0.02 m) bent into an L (two 4 x 4 panels meeting at 90
/// degrees along x = 0), so that membrane, bending and drilling all take part: 45 nodes, 270 DOFs.
fn free_l_plate() -> (Csc, Csc) {
    let s = ShellSection {
        e_pa: 70e9,
        nu: 0.33,
        rho_kg_m3: 2700.0,
        t_m: 0.02,
    };
    let n = 4;
    let mut nodes = Vec::new();
    // panel A in the x-y plane (x in [0, 1]), panel B in the y-z plane (z in [0, 1]) sharing x = 0
    for j in 0..=n {
        for i in 0..=n {
            nodes.push([i as f64 / n as f64, j as f64 / n as f64, 0.0]);
        }
    }
    let base_b = nodes.len();
    for j in 0..=n {
        for i in 1..=n {
            nodes.push([0.0, j as f64 / n as f64, i as f64 / n as f64]);
        }
    }
    let a_id = |i: usize, j: usize| j * (n + 1) + i;
    let b_id = |i: usize, j: usize| {
        if i == 0 {
            a_id(0, j)
        } else {
            base_b + j * n + (i - 1)
        }
    };
    let mut quads = Vec::new();
    for j in 0..n {
        for i in 0..n {
            quads.push([
                a_id(i, j),
                a_id(i + 1, j),
                a_id(i + 1, j + 1),
                a_id(i, j + 1),
            ]);
            quads.push([
                b_id(i, j),
                b_id(i, j + 1),
                b_id(i + 1, j + 1),
                b_id(i + 1, j),
            ]);
        }
    }
    let mut kt = Vec::new();
    let mut mt = Vec::new();
    for q in &quads {
        let xyz = [nodes[q[0]], nodes[q[1]], nodes[q[2]], nodes[q[3]]];
        let (ke, me) = shell_matrices(&xyz, &s).unwrap();
        for a in 0..24 {
            for b in 0..24 {
                let (ia, ib) = (6 * q[a / 6] + a % 6, 6 * q[b / 6] + b % 6);
                kt.push((ia, ib, ke[(a, b)]));
                mt.push((ia, ib, me[(a, b)]));
            }
        }
    }
    let nd = 6 * nodes.len();
    (
        Csc::from_triplets(nd, &kt).unwrap(),
        Csc::from_triplets(nd, &mt).unwrap(),
    )
}

fn dense(a: &Csc) -> DMatrix<f64> {
    DMatrix::from_fn(a.n, a.n, |i, j| a.get(i, j))
}

/// Block Lanczos (forced, no dense path) against the dense spectral-transformation solve on the
/// free L plate: 6 rigid modes (multiplicity 6) then elastic modes, eigenvalues to 1e-9 relative
/// (elastic) and zero to 1e-7 of the first elastic one (rigid), residuals below 1e-6.
#[test]
fn lanczos_matches_dense_on_free_structure() {
    let (k, m) = free_l_plate();
    let mut o = EigenOptions::new(16);
    o.dense_below = 0;
    let l = lowest_modes(&k, &m, &o).unwrap();
    let d = dense_lowest(&dense(&k), &dense(&m), 16, o.shift).unwrap();
    // nalgebra SymmetricEigen on L^-1 K L^-T with L L' = M as the independent reference
    let md = dense(&m);
    let chol = md.clone().cholesky().unwrap();
    let li = chol.l().try_inverse().unwrap();
    let a = &li * dense(&k) * li.transpose();
    let eig = nalgebra::SymmetricEigen::new((&a + a.transpose()) * 0.5);
    let mut ev: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    let scale = ev[6];
    for i in 0..6 {
        // rigid modes: zero to round-off (the reference's own round-off is ~1e-8 of scale)
        assert!(l.lambda[i].abs() < 1e-7 * scale && ev[i].abs() < 1e-7 * scale);
        assert!(d.lambda[i].abs() < 1e-7 * scale);
    }
    for i in 6..16 {
        assert!(
            (l.lambda[i] - ev[i]).abs() < 1e-9 * ev[i],
            "mode {i}: lanczos {} vs symmetric eigen {}",
            l.lambda[i],
            ev[i]
        );
        assert!((d.lambda[i] - ev[i]).abs() < 1e-9 * ev[i]);
    }
    assert!(l.lambda[6] > 1e-3 * scale);
    // eigenvectors: M-orthonormal and residual small
    let x = &l.vectors;
    let g = x.transpose() * &md * x;
    assert!((g - DMatrix::identity(16, 16)).amax() < 1e-8);
    let kd = dense(&k);
    for i in 6..16 {
        let r = &kd * x.column(i) - &md * x.column(i) * l.lambda[i];
        let rel = r.norm() / (&kd * x.column(i)).norm();
        assert!(rel < 1e-6, "residual of mode {i}: {rel:e}");
    }
}

/// Herting on a free structure (boundary: the 6 DOFs of one corner node) reproduces every
/// retained free-interface mode, rigid and elastic, to 1e-8; reduced M is SPD, reduced K PSD with
/// exactly 6 zero eigenvalues; the super-element's rigid translation mass is the plate's mass.
#[test]
fn herting_exact_for_retained_free_modes() {
    let (k, m) = free_l_plate();
    let boundary: Vec<usize> = (0..6).collect(); // node 0
    let nm = 14; // 6 rigid + 8 elastic
    let mut o = EigenOptions::new(nm);
    o.dense_below = 0;
    let full = lowest_modes(&k, &m, &o).unwrap();
    let red = reduce(&k, &m, &boundary, Method::Herting, nm, &o).unwrap();
    let rm = red.modes_free(nm).unwrap();
    let scale = full.lambda[6];
    for i in 0..nm {
        let err = (rm.lambda[i] - full.lambda[i]).abs() / full.lambda[i].abs().max(scale);
        assert!(
            err < 1e-8,
            "mode {i}: reduced {} full {} ({err:e})",
            rm.lambda[i],
            full.lambda[i]
        );
    }
    // symmetric, M SPD, K PSD with 6 rigid modes
    assert!((&red.mass - red.mass.transpose()).amax() < 1e-12 * red.mass.amax());
    let km = nalgebra::SymmetricEigen::new(red.stiffness.clone());
    let mut kev: Vec<f64> = km.eigenvalues.iter().copied().collect();
    kev.sort_by(f64::total_cmp);
    let kmax = kev[kev.len() - 1];
    assert!(kev[0] > -1e-10 * kmax && kev[5] < 1e-10 * kmax && kev[6] > 1e-8 * kmax);
    let mm = nalgebra::SymmetricEigen::new(red.mass.clone());
    let (mmin, mmax) = mm
        .eigenvalues
        .iter()
        .fold((f64::MAX, 0f64), |a, &v| (a.0.min(v), a.1.max(v)));
    assert!(
        mmin > 0.0 && mmax / mmin < 1e8,
        "reduced mass condition {:e}",
        mmax / mmin
    );
    // rigid modes: 6 inertia-relief columns + 8 elastic
    assert_eq!(red.n_modal(), 14);
    let se = SuperElement::from_reduction(&red, &[(NodeId::from_index(3), [0.0; 3])], &[]).unwrap();
    let mass = 2700.0 * 0.02 * 2.0; // two 1 m^2 panels
    for axis in 0..3 {
        let mt = se.rigid_translation_mass(axis);
        assert!((mt / mass - 1.0).abs() < 1e-10, "rigid mass {mt} vs {mass}");
    }
}

/// Guyan reduction is exact for static loads at the boundary (the constraint modes are the
/// static response): a load on 6 clamped-structure DOFs gives the same boundary displacement.
#[test]
fn guyan_exact_for_boundary_statics_and_cb_bounds() {
    let (k, m) = free_l_plate();
    // clamp the far edge of panel B by removing DOFs of nodes on z = 1
    let n = k.n;
    let fixed: Vec<usize> = (0..n)
        .filter(|d| {
            let node = d / 6;
            node >= 25 && (node - 25) % 4 == 3
        })
        .collect();
    let (kf, mf, map) = hhc::cms::boxbeam::remove_dofs(&k, &m, &fixed);
    let b: Vec<usize> = (6 * 4..6 * 4 + 6).map(|d| map[d].unwrap()).collect(); // node 4 corner
    let o = EigenOptions::new(10);
    let g = reduce(&kf, &mf, &b, Method::Guyan, 0, &o).unwrap();
    let mut f = vec![0.0; kf.n];
    f[b[2]] = 1000.0;
    f[b[4]] = 50.0;
    let xd = dense(&kf)
        .cholesky()
        .unwrap()
        .solve(&DVector::from_vec(f.clone()));
    let xr = g
        .stiffness
        .clone()
        .cholesky()
        .unwrap()
        .solve(&DVector::from_vec(g.reduce_load(&f)));
    for (c, &d) in b.iter().enumerate() {
        assert!((xr[c] - xd[d]).abs() < 1e-9 * xd.amax(), "boundary DOF {c}");
    }
    // Craig-Bampton and Herting frequencies are upper bounds of the full ones (Rayleigh-Ritz)
    let full = lowest_modes(&kf, &mf, &o).unwrap();
    for method in [Method::CraigBampton, Method::Herting] {
        let red = reduce(&kf, &mf, &b, method, 10, &o).unwrap();
        let r = red.modes_free(10).unwrap();
        for i in 0..10 {
            assert!(
                r.lambda[i] >= full.lambda[i] * (1.0 - 1e-9),
                "{method:?} mode {i}"
            );
        }
    }
}

/// Modal damping of the super-element: with the boundary clamped each interior mode has the
/// requested damping ratio.
#[test]
fn superelement_modal_damping_ratio() {
    let (k, m) = free_l_plate();
    let o = EigenOptions::new(12);
    let red = reduce(
        &k,
        &m,
        &(0..6).collect::<Vec<_>>(),
        Method::CraigBampton,
        8,
        &o,
    )
    .unwrap();
    let zeta = [0.02];
    let se =
        SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [0.0; 3])], &zeta).unwrap();
    let nb = 6;
    let nm = se.n_modal;
    let mm = se.mass.view((nb, nb), (nm, nm)).clone_owned();
    let km = se.stiffness.view((nb, nb), (nm, nm)).clone_owned();
    let cm = se.damping.view((nb, nb), (nm, nm)).clone_owned();
    let d = dense_lowest(&km, &mm, nm, -1.0).unwrap();
    for j in 0..nm {
        let psi = d.vectors.column(j);
        let c = psi.dot(&(&cm * psi));
        let w = d.lambda[j].sqrt();
        assert!(
            (c / (2.0 * w) - 0.02).abs() < 1e-9,
            "mode {j}: zeta {}",
            c / (2.0 * w)
        );
    }
    // boundary rows of C are zero, internal force = K q + C q'
    assert_eq!(se.damping.view((0, 0), (nb, nb + nm)).amax(), 0.0);
    let q = vec![1e-3; se.n()];
    let f = se.internal_force(&q, &vec![0.0; se.n()]).unwrap();
    let fk = &se.stiffness * DVector::from_vec(q.clone());
    assert!((DVector::from_vec(f) - fk).amax() <= 1e-12 * se.stiffness.amax());
    assert!(se.internal_force(&q[1..], &q).is_err());
}

/// Bad input: a boundary that does not restrain a free structure (K_II singular), out-of-range
/// and duplicate DOFs, too many modes.
#[test]
fn bad_input_is_reported() {
    let (k, m) = free_l_plate();
    let o = EigenOptions::new(4);
    let e = reduce(&k, &m, &[0, 1, 2], Method::Herting, 4, &o).unwrap_err();
    assert!(
        matches!(e, CmsError::Input(_)) && e.to_string().contains("singular"),
        "{e}"
    );
    assert!(reduce(&k, &m, &[k.n], Method::Guyan, 0, &o)
        .unwrap_err()
        .is_input());
    assert!(reduce(&k, &m, &[0, 0], Method::Guyan, 0, &o)
        .unwrap_err()
        .is_input());
    let b: Vec<usize> = (0..6).collect();
    assert!(reduce(&k, &m, &b, Method::CraigBampton, k.n, &o)
        .unwrap_err()
        .is_input());
    assert!(lowest_modes(&k, &m, &EigenOptions::new(k.n + 1))
        .unwrap_err()
        .is_input());
}
