//! Tests of the multibody TOML reader (spec types and their errors).
use super::*;

#[test]
fn unknown_field_and_bad_reference_are_named() {
    let e = ModelFile::parse("[solver]\ndtt = 1\n", "m.toml").unwrap_err();
    assert!(e.0.contains("dtt") && e.0.contains("m.toml"), "{}", e.0);
    let m = ModelFile::parse(
        "[[joint]]\nname = \"j\"\ntype = \"clamp\"\nnode_b = \"nope\"\n",
        "m.toml",
    )
    .unwrap();
    let e = m.build().unwrap_err();
    assert!(e.0.contains("joint 'j'") && e.0.contains("nope"), "{}", e.0);
}

const BASE: &str = "[[node]]\nname = \"n\"\nposition = [0, 0, 0]\n";

fn parse_err(text: &str) -> String {
    ModelFile::parse(&format!("{BASE}{text}"), "m.toml")
        .unwrap_err()
        .0
}

fn joint(kind_and_fields: &str) -> String {
    format!("[[joint]]\nname = \"j\"\nnode_b = \"n\"\n{kind_and_fields}\n")
}

/// The constant-velocity joint is a TOML joint type of its own.
#[test]
fn constant_velocity_joint_parses() {
    let m = ModelFile::parse(
        &format!("{BASE}{}", joint("type = \"constant_velocity\"")),
        "m.toml",
    )
    .unwrap();
    assert_eq!(m.joint[0].kind, JointType::ConstantVelocity {});
}

/// Each `type`, `kind` and `law` parses into its variant with its defaults.
#[test]
fn tagged_tables_parse_into_their_variants() {
    let m = ModelFile::parse(
        &format!(
            "{BASE}{}{}[[force]]\nname = \"s\"\ntype = \"spring_damper\"\nnode_b = \"n\"\n\
             damper = {{ law = \"power\", c = 2, n = 0.5 }}\n\
             [[force]]\nname = \"p\"\ntype = \"point\"\nnode = \"n\"\n\
             scale = {{ kind = \"sine\", amplitude = 1, freq_hz = 2 }}\n",
            joint("type = \"revolute\"\nangle_rad = { kind = \"linear\", rate = 3 }"),
            joint("type = \"prismatic\"\ndisplacement_m = { kind = \"table\", points = [[0, 0], [1, 1e-3]] }")
                .replace("\"j\"", "\"k\"")
        ),
        "m.toml",
    )
    .unwrap();
    assert_eq!(
        m.joint[0].kind,
        JointType::Revolute {
            stiffness_n_m_per_rad: 0.0,
            damping_n_m_s_per_rad: 0.0,
            angle_rad: Some(TimeFnSpec::Linear {
                offset: 0.0,
                rate: 3.0
            }),
        }
    );
    assert_eq!(
        m.joint[1].kind,
        JointType::Prismatic {
            displacement_m: Some(TimeFnSpec::Table {
                points: vec![[0.0, 0.0], [1.0, 1e-3]]
            })
        }
    );
    match &m.force[0].kind {
        ForceType::SpringDamper {
            damper, k_n_per_m, ..
        } => {
            assert_eq!(*k_n_per_m, 0.0);
            assert_eq!(
                *damper,
                Some(DamperSpec::Power {
                    c: 2.0,
                    n: 0.5,
                    v_eps: 1e-3
                })
            );
        }
        o => panic!("{o:?}"),
    }
    match &m.force[1].kind {
        ForceType::Point { scale, force_n, .. } => {
            assert_eq!(*force_n, [0.0; 3]);
            assert_eq!(
                *scale,
                Some(TimeFnSpec::Sine {
                    offset: 0.0,
                    amplitude: 1.0,
                    freq_hz: 2.0,
                    phase: 0.0
                })
            );
        }
        o => panic!("{o:?}"),
    }
    m.build().unwrap();
}

/// A field of another type, an unknown type / kind / law, an unknown field inside a variant
/// (serde's `deny_unknown_fields` through the flattened tag) and a missing field are parse
/// errors naming the file, the item, the field or variant.
#[test]
fn invalid_combinations_are_parse_errors_naming_the_field() {
    for (text, want) in [
        // a field of another joint type
        (
            joint("type = \"clamp\"\nstiffness_n_m_per_rad = 1.0"),
            vec!["joint 'j' (type = \"clamp\")", "`stiffness_n_m_per_rad`", "no fields"],
        ),
        (
            joint("type = \"revolute\"\ndisplacement_m = { kind = \"constant\", value = 1 }"),
            vec!["joint 'j' (type = \"revolute\")", "unknown field `displacement_m`", "angle_rad", "node_b"],
        ),
        // a misspelt field of the variant
        (
            joint("type = \"revolute\"\nstiffnes_n_m_per_rad = 1.0"),
            vec!["joint 'j'", "unknown field `stiffnes_n_m_per_rad`"],
        ),
        // an unknown type
        (
            joint("type = \"hinge\""),
            vec!["joint 'j' (type = \"hinge\")", "unknown variant `hinge`", "`universal`"],
        ),
        (joint(""), vec!["joint 'j'", "missing field `type`"]),
        // time functions: unknown kind, missing and foreign fields
        (
            joint("type = \"revolute\"\nangle_rad = { kind = \"cosine\", rate = 1 }"),
            vec!["joint 'j'", "angle_rad: unknown variant `cosine`", "`sine`"],
        ),
        (
            joint("type = \"revolute\"\nangle_rad = { kind = \"linear\", value = 1 }"),
            vec!["joint 'j'", "angle_rad: unknown field `value`", "`rate`"],
        ),
        (
            joint("type = \"prismatic\"\ndisplacement_m = { kind = \"ramp\", t0 = 0, value = 1 }"),
            vec!["joint 'j'", "displacement_m: missing field `t1`"],
        ),
        // forces
        (
            "[[force]]\nname = \"f\"\ntype = \"point\"\nnode = \"n\"\nk_n_per_m = 1.0\n".into(),
            vec!["force 'f' (type = \"point\")", "unknown field `k_n_per_m`", "force_n"],
        ),
        (
            "[[force]]\nname = \"f\"\ntype = \"spring\"\nnode_b = \"n\"\n".into(),
            vec!["force 'f'", "unknown variant `spring`", "`spring_damper`"],
        ),
        (
            "[[force]]\nname = \"f\"\ntype = \"line_load\"\nbeam = \"b\"\n".into(),
            vec!["force 'f'", "missing field `load`"],
        ),
        (
            "[[force]]\nname = \"f\"\ntype = \"spring_damper\"\nnode_b = \"n\"\n\
             damper = { law = \"quadratic\", c = 1 }\n"
                .into(),
            vec!["force 'f'", "damper: unknown variant `quadratic`", "`power`"],
        ),
        (
            "[[force]]\nname = \"f\"\ntype = \"spring_damper\"\nnode_b = \"n\"\n\
             damper = { law = \"linear\", c = 1, n = 2 }\n"
                .into(),
            vec!["force 'f'", "damper: unknown field `n`"],
        ),
        (
            "[[force]]\nname = \"f\"\ntype = \"spring_damper\"\nnode_b = \"n\"\n\
             damper = { law = \"power\", c = 1 }\n"
                .into(),
            vec!["force 'f'", "damper: missing field `n`"],
        ),
        // section tables
        (
            "[[section_table]]\nname = \"t\"\nbuiltin = \"uh60b\"\n".into(),
            vec!["section_table 't'", "unknown variant `uh60b`", "`uh60a`"],
        ),
        (
            "[[section_table]]\nname = \"t\"\ninterp = \"cubic\"\nrows = []\n".into(),
            vec!["section_table 't'", "unknown variant `cubic`", "`step`"],
        ),
        (
            "[[section_table]]\nname = \"t\"\nbuiltin = \"uh60a\"\nea_n = 1e9\n".into(),
            vec!["section_table 't'", "builtin needs field 'ga_n'"],
        ),
        (
            "[[section_table]]\nname = \"t\"\nbuiltin = \"uh60a\"\nea_n = 1e9\nga_n = 1e8\nrows = []\n".into(),
            vec!["section_table 't'", "builtin and rows are exclusive"],
        ),
        (
            "[[section_table]]\nname = \"t\"\nbuiltin = \"uh60a\"\nea_n = 1e9\nga_n = 1e8\ninterp = \"linear\"\n".into(),
            vec!["section_table 't'", "interp = \"linear\" does not apply"],
        ),
        (
            "[[section_table]]\nname = \"t\"\nga_n = 1e8\nrows = []\n".into(),
            vec!["section_table 't'", "ga_n applies only with builtin"],
        ),
        (
            "[[section_table]]\nname = \"t\"\nrow = []\n".into(),
            vec!["section_table 't'", "unknown field `row`"],
        ),
    ] {
        let e = parse_err(&text);
        assert!(e.contains("m.toml"), "{e}");
        for w in want {
            assert!(e.contains(w), "want {w:?} in: {e}");
        }
    }
}

/// The second joint of two is named (toml's line is that of the list's first header).
#[test]
fn errors_name_the_item() {
    let text = format!(
        "{}{}",
        joint("type = \"clamp\""),
        joint("type = \"revolute\"\nstiffness = 1").replace("\"j\"", "\"k\"")
    );
    let e = parse_err(&text);
    assert!(e.contains("joint 'k'") && !e.contains("joint 'j'"), "{e}");
}

/// A sweep's model (a toml value tree, no source text) names the item the same way.
#[test]
fn value_tree_errors_name_the_item() {
    let t: toml::Table = toml::from_str(&format!("{BASE}{}", joint("type = \"hinge\""))).unwrap();
    let e = toml::Value::Table(t).try_into::<ModelFile>().unwrap_err();
    assert!(
        e.message().contains("joint 'j'") && e.message().contains("unknown variant `hinge`"),
        "{e}"
    );
}
