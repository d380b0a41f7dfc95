use std::path::PathBuf;

use super::*;
use crate::ScenarioError;
use crate::schema::{HarmonicSpec, HeaveSpec};

fn preset(name: &str) -> Scenario {
    Scenario::preset(name).unwrap_or_else(|| panic!("{name}"))
}

fn spatial(name: &str) -> Scenario {
    let mut s = preset(name);
    s.dimensions = 3;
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

fn harmonic(amplitude: f64, omega: f64) -> Option<HeaveSpec> {
    Some(HeaveSpec::Harmonic(HarmonicSpec {
        amplitude,
        omega,
        phase: 0.0,
    }))
}

/// `text` with the first line starting with `start` replaced by `new`.
fn set(text: &str, start: &str, new: &str) -> String {
    let mut found = false;
    let out: Vec<&str> = text
        .lines()
        .map(|l| {
            if !found && l.starts_with(start) {
                found = true;
                new
            } else {
                l
            }
        })
        .collect();
    assert!(found, "no line starting with `{start}`");
    out.join("\n") + "\n"
}

/// A fresh directory under the system's temporary one.
fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cable-scenario-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_planar_preset_is_valid_in_3d_too() {
    for name in ["paper-free", "paper-fixed", "tether-current"] {
        assert_eq!(fields(&spatial(name)), Vec::<String>::new(), "{name}");
    }
    let mut s = spatial("tether-current");
    s.platform.motion = PlatformMotion::Prescribed;
    s.platform.heave = harmonic(1.0, 0.8);
    assert_eq!(fields(&s), Vec::<String>::new());
}

#[test]
fn dimensions_are_two_or_three() {
    let mut s = preset("paper-free");
    s.dimensions = 4;
    assert_eq!(fields(&s), ["dimensions"]);
    assert!(messages(&s, "dimensions")[0].contains("got 4"));
}

#[test]
fn each_3d_key_with_dimensions_2_is_named_and_asks_for_3() {
    let mut s = preset("paper-free");
    s.water.current_heading = 30.0;
    s.initial.heading = Some(10.0);
    s.initial.swing_rate = 0.1;
    assert_eq!(
        fields(&s),
        [
            "water.current_heading",
            "initial.heading",
            "initial.swing_rate"
        ]
    );
    for field in fields(&s) {
        assert!(
            messages(&s, &field)[0].contains("set `dimensions = 3`"),
            "{field}: {:?}",
            messages(&s, &field)
        );
    }
    // Zeros are the planar model's own values.
    s.water.current_heading = 0.0;
    s.initial.heading = Some(0.0);
    s.initial.swing_rate = 0.0;
    assert_eq!(fields(&s), Vec::<String>::new());
    let mut s = preset("paper-free");
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![vec![1.0, 0.0, 0.0]; 60];
    assert_eq!(fields(&s), ["initial.shape"]);
    let mut s = preset("tether-current");
    s.platform.motion = PlatformMotion::Prescribed;
    s.platform.surge = harmonic(1.0, 0.5);
    s.platform.sway = harmonic(1.0, 0.5);
    assert_eq!(fields(&s), ["platform.surge", "platform.sway"]);
    s.platform.surge = None;
    s.platform.sway = None;
    s.platform.track = Some("track.csv".into());
    assert_eq!(fields(&s), ["platform.track"]);
    assert!(messages(&s, "platform.track")[0].contains("dimensions = 3"));
}

#[test]
fn directions_are_one_per_link_finite_and_not_zero() {
    let mut s = spatial("paper-free");
    s.cable.links = 3;
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![vec![1.0, 0.0, -1.0], vec![0.0, 2.0, 0.0]];
    assert_eq!(fields(&s), ["initial.directions"]);
    assert!(
        messages(&s, "initial.directions")[0].contains("has 2 directions, but the cable has 3")
    );
    s.initial.directions = vec![
        vec![1.0, 0.0, -1.0],
        vec![0.0, 0.0, 0.0],
        vec![f64::NAN, 0.0, 1.0],
    ];
    let m = messages(&s, "initial.directions");
    assert_eq!(m.len(), 2, "{m:?}");
    assert!(m[0].starts_with("link 2: is the zero vector"), "{m:?}");
    assert!(m[1].starts_with("link 3: must be finite"), "{m:?}");
    s.initial.directions[1] = vec![1.0, 0.0];
    s.initial.directions[2] = vec![1e-300, 0.0, 0.0];
    let m = messages(&s, "initial.directions");
    assert_eq!(m.len(), 1, "{m:?}");
    assert!(m[0].starts_with("link 2: has 2 numbers"), "{m:?}");
    s.initial.directions[1] = vec![0.0, 1e300, 0.0];
    assert_eq!(fields(&s), Vec::<String>::new());
    // Many bad links: the first five, and a count.
    s.cable.links = 20;
    s.initial.directions = vec![vec![0.0; 3]; 20];
    let m = messages(&s, "initial.directions");
    assert_eq!(m.len(), 6, "{m:?}");
    assert_eq!(m[5], "and 15 more links like these");
}

#[test]
fn a_direction_folded_back_on_the_one_above_is_refused() {
    let mut s = spatial("paper-free");
    s.cable.links = 3;
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![
        vec![1.0, 1.0, 0.0],
        vec![-3.0, -3.0, 0.0],
        vec![0.0, 0.0, -1.0],
    ];
    let m = messages(&s, "initial.directions");
    assert_eq!(m.len(), 1, "{m:?}");
    assert!(m[0].starts_with("link 2: folded back on link 1"), "{m:?}");
    s.initial.directions[0] = vec![0.0, 0.0, 5.0];
    s.initial.directions[1] = vec![0.0, 1.0, 0.0];
    let m = messages(&s, "initial.directions");
    assert!(m[0].starts_with("link 1: points straight up"), "{m:?}");
    // A bend of 90°, or nearly 180°, is a state like any other.
    s.initial.directions[0] = vec![1.0, 0.0, 0.0];
    s.initial.directions[1] = vec![-1.0, 1e-9, 0.0];
    assert_eq!(fields(&s), Vec::<String>::new());
}

#[test]
fn directions_take_no_angle_rate_and_no_heading() {
    let mut s = spatial("paper-free");
    s.cable.links = 2;
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]];
    s.initial.angle_rate = 0.1;
    s.initial.heading = Some(30.0);
    assert_eq!(fields(&s), ["initial.angle_rate", "initial.heading"]);
    assert!(messages(&s, "initial.angle_rate")[0].contains("swing_rate"));
    // And directions with another shape are refused as angles are.
    let mut s = spatial("paper-free");
    s.initial.directions = vec![vec![1.0, 0.0, 0.0]];
    assert_eq!(fields(&s), ["initial.directions"]);
}

#[test]
fn nan_headings_in_the_file_are_named_with_their_lines() {
    let text = crate::preset_toml("paper-free-3d").unwrap();
    let text = set(text, "heading = ", "heading = nan");
    let text = set(
        &text,
        "gravity = ",
        "gravity = 9.81\ncurrent_heading = -nan",
    );
    let text = set(&text, "swing_rate = ", "swing_rate = inf");
    let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
    let ScenarioError::Invalid { diagnostics, .. } = &e else {
        panic!("{e}");
    };
    let at = |key: &str| text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    let got: Vec<(Option<usize>, Option<&str>)> = diagnostics
        .iter()
        .map(|d| (d.line, d.field.as_deref()))
        .collect();
    assert_eq!(
        got,
        [
            (Some(at("current_heading")), Some("water.current_heading")),
            (Some(at("heading")), Some("initial.heading")),
            (Some(at("swing_rate")), Some("initial.swing_rate")),
        ],
        "{e}"
    );
    assert!(e.to_string().contains("must be finite, got NaN"), "{e}");
}

#[test]
fn a_prescribed_platform_in_3d_needs_a_signal_or_a_track_and_no_initial_y() {
    let mut s = spatial("tether-crossflow");
    s.platform.surge = None;
    s.platform.heave = None;
    assert_eq!(fields(&s), ["platform.motion"]);
    s.platform.sway = harmonic(0.5, 0.5);
    assert_eq!(fields(&s), Vec::<String>::new());
    s.initial.y = 1.0;
    assert_eq!(fields(&s), ["initial.y"]);
    assert!(messages(&s, "initial.y")[0].contains("prescribed path"));
    s.initial.y = 0.0;
    s.platform.motion = PlatformMotion::Heave;
    assert_eq!(fields(&s), ["platform.sway"]);
    assert!(messages(&s, "platform.sway")[0].contains("prescribed"));
    s.platform.motion = PlatformMotion::Prescribed;
    s.platform.surge = harmonic(f64::INFINITY, 0.5);
    assert_eq!(fields(&s), ["platform.surge.amplitude"]);
}

/// A scenario file `s.toml` in `dir` from `tether-crossflow` with the
/// platform's path given by `track.csv` holding `csv`.
fn with_track(dir: &std::path::Path, csv: &str) -> Result<Scenario, ScenarioError> {
    let text = crate::preset_toml("tether-crossflow").unwrap();
    let text = set(text, "surge = ", "track = \"track.csv\"");
    let text = set(&text, "heave = ", "");
    let text = set(&text, "duration = ", "duration = 2.0");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    std::fs::write(dir.join("track.csv"), csv).unwrap();
    Scenario::from_file(&dir.join("s.toml"))
}

#[test]
fn a_track_is_read_beside_the_scenario_file_and_its_errors_name_file_and_row() {
    let dir = temp_dir("track");
    let s = with_track(&dir, "t,x,y,z\n0,0,0,0\n1,1,0,0\n2,2,0.5,-0.1\n").unwrap();
    assert_eq!(s.track_path(), Some(dir.join("track.csv")));
    let text = std::fs::read_to_string(dir.join("s.toml")).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("track = "))
        .unwrap()
        + 1;
    let at = format!("s.toml:{line}: `platform.track`: ");
    let e = |csv: &str| -> (Vec<Option<String>>, String) {
        let e = with_track(&dir, csv).unwrap_err();
        let fields = e.diagnostics().iter().map(|d| d.field.clone()).collect();
        (fields, e.to_string())
    };
    let track = Some("platform.track".to_string());
    for (csv, wanted) in [
        (
            "t,x,y,z\n0,0,0,0\n2,1,0,0\n1,2,0,0\n",
            "row 3 (line 4): t = 1 does not come after",
        ),
        (
            "t,x,y,z\n0,0,0,0\n2,nan,0,0\n",
            "row 2 (line 3): x = NaN is not a finite",
        ),
        ("t,x,y,z\n0,0,0,0\n", "at least 2 rows, found 1"),
        (
            "t,x,y,z\n0,0,0,0\n1,1,1,1\n",
            "covers t = 0 to 1 s, but the run needs t = 0 to 2 s",
        ),
        ("t,x,y,z\n0.5,0,0,0\n3,1,1,1\n", "covers t = 0.5 to 3 s"),
    ] {
        let (fields, message) = e(csv);
        assert_eq!(fields, std::slice::from_ref(&track), "{message}");
        assert!(message.contains(wanted), "{message}");
        assert!(message.contains("track.csv"), "{message}");
        // The line of `track = ` in s.toml.
        assert!(message.contains(&at), "{message}");
    }
    std::fs::remove_file(dir.join("track.csv")).unwrap();
    let e = Scenario::from_file(&dir.join("s.toml"))
        .unwrap_err()
        .to_string();
    let file = dir.join("track.csv").display().to_string();
    assert!(
        e.contains(&format!("{at}{file}: cannot read the file")),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_track_takes_no_signals() {
    let mut s = spatial("tether-crossflow");
    s.platform.track = Some("nowhere.csv".into());
    assert_eq!(fields(&s), ["platform.track"]);
    assert!(messages(&s, "platform.track")[0].contains("not both"));
}

#[test]
fn the_static_shape_in_a_current_lies_in_the_current_s_plane() {
    let mut s = spatial("tether-current");
    s.initial.shape = Shape::Static;
    s.water.current_heading = 90.0;
    assert_eq!(fields(&s), Vec::<String>::new());
    s.initial.heading = Some(450.0);
    assert_eq!(fields(&s), Vec::<String>::new());
    s.initial.heading = Some(30.0);
    assert_eq!(fields(&s), ["initial.heading"]);
    assert!(messages(&s, "initial.heading")[0].contains("hangs downstream"));
    // Without a current any heading goes.
    s.water.current = 0.0;
    assert_eq!(fields(&s), Vec::<String>::new());
    // A fixed end off the current's plane is solved in space.
    let mut s = spatial("paper-fixed");
    s.initial.shape = Shape::Static;
    s.initial.anchor = Some([120.0, -120.0]);
    s.drag = crate::schema::Drag::of(crate::schema::DragModel::Morison);
    s.water.current = 0.3;
    s.water.current_heading = 90.0;
    assert_eq!(fields(&s), Vec::<String>::new());
    s.initial.heading = Some(0.0);
    assert_eq!(fields(&s), Vec::<String>::new());
    assert!(s.static_leaves_plane());
}

#[test]
fn every_problem_of_the_3d_keys_is_reported_together() {
    let text = crate::preset_toml("tether-crossflow").unwrap();
    let text = set(
        text,
        "shape = ",
        "shape = \"directions\"\ndirections = [[0, 0, 0]]",
    );
    let text = set(&text, "current_heading = ", "current_heading = nan");
    let text = set(
        &text,
        "surge = ",
        "surge = { kind = \"harmonic\", amplitude = 1.0, omega = inf }",
    );
    let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
    let fields: Vec<&str> = e
        .diagnostics()
        .iter()
        .filter_map(|d| d.field.as_deref())
        .collect();
    assert_eq!(
        fields,
        [
            "water.current_heading",
            "platform.surge.omega",
            "initial.directions"
        ],
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("has 1 directions, but the cable has 50 links"),
        "{e}"
    );
}
