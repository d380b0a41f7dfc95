//! `cable bench --links N [--end free|fixed]`: how fast the model is on this
//! machine, one line per variant, `<variant>: <ns> ns/call`.
//!
//! Each figure is the median over 15 rounds; a round times a batch of every
//! variant in turn, each batch sized to take about 10 ms so that the clock's
//! resolution does not matter, and interleaved so that other load on the
//! machine falls on all variants alike. `--clock cpu` times the thread's CPU
//! time instead of the wall clock: on a machine shared with builds, the
//! time a variant waits for a core then counts for none of them.

use std::hint::black_box;
use std::time::{Duration, Instant};

use cable_runtime::model::params::MAX_LINKS;
use cable_runtime::space::{DynamicCable3, SpatialCable};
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
             paths. Prints `<variant>: <ns> ns/call`, each the median of 15 rounds that \
             time a batch of about 10 ms of every variant in turn, on the wall clock \
             or, with `--clock cpu`, the thread's CPU time.",
        )
        .arg(
            Arg::new("links")
                .long("links")
                .value_name("N")
                .required(true)
                .value_parser(clap::value_parser!(u32).range(1..=MAX_LINKS as i64))
                .help(format!("Number of links, 1 to {MAX_LINKS}")),
        )
        .arg(
            Arg::new("dimensions")
                .long("dimensions")
                .value_name("D")
                .default_value("2")
                .value_parser(["2", "3"])
                .help("3 also times the 3D models against the planar one"),
        )
        .arg(
            Arg::new("clock")
                .long("clock")
                .value_name("CLOCK")
                .default_value("wall")
                .value_parser(["wall", "cpu"])
                .help("wall, or cpu: the thread's CPU time, steadier on a loaded machine"),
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

/// A variant to time: its name and one call.
type Variant<'a> = (String, Box<dyn FnMut() + 'a>);

/// What a batch is timed with.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Clock {
    /// The wall clock.
    Wall(Instant),
    /// The calling thread's CPU time (`CLOCK_THREAD_CPUTIME_ID` on Unix),
    /// exact to the call: `/proc`'s per-thread figures are only brought up to
    /// date at scheduler ticks, a large part of a 10 ms batch.
    Cpu(cpu_time::ThreadTime),
}

impl Clock {
    /// The thread's CPU time now, or why it cannot be read.
    fn thread_time() -> anyhow::Result<cpu_time::ThreadTime> {
        cpu_time::ThreadTime::try_now()
            .map_err(|e| anyhow::anyhow!("--clock cpu: the thread's CPU clock: {e}"))
    }

    /// The clock's reading in ns since its origin, or why it cannot be read.
    fn now(&self) -> anyhow::Result<f64> {
        match self {
            Clock::Wall(origin) => Ok(origin.elapsed().as_secs_f64() * 1e9),
            Clock::Cpu(origin) => {
                Ok(Self::thread_time()?.duration_since(*origin).as_secs_f64() * 1e9)
            }
        }
    }
}

/// Median ns per call of each variant over 15 rounds. A round times one
/// batch of each variant in turn (a batch is sized to about 10 ms), so that
/// a burst of other load on the machine falls on every variant alike and the
/// ratios between them hold.
fn time(variants: &mut [Variant<'_>], clock: Clock) -> anyhow::Result<Vec<f64>> {
    let batches: Vec<u64> = variants
        .iter_mut()
        .map(|(_, f)| {
            let start = Instant::now();
            let mut calls = 0u64;
            while start.elapsed() < Duration::from_millis(10) {
                f();
                calls += 1;
            }
            calls.max(1)
        })
        .collect();
    let mut samples = vec![Vec::with_capacity(15); variants.len()];
    for _ in 0..15 {
        for ((_, f), (batch, out)) in variants.iter_mut().zip(batches.iter().zip(&mut samples)) {
            let t = clock.now()?;
            for _ in 0..*batch {
                f();
            }
            out.push((clock.now()? - t) / *batch as f64);
        }
    }
    Ok(samples
        .into_iter()
        .map(|mut s| {
            s.sort_by(f64::total_cmp);
            s[s.len() / 2]
        })
        .collect())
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

/// The O(n) and dense accelerations of `model` as variants.
fn variants<'a>(model: &'a dyn CableModel, prefix: &str, out: &mut Vec<Variant<'a>>) {
    let n = model.links();
    let (q, qd) = state(n);
    let mut qdd = vec![0.0; n + 1];
    let (q2, qd2, mut qdd2) = (q.clone(), qd.clone(), qdd.clone());
    out.push((
        prefix.to_string(),
        Box::new(move || model.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd)),
    ));
    if n <= 400 {
        out.push((
            format!("{prefix}-dense"),
            Box::new(move || {
                let _ = model.accelerations_dense(0.0, black_box(&q2), black_box(&qd2), &mut qdd2);
            }),
        ));
    }
}

/// A fixed, reproducible, genuinely 3D state: [`state`]'s angles as polar
/// angles, each link turned to its own azimuth, rates in and out of plane.
fn state_3d(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (q, qd) = state(n);
    let mut q3 = vec![0.0, 0.0, -q[0]];
    let mut qd3 = vec![0.0, 0.0, -qd[0]];
    for i in 1..=n {
        let (st, ct) = q[i].sin_cos();
        let (sp, cp) = (0.3 * i as f64).sin_cos();
        q3.extend([st * cp, st * sp, -ct]);
        // θ̇ along ∂e/∂θ plus a swing about the vertical.
        let w = qd[i];
        qd3.extend([
            w * ct * cp - 0.2 * st * sp,
            w * ct * sp + 0.2 * st * cp,
            w * st,
        ]);
    }
    (q3, qd3)
}

/// The 3D accelerations of `model` as a variant.
fn variant_3d<'a>(model: &'a dyn SpatialCable, name: &str, out: &mut Vec<Variant<'a>>) {
    let (q, qd) = state_3d(model.links());
    let mut qdd = vec![0.0; q.len()];
    out.push((
        name.to_string(),
        Box::new(move || model.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd)),
    ));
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
    let generated = match crate::models::compiled(&params) {
        Some(model) => {
            let (model, info) = model?;
            eprintln!("generated: the compiled-in {}", info.name);
            Some(model)
        }
        None => {
            eprintln!(
                "no generated model is compiled in for {n} links with a {end} end \
                 (there are: {}); timing DynamicCable only",
                crate::models::COMPILED
            );
            None
        }
    };
    let dynamic = DynamicCable::new(&params)?;
    let spatial = DynamicCable3::new(&params)?;
    let three = m.get_one::<String>("dimensions").map(String::as_str) == Some("3");
    let generated_3d = match three.then(|| crate::models::compiled_3d(&params)).flatten() {
        Some(model) => Some(model?.0),
        None if three => {
            eprintln!(
                "no generated 3D model is compiled in for {n} links (there are: {}); \
                 timing DynamicCable3 only",
                crate::models::COMPILED_3D
            );
            None
        }
        None => None,
    };
    let mut list = Vec::new();
    if let Some(model) = &generated {
        variants(model.as_ref(), "generated", &mut list);
    }
    variants(&dynamic, "dynamic", &mut list);
    if let Some(model) = &generated_3d {
        variant_3d(model.as_ref(), "generated-3d", &mut list);
    }
    if three {
        variant_3d(&spatial, "dynamic-3d", &mut list);
    }
    let clock = match m.get_one::<String>("clock").map(String::as_str) {
        // Read here, before anything is timed: a clock that cannot be read
        // fails at once.
        Some("cpu") => Clock::Cpu(Clock::thread_time()?),
        _ => Clock::Wall(Instant::now()),
    };
    let ns = time(&mut list, clock)?;
    let lines: String = list
        .iter()
        .zip(ns)
        .map(|((variant, _), ns)| format!("{variant}: {ns:.1} ns/call\n"))
        .collect();
    crate::output::print(&lines, "")?;
    Ok(())
}
