//! `cable bench` end to end: one `<variant>: <ns> ns/call` line per variant,
//! the generated model where one is compiled in, DynamicCable always.

use crate::common;
use common::{cable, expect_code, text};

/// The `(variant, ns)` pairs of the output, each line checked for the format.
fn lines(stdout: &str) -> Vec<(String, f64)> {
    stdout
        .lines()
        .map(|l| {
            let (variant, rest) = l.split_once(": ").unwrap_or_else(|| panic!("line {l:?}"));
            let ns = rest
                .strip_suffix(" ns/call")
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or_else(|| panic!("line {l:?}"));
            assert!(ns.is_finite() && ns > 0.0, "line {l:?}");
            (variant.to_string(), ns)
        })
        .collect()
}

#[test]
fn bench_prints_one_line_per_variant() {
    let run = cable(&["bench", "--links", "10"]);
    expect_code(&run, 0, "cable bench --links 10");
    let got = lines(&text(&run.stdout));
    let names: Vec<&str> = got.iter().map(|(v, _)| v.as_str()).collect();
    assert_eq!(
        names,
        ["generated", "generated-dense", "dynamic", "dynamic-dense"]
    );
    assert!(text(&run.stderr).contains("compiled-in Free10"));

    // No model compiled in for 7 links: DynamicCable only, and a note why.
    let run = cable(&["bench", "--links", "7", "--end", "fixed"]);
    expect_code(&run, 0, "cable bench --links 7");
    let got = lines(&text(&run.stdout));
    let names: Vec<&str> = got.iter().map(|(v, _)| v.as_str()).collect();
    assert_eq!(names, ["dynamic", "dynamic-dense"]);
    assert!(text(&run.stderr).contains("no generated model is compiled in for 7 links"));
}

#[test]
fn bench_rejects_bad_sizes() {
    for bad in ["0", "5001", "ten"] {
        let run = cable(&["bench", "--links", bad]);
        expect_code(&run, 2, &format!("cable bench --links {bad}"));
        assert!(
            text(&run.stderr).contains("--links"),
            "{}",
            text(&run.stderr)
        );
        assert!(run.stdout.is_empty());
    }
}

/// `--clock cpu` times the thread's CPU time: the same variants, each a
/// positive figure; an unknown clock is a usage error naming the option.
#[test]
fn bench_times_cpu_time() {
    let run = cable(&["bench", "--links", "10", "--clock", "cpu"]);
    expect_code(&run, 0, "cable bench --links 10 --clock cpu");
    let names: Vec<String> = lines(&text(&run.stdout))
        .into_iter()
        .map(|(v, _)| v)
        .collect();
    assert_eq!(
        names,
        ["generated", "generated-dense", "dynamic", "dynamic-dense"]
    );
    let run = cable(&["bench", "--links", "10", "--clock", "sundial"]);
    expect_code(&run, 2, "cable bench --clock sundial");
    assert!(
        text(&run.stderr).contains("--clock"),
        "{}",
        text(&run.stderr)
    );
    assert!(run.stdout.is_empty());
}
