//! `cable bench --links N [--end free|fixed]`: how fast the model is on this
//! machine, one line per variant, `<variant>: <ns> ns/call`.
//!
//! Each figure is the median over repeated timed batches; a batch is sized to
//! take about 10 ms so that the clock's resolution does not matter.

use std::hint::black_box;
use std::time::{Duration, Instant};

use cable_runtime::{CableModel, CableParams, DynamicCable, End};
use clap::{Arg, ArgMatches, Command};

/// The subcommand's name.
pub const NAME: &str = "bench";

/// The clap definition.
pub fn command() -> Command {
    Command::new(NAME)
        .about("Time one accelerations call of each model variant")
        .long_about(
            "Times `accelerations` for the paper's cable with N links: the compiled-in \
             generated model where there is one (free end: 10, 20, 40, 60, 80, 100, 160, 320 links; fixed: 20, 40, 60, 80, 100, 160, 320), its \
             dense assembly-plus-Cholesky path, and DynamicCable's O(n) and dense \
             paths. Prints `<variant>: <ns> ns/call`, each the median of 15 timed \
             batches of about 10 ms.",
        )
        .arg(
            Arg::new("links")
                .long("links")
                .value_name("N")
                .required(true)
                .value_parser(clap::value_parser!(u32).range(1..=2000))
                .help("Number of links, 1 to 2000"),
        )
        .arg(
            Arg::new("end")
                .long("end")
                .value_name("END")
                .default_value("free")
                .value_parser(["free", "fixed"])
                .help("How the far end is held"),
        )
}

/// Median ns per call of `f` over 15 batches.
fn time(mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut calls = 0u64;
    while start.elapsed() < Duration::from_millis(10) {
        f();
        calls += 1;
    }
    let batch = calls.max(1);
    let mut samples: Vec<f64> = (0..15)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// A fixed, reproducible state: every angle 1 rad off the vertical in turn, rates 0.5.
fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let q = (0..=n)
        .map(|i| ((i * 7) % 13) as f64 * 0.45 - 2.7)
        .collect();
    let qd = (0..=n)
        .map(|i| ((i * 5) % 11) as f64 * 0.18 - 0.9)
        .collect();
    (q, qd)
}

fn variants(model: &dyn CableModel, prefix: &str, lines: &mut Vec<(String, f64)>) {
    let n = model.links();
    let (q, qd) = state(n);
    let mut qdd = vec![0.0; n + 1];
    lines.push((
        prefix.to_string(),
        time(|| model.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd)),
    ));
    if n <= 400 {
        lines.push((
            format!("{prefix}-dense"),
            time(|| {
                let _ = model.accelerations_dense(0.0, black_box(&q), black_box(&qd), &mut qdd);
            }),
        ));
    }
}

/// Runs the benchmark and prints one line per variant.
pub fn run(m: &ArgMatches) -> anyhow::Result<()> {
    let n = *m.get_one::<u32>("links").expect("required") as usize;
    let end: End = m
        .get_one::<String>("end")
        .expect("defaulted")
        .parse()
        .map_err(anyhow::Error::msg)?;
    let params = CableParams::paper(n, end);
    let mut lines = Vec::new();
    match crate::models::compiled(&params) {
        Some(model) => {
            let (model, info) = model?;
            eprintln!("generated: the compiled-in {}", info.name);
            variants(model.as_ref(), "generated", &mut lines);
        }
        None => eprintln!(
            "no generated model is compiled in for {n} links with a {end} end \
             (there are: {}); timing DynamicCable only",
            crate::models::COMPILED
        ),
    }
    variants(&DynamicCable::new(&params)?, "dynamic", &mut lines);
    for (variant, ns) in lines {
        println!("{variant}: {ns:.1} ns/call");
    }
    Ok(())
}
