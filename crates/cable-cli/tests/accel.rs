//! `cable accel` end to end: the binary against the reference data, and its
//! errors on malformed input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use cable_runtime::generated::{Cable60, Cable80};
use cable_runtime::{CableModel, CableParams, DynamicCable, End};

const BIN: &str = env!("CARGO_BIN_EXE_cable");

fn reference(name: &str) -> PathBuf {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/reference"
    ))
    .join(name)
}

fn cable(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"))
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A CSV of numbers, by hand: the header and, per row, the fields as text.
fn split_csv(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = csv.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .expect("a header row")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// The columns `names` of a CSV as numbers, row by row.
fn columns(csv: &str, names: &[String]) -> Vec<Vec<f64>> {
    let (header, rows) = split_csv(csv);
    let at: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("no column {n}"))
        })
        .collect();
    rows.iter()
        .map(|r| {
            at.iter()
                .map(|&i| r[i].parse().unwrap_or_else(|e| panic!("{:?}: {e}", r[i])))
                .collect()
        })
        .collect()
}

fn names(prefix0: &str, prefix: &str, n: usize) -> Vec<String> {
    std::iter::once(prefix0.to_owned())
        .chain((1..=n).map(|i| format!("{prefix}{i}")))
        .collect()
}

/// `q̈` computed in-process with the model the CLI is meant to pick.
fn in_process(n: usize, end: End, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let p = CableParams::paper(n, end);
    let mut qdd = vec![0.0; n + 1];
    match (n, end) {
        (60, End::Free) => Cable60::new(&p)
            .unwrap()
            .accelerations(0.0, q, qd, &mut qdd),
        (80, End::Fixed) => Cable80::new(&p)
            .unwrap()
            .accelerations(0.0, q, qd, &mut qdd),
        _ => DynamicCable::new(&p)
            .unwrap()
            .accelerations(0.0, q, qd, &mut qdd),
    }
    qdd
}

/// Runs `cable accel` on a reference file and checks its output against the
/// file's accelerations (to `tol` relative to the largest |q̈| of the file),
/// and bit for bit against the model evaluated in-process.
fn check_reference(file: &str, n: usize, end: End, tol: f64, model: &str) {
    let path = reference(file);
    let links = n.to_string();
    let out = cable(&[
        "accel",
        "--verbose",
        "--links",
        &links,
        "--end",
        end.name(),
        "--states",
        path.to_str().unwrap(),
    ]);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(out.status.success(), "{file}: {:?}\n{stderr}", out.status);
    assert!(
        stderr.contains(&format!("model {model}")),
        "{file}: expected model {model}: {stderr}"
    );

    let acc = names("ydd", "thdd", n);
    let (header, rows) = split_csv(&stdout);
    assert_eq!(header, acc, "{file}: output header");
    assert_eq!(rows.len(), 10, "{file}: output rows");
    assert!(rows.iter().all(|r| r.len() == n + 1), "{file}: row widths");

    let reference = std::fs::read_to_string(&path).unwrap();
    let want = columns(&reference, &acc);
    let got = columns(&stdout, &acc);
    let scale = want.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let err = want
        .iter()
        .flatten()
        .zip(got.iter().flatten())
        .fold(0.0_f64, |m, (w, g)| m.max((w - g).abs()))
        / scale;
    assert!(
        err <= tol,
        "{file}: error {err:e} > {tol:e} (scale {scale:e})"
    );

    let qs = columns(&reference, &names("y", "th", n));
    let qds = columns(&reference, &names("yd", "thd", n));
    for (row, ((q, qd), g)) in qs.iter().zip(&qds).zip(&got).enumerate() {
        let exact = in_process(n, end, q, qd);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(g),
            bits(&exact),
            "{file}: row {} does not round-trip",
            row + 1
        );
    }
}

#[test]
fn free_n2_matches_the_reference() {
    check_reference("acc_free_n2.csv", 2, End::Free, 1e-12, "DynamicCable");
}

#[test]
fn fixed_n10_matches_the_reference() {
    check_reference("acc_fixed_n10.csv", 10, End::Fixed, 1e-6, "DynamicCable");
}

#[test]
fn free_n60_uses_cable60_and_matches_the_reference() {
    check_reference("acc_free_n60.csv", 60, End::Free, 1e-12, "Cable60");
}

#[test]
fn fixed_n80_uses_cable80_and_matches_the_reference() {
    check_reference("acc_fixed_n80.csv", 80, End::Fixed, 1e-6, "Cable80");
}

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let dir = std::env::temp_dir().join(format!(
            "cable-cli-test-{}-{tag}-{}-{nanos}",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn write(&self, name: &str, contents: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, contents).unwrap();
        path
    }

    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn free_n2() -> String {
    std::fs::read_to_string(reference("acc_free_n2.csv")).unwrap()
}

/// `csv` with field `field` of every line removed.
fn drop_field(csv: &str, field: usize) -> String {
    csv.lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(field);
            f.join(",") + "\n"
        })
        .collect()
}

/// `csv` with line `line` (1-based) rewritten by `edit`.
fn edit_line(csv: &str, line: usize, edit: impl Fn(Vec<&str>) -> Vec<String>) -> String {
    csv.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                edit(l.split(',').collect()).join(",") + "\n"
            } else {
                l.to_owned() + "\n"
            }
        })
        .collect()
}

/// Runs `cable accel --links 2 --end free` on a malformed file, to stdout and
/// with `--out`, and checks the exit code, that nothing was written, and that
/// stderr holds every one of `expect`.
fn check_rejected(tag: &str, contents: &str, expect: &[&str]) {
    let dir = TempDir::new(tag);
    let states = dir.write("states.csv", contents);
    let states = states.to_str().unwrap();
    let base = ["accel", "--links", "2", "--end", "free", "--states", states];

    let out = cable(&base);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{tag}: {stderr}");
    assert!(
        out.stdout.is_empty(),
        "{tag}: stdout {:?}",
        text(&out.stdout)
    );
    assert!(stderr.contains(states), "{tag}: file not named: {stderr}");
    for e in expect {
        assert!(stderr.contains(e), "{tag}: {e:?} not in {stderr:?}");
    }
    assert!(!stderr.contains("panicked"), "{tag}: {stderr}");

    let target = dir.0.join("qdd.csv");
    let out = cable(&[&base[..], &["--out", target.to_str().unwrap()]].concat());
    assert_eq!(
        out.status.code(),
        Some(2),
        "{tag} --out: {}",
        text(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    assert_eq!(
        text(&out.stderr),
        stderr,
        "{tag}: --out changes the message"
    );
    assert!(!target.exists(), "{tag}: --out file created");
    assert_eq!(dir.entries(), ["states.csv"], "{tag}: files left behind");

    // An existing output file is left as it was.
    std::fs::write(&target, "old\n").unwrap();
    let out = cable(&[&base[..], &["--out", target.to_str().unwrap()]].concat());
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    assert_eq!(
        dir.entries(),
        ["qdd.csv", "states.csv"],
        "{tag}: files left behind"
    );
}

#[test]
fn a_missing_column_is_named() {
    // n,end,y,th1,th2,yd,thd1,thd2,...: field 7 is thd2.
    check_rejected(
        "missing",
        &drop_field(&free_n2(), 7),
        &["line 1 (header)", "missing column `thd2`"],
    );
}

#[test]
fn a_bad_number_is_quoted_with_its_row_and_column() {
    // Data row 3 is line 4; field 3 is th1.
    let csv = edit_line(&free_n2(), 4, |mut f| {
        f[3] = "abc";
        f.into_iter().map(str::to_owned).collect()
    });
    check_rejected(
        "number",
        &csv,
        &[
            "data row 3 (line 4)",
            "column `th1`",
            "\"abc\" is not a number",
        ],
    );
}

#[test]
fn a_short_row_is_named_with_its_first_missing_column() {
    // Data row 2 (line 3) keeps n,end,y,th1,th2: `yd` is the first field it lacks.
    let csv = edit_line(&free_n2(), 3, |f| {
        f[..5].iter().map(|s| s.to_string()).collect()
    });
    check_rejected(
        "short",
        &csv,
        &[
            "data row 2 (line 3)",
            "column `yd`",
            "too few fields",
            "has 5",
            "has 12",
        ],
    );
}

#[test]
fn a_non_finite_value_is_rejected() {
    let csv = edit_line(&free_n2(), 11, |mut f| {
        f[5] = "inf";
        f.into_iter().map(str::to_owned).collect()
    });
    check_rejected(
        "inf",
        &csv,
        &[
            "data row 10 (line 11)",
            "column `yd`",
            "\"inf\" is not a finite number",
        ],
    );
}

#[test]
fn an_empty_file_or_missing_header_is_rejected() {
    check_rejected("empty", "", &["the file is empty", "header"]);
    check_rejected("blank", "\n  \n", &["the file is empty"]);
    let (_, body) = free_n2()
        .split_once('\n')
        .map(|(h, b)| (h.to_owned(), b.to_owned()))
        .unwrap();
    check_rejected("headerless", &body, &["line 1", "missing header row"]);
}

#[test]
fn bad_links_and_end_exit_2_with_a_message() {
    let states = reference("acc_free_n2.csv");
    let states = states.to_str().unwrap();
    for (links, end, expect) in [
        ("0", "free", "at least one link"),
        ("abc", "free", "`abc` is not a whole number"),
        ("-3", "free", "--links"),
        ("2", "loose", "[possible values: free, fixed]"),
    ] {
        let out = cable(&["accel", "--links", links, "--end", end, "--states", states]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{links} {end}: {stderr}");
        assert!(out.stdout.is_empty(), "{links} {end}");
        assert!(stderr.contains(expect), "{expect:?} not in {stderr:?}");
    }
}

#[test]
fn out_writes_the_same_as_stdout() {
    let dir = TempDir::new("out");
    let target = dir.0.join("qdd.csv");
    let states = reference("acc_free_n3.csv");
    let args = [
        "accel",
        "--links",
        "3",
        "--end",
        "free",
        "--states",
        states.to_str().unwrap(),
    ];
    let stdout = cable(&args);
    assert!(stdout.status.success());
    let out = cable(&[&args[..], &["--out", target.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(out.stdout.is_empty());
    assert_eq!(std::fs::read(&target).unwrap(), stdout.stdout);
    assert_eq!(dir.entries(), ["qdd.csv"]);
}

#[test]
fn help_describes_the_commands() {
    let top = cable(&["--help"]);
    assert!(top.status.success());
    assert!(text(&top.stdout).contains("accel"));
    let accel = cable(&["accel", "--help"]);
    assert!(accel.status.success());
    let help = text(&accel.stdout);
    for want in [
        "--links",
        "--end",
        "--states",
        "--out",
        "thd1..thdN",
        "ydd,thdd1..thddN",
    ] {
        assert!(help.contains(want), "{want:?} not in accel --help");
    }
    let none = cable(&[]);
    assert_eq!(none.status.code(), Some(2));
}

#[test]
fn a_3d_run_names_the_3d_columns_it_needs() {
    let dir = TempDir::new("3d-columns");
    let planar = dir.0.join("planar.csv");
    std::fs::write(&planar, "y,th1,yd,thd1\n0,0,0,0\n").unwrap();
    let numbers = dir.0.join("numbers.csv");
    std::fs::write(&numbers, "1,2,3\n").unwrap();
    let empty = dir.0.join("empty.csv");
    std::fs::write(&empty, "").unwrap();
    for (file, says) in [
        (
            &planar,
            "missing column `px` (--links 1 --dimensions 3 needs px, py, pz, e1x, e1y, e1z, pxd, pyd, pzd, e1xd, e1yd, e1zd)",
        ),
        (&numbers, "missing header row"),
        (&empty, "the file is empty"),
    ] {
        let out = cable(&[
            "accel",
            "--links",
            "1",
            "--end",
            "free",
            "--dimensions",
            "3",
            "--states",
            file.to_str().unwrap(),
        ]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(says), "{says:?} not in {stderr:?}");
        assert!(stderr.contains("e1zd"), "3D names: {stderr}");
        assert!(!stderr.contains("th1"), "no planar names: {stderr}");
    }
    // The planar hint is unchanged.
    let out = cable(&[
        "accel",
        "--links",
        "2",
        "--end",
        "free",
        "--states",
        numbers.to_str().unwrap(),
    ]);
    assert!(
        text(&out.stderr).contains("y, th1..th2, yd, thd1..thd2"),
        "{}",
        text(&out.stderr)
    );
}
