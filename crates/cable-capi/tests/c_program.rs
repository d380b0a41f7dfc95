//! The C program `tests/c/toy_vessel.c`, compiled with `cc` and linked
//! against this crate's shared library, couples the cable to a toy vessel;
//! the same loop on the Rust stepper gives the same bits.

use std::path::{Path, PathBuf};
use std::process::Command;

use cable_runtime::coupling::Coupled;
use cable_scenario::Scenario;

const DT: f64 = 0.05;
const MASS: f64 = 2.0e4;
const SPRING: [f64; 3] = [2.0e3, 2.0e3, 5.0e4];
const DAMPER: [f64; 3] = [1.0e3, 1.0e3, 4.0e3];
const STEPS: usize = 40;

fn dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The directory holding `libcable_capi.so`, built beside this test.
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    [deps, deps.parent().unwrap()]
        .into_iter()
        .find(|d| d.join("libcable_capi.so").exists())
        .unwrap_or_else(|| panic!("no libcable_capi.so beside {}", exe.display()))
        .to_path_buf()
}

fn bits(name: &str, v: &[f64]) -> String {
    let mut s = format!(" {name}");
    for x in v {
        s += &format!(" {:016x}", x.to_bits());
    }
    s
}

fn accel(f: &[f64], x: &[f64; 3], v: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (f[i] - SPRING[i] * x[i] - DAMPER[i] * v[i]) / MASS)
}

/// toy_vessel.c's `step`, operation for operation.
fn step(c: &mut Coupled, t: f64, t1: f64, x: &mut [f64; 3], v: &mut [f64; 3], f: &mut Vec<f64>) {
    let a = accel(f, x, v);
    let mut v1: [f64; 3] = std::array::from_fn(|i| v[i] + DT * a[i]);
    let mut x1: [f64; 3] = std::array::from_fn(|i| x[i] + DT * v1[i]);
    let a1 = accel(f, &x1, &v1);
    let guess = c.step(t, t1 - t, &x1, &v1, &a1).unwrap();
    let ac = accel(&guess, &x1, &v1);
    for i in 0..3 {
        v1[i] = v[i] + DT * 0.5 * (a[i] + ac[i]);
        x1[i] = x[i] + DT * 0.5 * (v[i] + v1[i]);
    }
    let a1 = accel(&guess, &x1, &v1);
    *f = c.step(t, t1 - t, &x1, &v1, &a1).unwrap();
    *x = x1;
    *v = v1;
}

/// What the C program prints, from the Rust stepper.
fn expected(scenario: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(scenario).unwrap();
    let mut c = Scenario::from_toml(&text, "toy_vessel.toml")
        .unwrap()
        .coupled()
        .unwrap();
    let (mut x, mut v, mut f) = ([0.0; 3], [0.5, 0.2, 0.3], vec![0.0; 3]);
    let mut lines = Vec::new();
    let mut t = 0.0;
    for k in 1..=STEPS {
        let t1 = k as f64 * DT;
        step(&mut c, t, t1, &mut x, &mut v, &mut f);
        t = t1;
        lines.push(format!("step {k}{}{}", bits("x", &x), bits("f", &f)));
    }
    lines.push(format!("stiffness{}", bits("K", &c.stiffness().unwrap())));
    lines.push("replayed from the checkpoint: identical".into());
    lines
}

#[test]
fn the_c_program_couples_a_toy_vessel_bit_for_bit() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("toy_vessel");
    let lib = library_dir();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let compiled = Command::new(&cc)
        .args([
            "-std=c11",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-ffp-contract=off",
        ])
        .arg("-I")
        .arg(dir().join("include"))
        .arg(dir().join("tests/c/toy_vessel.c"))
        .arg("-o")
        .arg(&out)
        .arg("-L")
        .arg(&lib)
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-lcable_capi")
        .status()
        .unwrap_or_else(|e| {
            panic!("cannot run `{cc}` ({e}): `cargo xtask test` installs a C compiler")
        });
    assert!(compiled.success(), "{cc} failed on tests/c/toy_vessel.c");
    let scenario = dir().join("tests/c/toy_vessel.toml");
    let run = Command::new(&out).arg(&scenario).output().unwrap();
    let stdout = String::from_utf8(run.stdout).unwrap();
    assert!(
        run.status.success(),
        "toy_vessel failed: {}\n{stdout}",
        String::from_utf8_lossy(&run.stderr)
    );
    let got: Vec<&str> = stdout.lines().collect();
    let want = expected(&scenario);
    assert_eq!(got.len(), want.len(), "{stdout}");
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g, w);
    }
    // The vessel moved and the cable pulled: the comparison is not of zeros.
    let f_last = want[STEPS - 1].split(" f ").nth(1).unwrap();
    assert_ne!(f_last, "0000000000000000 0000000000000000 0000000000000000");
}
