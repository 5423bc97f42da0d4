//! Wake outputs: VTK PolyData (`.vtp`, ParaView), tip-vortex trajectory CSV, disk inflow CSV.
//! All files are written atomically ([`crate::io::write_atomic`]).
//!
//! - `.vtp` (VTK XML PolyData, ASCII): one polyline per trailed filament (blade-major, root to
//!   tip, youngest node first); point data `circulation` (m^2/s, of the segment behind the node)
//!   and `core_radius` (m), field `blade` and `filament` per line (cell data).
//! - tip trajectory CSV: `blade,wake_age_deg,r_over_r,z_over_r,x_over_r,y_over_r` (hub frame,
//!   divided by R).
//! - disk inflow CSV: `r_over_r,psi_deg,u_m_s,v_m_s,w_m_s,lambda_i` at the hub plane z = 0 on a
//!   polar grid; `lambda_i = -w / (Omega R)` (positive down through the disk).

use super::rotor::FreeWake;
use super::WakeError;
use crate::compute::biot_savart::Points;
use crate::io::write_atomic;
use std::io::Write;
use std::path::Path;

/// Filament polylines: (blade, filament, points, circulation, core radius).
type Line = (usize, usize, Vec<[f64; 3]>, Vec<f64>, Vec<f64>);

fn lines(w: &FreeWake) -> Vec<Line> {
    let nt = w.trailers();
    let mut out = Vec::new();
    for f in 0..w.lattice().n_fil {
        let mut pts = Vec::new();
        let mut g = Vec::new();
        let mut rc = Vec::new();
        for j in 0..w.lattice().count {
            if j > 0 && !w.segment_active(f, j - 1) {
                break;
            }
            pts.push(w.lattice().node(f, j));
            let js = if j + 1 < w.lattice().count && w.segment_active(f, j) {
                j
            } else {
                j.saturating_sub(1)
            };
            g.push(w.trailed_gamma(f, js));
            rc.push(w.core_radius(f, js));
        }
        if pts.len() >= 2 {
            out.push((f / nt, f % nt, pts, g, rc));
        }
    }
    out
}

/// One ASCII `<DataArray {attrs} format="ascii">` element, its values written by `values`.
fn data_array(
    o: &mut dyn Write,
    attrs: &str,
    values: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    writeln!(o, r#"<DataArray {attrs} format="ascii">"#)?;
    values(o)?;
    writeln!(o, "</DataArray>")
}

/// Write the wake geometry as VTK XML PolyData.
pub fn write_vtp(w: &FreeWake, path: &Path) -> anyhow::Result<()> {
    let ls = lines(w);
    write_atomic(path, |o| {
        let npts: usize = ls.iter().map(|l| l.2.len()).sum();
        writeln!(o, r#"<?xml version="1.0"?>"#)?;
        writeln!(
            o,
            r#"<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">"#
        )?;
        writeln!(o, "<PolyData>")?;
        writeln!(
            o,
            r#"<Piece NumberOfPoints="{npts}" NumberOfVerts="0" NumberOfLines="{}" NumberOfStrips="0" NumberOfPolys="0">"#,
            ls.len()
        )?;
        writeln!(o, r#"<PointData Scalars="circulation">"#)?;
        for (name, idx) in [("circulation", 3), ("core_radius", 4)] {
            data_array(o, &format!(r#"type="Float64" Name="{name}""#), |o| {
                for l in &ls {
                    let v = if idx == 3 { &l.3 } else { &l.4 };
                    for x in v {
                        write!(o, "{x:.9e} ")?;
                    }
                    writeln!(o)?;
                }
                Ok(())
            })?;
        }
        writeln!(o, "</PointData>")?;
        writeln!(o, "<CellData>")?;
        for (name, which) in [("blade", 0), ("filament", 1)] {
            data_array(o, &format!(r#"type="Int32" Name="{name}""#), |o| {
                for l in &ls {
                    write!(o, "{} ", if which == 0 { l.0 + 1 } else { l.1 })?;
                }
                writeln!(o)
            })?;
        }
        writeln!(o, "</CellData>")?;
        writeln!(o, "<Points>")?;
        data_array(o, r#"type="Float64" NumberOfComponents="3""#, |o| {
            for l in &ls {
                for p in &l.2 {
                    writeln!(o, "{:.9e} {:.9e} {:.9e}", p[0], p[1], p[2])?;
                }
            }
            Ok(())
        })?;
        writeln!(o, "</Points>")?;
        writeln!(o, "<Lines>")?;
        data_array(o, r#"type="Int64" Name="connectivity""#, |o| {
            let mut k = 0usize;
            for l in &ls {
                for _ in &l.2 {
                    write!(o, "{k} ")?;
                    k += 1;
                }
                writeln!(o)?;
            }
            Ok(())
        })?;
        data_array(o, r#"type="Int64" Name="offsets""#, |o| {
            let mut off = 0usize;
            for l in &ls {
                off += l.2.len();
                write!(o, "{off} ")?;
            }
            writeln!(o)
        })?;
        writeln!(o, "</Lines>")?;
        writeln!(o, "</Piece>")?;
        writeln!(o, "</PolyData>")?;
        writeln!(o, "</VTKFile>")?;
        Ok(())
    })
}

/// Write the tip-vortex trajectory of every blade.
pub fn write_tip_csv(w: &FreeWake, path: &Path) -> anyhow::Result<()> {
    let big_r = w.model().radius_m;
    write_atomic(path, |o| {
        writeln!(o, "blade,wake_age_deg,r_over_r,z_over_r,x_over_r,y_over_r")?;
        for b in 0..w.model().blades {
            for (age, p) in w.tip_vortex(b) {
                writeln!(
                    o,
                    "{},{:.6},{:.8},{:.8},{:.8},{:.8}",
                    b + 1,
                    age.to_degrees(),
                    (p[0] * p[0] + p[1] * p[1]).sqrt() / big_r,
                    p[2] / big_r,
                    p[0] / big_r,
                    p[1] / big_r
                )?;
            }
        }
        Ok(())
    })
}

/// Induced velocity on the disk plane z = 0 on `nr` x `npsi` points (r/R from 0.05 to 1).
pub fn disk_inflow(w: &FreeWake, nr: usize, npsi: usize) -> Result<Vec<[f64; 5]>, WakeError> {
    let big_r = w.model().radius_m;
    let mut pts = Points::default();
    let mut grid = Vec::new();
    for i in 0..nr {
        let x = 0.05 + 0.95 * (i as f64 + 0.5) / nr as f64;
        for k in 0..npsi {
            // Half-way between blades' quarter-chord lines when psi is a blade azimuth.
            let psi = 2.0 * std::f64::consts::PI * (k as f64 + 0.5) / npsi as f64;
            pts.push([x * big_r * psi.cos(), x * big_r * psi.sin(), 0.0]);
            grid.push((x, psi));
        }
    }
    let v = w.induced_at(&pts)?;
    Ok(grid
        .iter()
        .zip(v)
        .map(|(&(x, psi), v)| [x, psi.to_degrees(), v[0], v[1], v[2]])
        .collect())
}

/// Write the disk inflow survey.
pub fn write_disk_csv(w: &FreeWake, path: &Path, nr: usize, npsi: usize) -> anyhow::Result<()> {
    let rows = disk_inflow(w, nr, npsi)?;
    let vt = w.model().tip_speed_m_s();
    write_atomic(path, |o| {
        writeln!(o, "r_over_r,psi_deg,u_m_s,v_m_s,w_m_s,lambda_i")?;
        for r in &rows {
            writeln!(
                o,
                "{:.6},{:.4},{:.6e},{:.6e},{:.6e},{:.6e}",
                r[0],
                r[1],
                r[2],
                r[3],
                r[4],
                -r[4] / vt
            )?;
        }
        Ok(())
    })
}
