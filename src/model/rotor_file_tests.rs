//! Tests of the rotor file's structural parts (`model::parts` read through `model::rotor`).

use super::rotor::{RotorModel, UH60A_TOML};

fn with(table_edit: &str) -> Result<RotorModel, String> {
    let text = format!("{}\n{}", UH60A_TOML, table_edit);
    let m: RotorModel = crate::model::parse_toml(&text, "t.toml").map_err(|e| e.0)?;
    m.validate().map_err(|e| e.0)?;
    Ok(m)
}

#[test]
fn embedded_uh60a_loads_with_every_part() {
    let m = RotorModel::load("uh60a").unwrap();
    let p = m.parts().expect("structural parts");
    assert_eq!(p.hinge_offsets(m.hinge_offset_m), (0.381, 0.381));
    assert!(p.damper.is_some());
    // 225,000 lbf/ft = 3.2836e6 N/m
    assert!((m.pitch_link.stiffness_n_per_m() - 3.28357e6).abs() < 1e2);
}

/// Each bad value is reported with its table and key (the TOML tables are appended after the
/// embedded file, so the edits go through `replace` on the text instead).
#[test]
fn bad_parts_name_the_field() {
    let cases = [
        (
            "feathering_spring_n_m_per_rad = 0.0",
            "feathering_spring_n_m_per_rad = -5.0",
            "hinges.feathering_spring_n_m_per_rad",
        ),
        (
            "lag_offset_m = 0.381",
            "lag_offset_m = 9.0",
            "hinges.lag_offset_m",
        ),
        (
            "phi_pl_deg = 31.2",
            "phi_pl_deg = 200.0",
            "servos.phi_pl_deg",
        ),
        (
            "stiffness_lb_per_ft = 225000.0",
            "stiffness_lb_per_ft = -1.0",
            "pitch_link.stiffness_lb_per_ft",
        ),
        (
            "sections = \"uh60a\"",
            "sections = \"s76\"",
            "blade_structure.sections",
        ),
    ];
    for (from, to, field) in cases {
        assert!(UH60A_TOML.contains(from), "{from}");
        let text = UH60A_TOML.replace(from, to);
        let m: RotorModel = crate::model::parse_toml(&text, "t.toml").unwrap();
        let e = m.validate().unwrap_err().0;
        assert!(e.contains(field), "{field}: {e}");
    }
    let e = with("bogus = 1").unwrap_err();
    assert!(e.contains("bogus"), "{e}");
}
