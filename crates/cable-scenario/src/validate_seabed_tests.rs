use super::*;
use crate::ScenarioError;
use crate::schema::{EndSpec, ForcingSpec, PlatformMotion, SeabedSpec};

fn preset(name: &str) -> Scenario {
    Scenario::preset(name).unwrap_or_else(|| panic!("{name}"))
}

/// A bed `depth` down with every other key at its default.
fn bed(depth: f64) -> SeabedSpec {
    SeabedSpec {
        depth,
        slope: [0.0, 0.0],
        stiffness: 3e6,
        damping: 3e5,
        friction: 0.0,
        friction_axial: None,
        friction_velocity: 0.01,
    }
}

/// `name` with a bed `depth` down.
fn on_bed(name: &str, depth: f64) -> Scenario {
    let mut s = preset(name);
    s.seabed = Some(bed(depth));
    s
}

/// The fields of `s`'s problems, in order.
fn fields(s: &Scenario) -> Vec<String> {
    match s.validate() {
        Ok(()) => Vec::new(),
        Err(problems) => problems.into_iter().map(|p| p.field).collect(),
    }
}

/// The messages of `s`'s problems about `field`.
fn messages(s: &Scenario, field: &str) -> Vec<String> {
    s.validate()
        .err()
        .unwrap_or_default()
        .into_iter()
        .filter(|p| p.field == field)
        .map(|p| p.message)
        .collect()
}

/// The preset's TOML with `[seabed]`'s `key = …` line replaced by `line`.
fn with_seabed_line(name: &str, key: &str, line: &str) -> String {
    let text = crate::preset_toml(name).unwrap();
    let mut in_bed = false;
    let mut found = false;
    let out: Vec<&str> = text
        .lines()
        .map(|l| {
            if l.starts_with('[') {
                in_bed = l == "[seabed]";
            }
            if in_bed && !found && l.starts_with(&format!("{key} = ")) {
                found = true;
                line
            } else {
                l
            }
        })
        .collect();
    assert!(found, "no `{key}` in [seabed]");
    out.join("\n") + "\n"
}

/// `(line, field)` of each diagnostic of `text`.
fn located(text: &str) -> Vec<(Option<usize>, Option<String>)> {
    let e = Scenario::from_toml(text, "s.toml").unwrap_err();
    e.diagnostics()
        .iter()
        .map(|d| (d.line, d.field.clone()))
        .collect()
}

/// The 1-based line of `[seabed]`'s `key`.
fn line_of(text: &str, key: &str) -> usize {
    let bed = text.find("[seabed]").unwrap();
    let at = bed + text[bed..].find(&format!("\n{key} = ")).unwrap() + 1;
    text[..at].matches('\n').count() + 1
}

#[test]
fn the_presets_start_on_the_bed_and_end_at_the_anchor() {
    let s = preset("mooring-seabed");
    let [x, z] = s.anchor().unwrap();
    assert!(
        (x - 200.0).abs() < 1e-9 && (z + 100.0).abs() < 1e-9,
        "{x} {z}"
    );
    let p = s.params().unwrap();
    let nodes = s.start_nodes(&p).unwrap();
    let bed = p.seabed.unwrap();
    // 37 links hang, 23 lie on the bed from the touchdown at x = 108.
    assert!((nodes[37][0] - 108.0).abs() < 1e-9, "{:?}", nodes[37]);
    for (j, node) in nodes.iter().enumerate() {
        let d = bed.penetration(*node);
        if j >= 37 {
            assert!(d.abs() < 1e-9, "node {j}: {d}");
        } else {
            assert!(d < -1e-3, "node {j}: {d}");
        }
    }
    let s3 = preset("mooring-seabed-3d");
    let [x, y, z] = s3.anchor_3d().unwrap();
    assert!(
        (x - 200.0).abs() < 1e-9 && y.abs() < 1e-9 && (z + 100.0).abs() < 1e-9,
        "{x} {y} {z}"
    );
    let p3 = s3.params().unwrap();
    let nodes = s3.start_nodes(&p3).unwrap();
    assert!((nodes[37][0] - 108.0).abs() < 1e-9, "{:?}", nodes[37]);
    assert!(nodes[37..].iter().all(|n| (n[2] + 100.0).abs() < 1e-9));
    // The hang-off starts where the prescribed heave does.
    assert!(
        (nodes[0][2] + 0.41750478397894686).abs() < 1e-12,
        "{:?}",
        nodes[0]
    );
}

#[test]
fn the_keys_become_the_runtime_s_seabed() {
    let p = preset("mooring-seabed").params().unwrap();
    let expected = Seabed {
        depth: 100.0,
        friction: 0.5,
        friction_axial: 0.5,
        ..Seabed::default()
    };
    assert_eq!(p.seabed, Some(expected));
    assert_eq!(preset("paper-fixed").params().unwrap().seabed, None);
    let mut s = on_bed("paper-fixed", 120.0);
    s.seabed = Some(SeabedSpec {
        slope: [0.01, 0.0],
        friction: 0.3,
        friction_axial: Some(0.1),
        ..bed(120.0)
    });
    s.end = EndSpec::Fixed {
        contact_area: Some(2.5),
    };
    let b = s.params().unwrap().seabed.unwrap();
    assert_eq!(
        (b.slope, b.friction, b.friction_axial, b.end_area),
        ([0.01, 0.0], 0.3, 0.1, Some(2.5))
    );
}

/// The `[seabed]` and `[end]` tables of TOML text.
fn bed_and_end(text: &str) -> String {
    let table = |name: &str| {
        let start = text.find(&format!("[{name}]")).unwrap_or(text.len());
        let rest = &text[start..];
        let end = rest[1..].find("\n[").map_or(rest.len(), |i| i + 2);
        rest[..end].to_string()
    };
    table("seabed") + &table("end")
}

#[test]
fn to_toml_writes_the_bed_without_its_defaults_and_reads_it_back() {
    let mut s = on_bed("paper-fixed", 120.0);
    let text = s.to_toml();
    let tables = bed_and_end(&text);
    assert_eq!(
        tables, "[seabed]\ndepth = 120.0\n\n[end]\nkind = \"fixed\"\n\n",
        "{text}"
    );
    assert_eq!(Scenario::from_toml(&text, "s").unwrap(), s);
    s.seabed = Some(SeabedSpec {
        slope: [0.02, 0.0],
        stiffness: 1e5,
        damping: 0.0,
        friction: 0.4,
        friction_axial: Some(0.4),
        friction_velocity: 0.1,
        ..bed(120.0)
    });
    s.end = EndSpec::Fixed {
        contact_area: Some(1.0),
    };
    let text = s.to_toml();
    let tables = bed_and_end(&text);
    for key in [
        "slope = [",
        "stiffness = 100000.0",
        "damping = 0.0",
        "friction = 0.4",
        "friction_axial = 0.4",
        "friction_velocity = 0.1",
        "contact_area = 1.0",
    ] {
        assert!(tables.contains(key), "{key} in\n{text}");
    }
    assert_eq!(Scenario::from_toml(&text, "s").unwrap(), s);
}

#[test]
fn unknown_and_missing_keys_of_the_bed_are_named() {
    let text = with_seabed_line("mooring-seabed", "damping", "dampng = 3e5");
    assert_eq!(
        located(&text),
        [(Some(line_of(&text, "dampng")), Some("seabed.dampng".into()))]
    );
    let text = with_seabed_line("mooring-seabed", "depth", "");
    let got = located(&text);
    assert_eq!(got[0].1.as_deref(), Some("seabed.depth"), "{got:?}");
    let text = with_seabed_line("mooring-seabed", "slope", "slope = [0.0, 0.0, 1.0]");
    let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
    assert_eq!(e.field(), Some("seabed.slope"), "{e}");
    assert!(e.to_string().contains("exactly two numbers"), "{e}");
}

#[test]
fn each_bad_value_is_named_with_its_line_and_all_are_reported() {
    let text = crate::preset_toml("mooring-seabed").unwrap();
    let mut text = text.to_string();
    for (key, line) in [
        ("stiffness", "stiffness = -1.0"),
        ("damping", "damping = -3e5"),
        ("slope", "slope = [nan, 0.0]"),
        ("friction", "friction = -0.5"),
        ("friction_velocity", "friction_velocity = 0.0"),
    ] {
        text = text.replace(
            &text
                .lines()
                .skip_while(|l| *l != "[seabed]")
                .find(|l| l.starts_with(&format!("{key} = ")))
                .unwrap()
                .to_string(),
            line,
        );
    }
    let text = text.replace("# friction_axial = 0.5 ", "friction_axial = -0.1 ");
    let text = text.replace("length = 240.0", "length = -240.0");
    let got = located(&text);
    let mut want = vec![(
        Some(text.lines().position(|l| l.starts_with("length")).unwrap() + 1),
        Some("cable.length".to_string()),
    )];
    for key in [
        "slope",
        "stiffness",
        "damping",
        "friction",
        "friction_axial",
        "friction_velocity",
    ] {
        want.push((Some(line_of(&text, key)), Some(format!("seabed.{key}"))));
    }
    assert_eq!(got, want);
    let e = Scenario::from_toml(&text, "s.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`seabed.slope`: must be finite, got [NaN, 0]"),
        "{e}"
    );
    assert!(
        e.contains("`seabed.friction_velocity`: must be positive and finite, got 0"),
        "{e}"
    );
}

#[test]
fn the_depth_must_be_positive_and_finite() {
    for depth in [0.0, -5.0, f64::INFINITY, f64::NAN] {
        assert_eq!(
            fields(&on_bed("paper-fixed", depth)),
            ["seabed.depth"],
            "{depth}"
        );
    }
}

#[test]
fn a_bed_sloping_along_y_is_for_the_3d_model() {
    let mut s = on_bed("paper-fixed", 120.0);
    s.seabed.as_mut().unwrap().slope = [0.0, 0.1];
    assert_eq!(fields(&s), ["seabed.slope"]);
    assert!(messages(&s, "seabed.slope")[0].contains("dimensions = 3"));
    s.dimensions = 3;
    // The anchor at y = 0 is where the bed is still 120 m down.
    assert_eq!(fields(&s), Vec::<String>::new());
    s.dimensions = 2;
    s.seabed.as_mut().unwrap().slope = [0.1, 0.0];
    // 120 m out, the bed rises 12 m: the anchor is in it, node 77 too deep.
    assert_eq!(fields(&s), ["initial.shape"]);
}

#[test]
fn a_contact_area_needs_a_bed_and_no_negative_value() {
    let mut s = preset("paper-fixed");
    s.end = EndSpec::Fixed {
        contact_area: Some(1.0),
    };
    assert_eq!(fields(&s), ["end.contact_area"]);
    assert!(messages(&s, "end.contact_area")[0].contains("[seabed]"));
    s.seabed = Some(bed(120.0));
    assert_eq!(fields(&s), Vec::<String>::new());
    s.end = EndSpec::Fixed {
        contact_area: Some(-1.0),
    };
    assert_eq!(fields(&s), ["end.contact_area"]);
}

#[test]
fn a_fixed_end_anchored_above_the_bed_is_refused_with_its_height() {
    // paper-fixed's L ends at (120, −120).
    assert_eq!(fields(&on_bed("paper-fixed", 120.0)), Vec::<String>::new());
    let s = on_bed("paper-fixed", 150.0);
    assert_eq!(fields(&s), ["initial"]);
    let m = &messages(&s, "initial")[0];
    assert!(
        m.contains("at (x, z) = (120, -120) m, is 30 m above the seabed"),
        "{m}"
    );
    // Within the tolerance, and below it, the anchor is on or in the bed.
    assert_eq!(
        fields(&on_bed("paper-fixed", 120.0 + 0.5e-6)),
        Vec::<String>::new()
    );
    assert_eq!(fields(&on_bed("paper-fixed", 119.95)), Vec::<String>::new());
    let mut s = on_bed("paper-fixed", 150.0);
    s.dimensions = 3;
    let m = &messages(&s, "initial")[0];
    assert!(m.contains("(x, y, z) = (120, 0, -120) m"), "{m}");
}

#[test]
fn a_start_below_the_bed_names_the_first_node_and_its_depth() {
    // tether-current hangs straight down in 2 m links, node j at z = −2j.
    let s = on_bed("tether-current", 50.0);
    assert_eq!(fields(&s), ["initial.shape"]);
    let m = &messages(&s, "initial.shape")[0];
    assert!(m.contains("node 26 "), "{m}");
    assert!(
        m.contains("is at (x, z) = (0, -52) m, 2 m below the bed"),
        "{m}"
    );
    assert_eq!(
        fields(&on_bed("tether-current", 99.95)),
        Vec::<String>::new()
    );
    let m = &messages(&on_bed("tether-current", 99.85), "initial.shape")[0];
    assert!(m.contains("node 50, the end,"), "{m}");
    // A fixed end's anchor may lie in the bed; the nodes above it may not.
    let s = on_bed("paper-fixed", 110.0);
    assert_eq!(fields(&s), ["initial.shape"]);
    assert!(messages(&s, "initial.shape")[0].contains("node 77 "));
    // The 3D start, and `directions`.
    let mut s = on_bed("tether-current", 50.0);
    s.dimensions = 3;
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![vec![0.0, 1.0, -1.0]; 50];
    assert_eq!(fields(&s), ["initial.directions"]);
    let m = &messages(&s, "initial.directions")[0];
    assert!(m.contains("node 36 "), "{m}");
}

#[test]
fn the_static_shape_with_a_bed_has_its_anchor_checked() {
    let mut s = on_bed("paper-fixed", 120.0);
    s.initial.shape = Shape::Static;
    s.initial.anchor = Some([120.0, -120.0]);
    assert!(fields(&s).is_empty(), "{:?}", fields(&s));
    s.initial.anchor = Some([120.0, -100.0]);
    assert_eq!(fields(&s), ["initial.anchor"]);
    assert!(messages(&s, "initial.anchor")[0].contains("20 m above the seabed"));
    s.dimensions = 3;
    assert_eq!(fields(&s), ["initial.anchor"]);
}

/// A static start's anchor may lie in the bed no deeper than a geometric
/// start's nodes: 50 m under it the static solve returned a 77 MN answer.
#[test]
fn a_static_anchor_deep_in_the_bed_is_refused() {
    let mut s = preset("mooring-seabed");
    s.initial.shape = Shape::Static;
    s.initial.angles.clear();
    s.initial.anchor = Some([200.0, -100.05]);
    assert!(fields(&s).is_empty(), "{:?}", fields(&s));
    s.initial.anchor = Some([200.0, -150.0]);
    assert_eq!(fields(&s), ["initial.anchor"]);
    let m = &messages(&s, "initial.anchor")[0];
    assert!(m.contains("50 m below the seabed"), "{m}");
    s.dimensions = 3;
    assert_eq!(fields(&s), ["initial.anchor"]);
}

/// A slope whose square overflows passed every check (the start below the
/// bed was measured as 0 m); any slope steeper than 10 is refused.
#[test]
fn a_wall_of_a_bed_is_refused() {
    let mut s = preset("mooring-seabed");
    for slope in [[1e300, 0.0], [1e200, 0.0], [10.5, 0.0]] {
        s.seabed.as_mut().unwrap().slope = slope;
        assert_eq!(fields(&s), ["seabed.slope"], "{slope:?}");
        assert!(messages(&s, "seabed.slope")[0].contains("steeper than a gradient of 10"));
    }
    s.dimensions = 3;
    s.seabed.as_mut().unwrap().slope = [8.0, -8.0];
    assert_eq!(fields(&s), ["seabed.slope"]);
    s.seabed.as_mut().unwrap().slope = [0.0, 10.0];
    assert!(
        !fields(&s).contains(&"seabed.slope".to_string()),
        "{:?}",
        fields(&s)
    );
}

#[test]
fn a_bad_start_is_reported_only_once_the_rest_is_good() {
    let mut s = on_bed("paper-fixed", 150.0);
    s.simulation.dt = 0.0;
    assert_eq!(fields(&s), ["simulation.dt"]);
}

#[test]
fn the_file_names_the_start_s_fields_at_their_tables() {
    let text = with_seabed_line("mooring-seabed", "depth", "depth = 99.0");
    let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
    let ScenarioError::Invalid { diagnostics, .. } = &e else {
        panic!("{e}");
    };
    assert_eq!(diagnostics.len(), 1, "{e}");
    assert_eq!(diagnostics[0].field.as_deref(), Some("initial.shape"));
    let shape = text
        .lines()
        .position(|l| l.starts_with("shape = "))
        .unwrap()
        + 1;
    assert_eq!(diagnostics[0].line, Some(shape), "{e}");
    let text = with_seabed_line("mooring-seabed", "depth", "depth = 101.0");
    let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
    assert_eq!(e.field(), Some("initial"), "{e}");
    let initial = text.lines().position(|l| l == "[initial]").unwrap() + 1;
    assert_eq!(e.diagnostics()[0].line, Some(initial), "{e}");
}

/// Under a prescribed heave the static shape, anchor and all, is moved to
/// the hang-off's start (the JONSWAP heave starts 0.42 m down), so the
/// anchor is checked against the bed where the run holds it, in 2D as in
/// 3D. The planar check compared `initial.anchor` itself with the bed: it
/// passed an anchor given on the bed, which the run then held 0.42 m inside
/// it (a 50 kN static anchor force), and refused the one the note suggests.
#[test]
fn under_a_prescribed_heave_the_anchor_is_checked_where_the_run_holds_it() {
    let mut s = preset("mooring-seabed-3d");
    s.initial.shape = Shape::Static;
    s.initial.angles.clear();
    s.platform.sway = None;
    let (p0, _) = s.prescribed_start().unwrap().unwrap();
    assert!(p0[2] < -0.4, "the heave starts the hang-off down: {p0:?}");
    for dimensions in [2, 3] {
        s.dimensions = dimensions;
        s.initial.anchor = Some([200.0, -100.0]);
        assert_eq!(fields(&s), ["initial.anchor"], "{dimensions}D");
        let m = &messages(&s, "initial.anchor")[0];
        assert!(m.contains("below the seabed"), "{dimensions}D: {m}");
        s.initial.anchor = Some([200.0, -100.0 - p0[2]]);
        assert!(fields(&s).is_empty(), "{dimensions}D: {:?}", fields(&s));
    }
}

/// RK4 on the bed: a `dt` beyond the stable step of a grounded node's
/// contact (`mooring-seabed`: 2.78 over the damping's 2 423 /s, 1.15 ms) is
/// refused, naming `simulation.dt`; at 2 ms the run had "completed" with
/// 1e8 J of kinetic energy. Half that step checks, and without a bed the
/// same `dt` does too.
#[test]
fn an_rk4_step_beyond_the_contact_s_stability_is_refused() {
    let mut s = preset("mooring-seabed");
    s.simulation.integrator = IntegratorKind::Rk4;
    s.simulation.dt = 2e-3;
    assert_eq!(fields(&s), ["simulation.dt"]);
    let m = &messages(&s, "simulation.dt")[0];
    assert!(m.contains("stable step") && m.contains("1.147e-3"), "{m}");
    s.simulation.dt = 5e-4;
    assert!(fields(&s).is_empty(), "{:?}", fields(&s));
    s.simulation.dt = 2e-3;
    s.seabed = None;
    assert!(
        !fields(&s).contains(&"simulation.dt".to_string()),
        "{:?}",
        fields(&s)
    );
}

/// A key a fixed end has not (`added_mass`, `drag_area`) is named at its own
/// line, as `mass` and `density` are, not at `[end]`'s.
#[test]
fn a_fixed_end_s_foreign_keys_are_named_at_their_lines() {
    let text = crate::preset_toml("mooring-seabed").unwrap();
    for key in ["added_mass", "drag_area", "mass"] {
        let with = text.replace(
            "kind = \"fixed\"",
            &format!("kind = \"fixed\"\n{key} = 5.0"),
        );
        let line = with[..with.find(&format!("\n{key} = 5.0")).unwrap() + 1]
            .matches('\n')
            .count()
            + 1;
        assert_eq!(
            located(&with),
            [(Some(line), Some(format!("end.{key}")))],
            "{key}"
        );
    }
}

/// A wave force on a platform that does not answer it (held, or moved as
/// prescribed) is an error: it ran as if absent, while run.json recorded it.
#[test]
fn a_wave_force_on_a_platform_that_cannot_answer_it_is_refused() {
    let heaving = preset("mooring-seabed");
    assert_eq!(fields(&heaving), Vec::<String>::new());
    let mut held = heaving.clone();
    held.platform.motion = PlatformMotion::Fixed;
    assert_eq!(fields(&held), ["platform.forcing"]);
    assert!(messages(&held, "platform.forcing")[0].contains("`motion = \"heave\"` only"));
    held.platform.forcing = ForcingSpec::None {};
    assert_eq!(fields(&held), Vec::<String>::new());
    let mut moved = preset("mooring-seabed-3d");
    assert_eq!(fields(&moved), Vec::<String>::new());
    moved.platform.forcing = heaving.platform.forcing;
    assert_eq!(fields(&moved), ["platform.forcing"]);
}
