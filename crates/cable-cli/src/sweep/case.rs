//! One case of a sweep: the base scenario with some keys set, simulated by
//! the run core, reduced to a summary row (and its files kept on request).
//! Public, so that the Python front runs one case per task and gets the
//! same rows as `cable sweep`.

use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cable_scenario::output::{Csv, series};
use cable_scenario::{RunFlags, Scenario, ScenarioError};

use crate::simulation::{self, Columns, Error, Halt, Hooks, Sink, Status};

/// A sweep's base scenario, as a TOML document whose keys the cases set.
#[derive(Debug, Clone)]
pub struct Base {
    table: toml::Table,
    /// The text it was read from, for its problems' lines.
    text: String,
    /// Names it in errors (the file, the preset).
    source: String,
    /// Where its relative paths (`platform.track`) are read from.
    source_dir: Option<PathBuf>,
}

impl Base {
    /// A preset by name, else a scenario file (as `cable run` takes them).
    pub fn load(arg: &str) -> Result<Base, Error> {
        if let Some(text) = cable_scenario::preset_toml(arg) {
            return Base::from_toml(text, arg);
        }
        let path = Path::new(arg);
        if !path.is_file() {
            // `run::load`'s message naming the presets.
            crate::run::load(arg)?;
        }
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Unreadable {
            file: arg.to_owned(),
            message: e.to_string(),
        })?;
        let mut base = Base::from_toml(&text, arg)?;
        base.source_dir = Some(Scenario::source_dir_of(path));
        Ok(base)
    }

    /// Scenario text; `source` names it in errors. It must read as a
    /// scenario (known keys, right types); its values are checked per case.
    pub fn from_toml(text: &str, source: &str) -> Result<Base, Error> {
        Scenario::parse(text, source)?;
        let table = toml::from_str(text).map_err(|e| {
            ScenarioError::single(source, None, format!("not a TOML table: {}", e.message()))
        })?;
        Ok(Base {
            table,
            text: text.to_owned(),
            source: source.to_owned(),
            source_dir: None,
        })
    }

    /// The base's own problems as a run with `flags` would find them, with
    /// their lines in its text (none if it is valid).
    pub fn problems(&self, flags: &RunFlags) -> Vec<cable_scenario::Diagnostic> {
        let parsed = Scenario::parse(&self.text, &self.source).map(|mut s| {
            s.source_dir = self.source_dir.clone();
            s
        });
        let invalid = parsed.and_then(|s| {
            s.validate_with(flags).map_err(|problems| {
                ScenarioError::from_problems(&self.source, Some(&self.text), problems)
            })
        });
        match invalid {
            Err(e) => e.diagnostics().to_vec(),
            Ok(()) => Vec::new(),
        }
    }

    /// The file or preset it was read from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// A scenario already read (as it will run, defaults written out).
    pub fn from_scenario(scenario: &Scenario) -> Result<Base, Error> {
        let mut base = Base::from_toml(&scenario.to_toml(), &scenario.name)?;
        base.source_dir = scenario.source_dir.clone();
        Ok(base)
    }

    /// The scenario with `settings` (`key`, TOML value or bare word) applied,
    /// validated for a run with `flags`; errors name the case's settings.
    pub fn with(&self, settings: &[(String, String)], flags: &RunFlags) -> Result<Scenario, Error> {
        let label = self.label(settings);
        let mut table = self.table.clone();
        for (key, value) in settings {
            set_key(&mut table, key, value)
                .map_err(|e| ScenarioError::single(&label, Some(key), e))?;
        }
        let text = toml::to_string(&table)
            .map_err(|e| ScenarioError::single(&label, None, e.to_string()))?;
        // The lines would be those of the text made here: left out.
        let mut scenario = Scenario::parse(&text, &label).map_err(without_lines)?;
        scenario.source_dir = self.source_dir.clone();
        scenario
            .validate_with(flags)
            .map_err(|problems| ScenarioError::from_problems(&label, None, problems))?;
        Ok(scenario)
    }

    /// Whether `key` is a key of the scenario (a usage error before a sweep
    /// starts, where it is not): set to `value`, it reads without an
    /// `unknown field` at it.
    pub fn check_key(&self, key: &str, value: &str) -> Result<(), String> {
        let mut table = self.table.clone();
        set_key(&mut table, key, value).map_err(|e| format!("--set {key}: {e}"))?;
        let text = toml::to_string(&table).map_err(|e| e.to_string())?;
        match Scenario::parse(&text, &self.source) {
            Err(e) => match e.diagnostics().first() {
                Some(d)
                    if d.message.starts_with("unknown field")
                        && d.field.as_deref().is_some_and(|f| key.starts_with(f)) =>
                {
                    Err(format!(
                        "--set {key}: not a key of {}: {}",
                        self.source, d.message
                    ))
                }
                _ => Ok(()),
            },
            Ok(_) => Ok(()),
        }
    }

    /// Whether `key` takes whole numbers only (`cable.links`,
    /// `output.max_bytes`): set to `1` it reads, set to `1.5` it is of the
    /// wrong type (a float where an integer belongs).
    pub fn takes_integers(&self, key: &str) -> bool {
        let type_error = |value: &str| {
            let mut table = self.table.clone();
            if set_key(&mut table, key, value).is_err() {
                return None;
            }
            let text = toml::to_string(&table).ok()?;
            Some(match Scenario::parse(&text, &self.source) {
                Err(e) => e.diagnostics().iter().any(|d| {
                    d.field.as_deref() == Some(key) && d.message.starts_with("invalid type")
                }),
                Ok(_) => false,
            })
        };
        type_error("1") == Some(false) && type_error("1.5") == Some(true)
    }

    /// The scenario's `name`.
    pub fn name(&self) -> &str {
        self.table
            .get("name")
            .and_then(|n| n.as_str())
            .unwrap_or(&self.source)
    }

    /// `base with k=v, k=v`.
    fn label(&self, settings: &[(String, String)]) -> String {
        if settings.is_empty() {
            return self.source.clone();
        }
        let set: Vec<String> = settings.iter().map(|(k, v)| format!("{k}={v}")).collect();
        format!("{} with {}", self.source, set.join(", "))
    }
}

fn without_lines(mut e: ScenarioError) -> ScenarioError {
    if let ScenarioError::Invalid { diagnostics, .. } = &mut e {
        for d in diagnostics {
            d.line = None;
        }
    }
    e
}

/// A value as TOML reads it (`0.5`, `3`, `true`, `"text"`, `[1, 2]`), else
/// the text as a string (`angles`).
pub fn toml_value(text: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_owned()))
}

/// Sets the dotted `key` of `table` to `value` (see [`toml_value`]),
/// making the tables on the way.
pub fn set_key(table: &mut toml::Table, key: &str, value: &str) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, path) = parts.split_last().ok_or("an empty key")?;
    let mut here = table;
    for (i, part) in path.iter().enumerate() {
        let entry = here
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        here = entry.as_table_mut().ok_or_else(|| {
            format!(
                "`{}` is a value, not a table, so it has no key `{}`",
                parts[..=i].join("."),
                parts[i + 1]
            )
        })?;
    }
    here.insert(last.to_string(), toml_value(value));
    Ok(())
}

/// How a case ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseStatus {
    /// Ran to its end.
    Completed,
    /// Blew up, or its files could not be written.
    Failed,
    /// Its scenario is not valid (bad value, no static shape): not run.
    Invalid,
}

impl CaseStatus {
    /// `completed`, `failed`, `invalid`.
    pub fn name(self) -> &'static str {
        match self {
            CaseStatus::Completed => "completed",
            CaseStatus::Failed => "failed",
            CaseStatus::Invalid => "invalid",
        }
    }
}

/// summary.csv's columns after `case` and the keys set, in order.
pub const SUMMARY_COLUMNS: [&str; 9] = [
    "status",
    "max_top_tension",
    "min_top_tension",
    "max_anchor_tension",
    "max_tip_excursion",
    "frames",
    "t_end",
    "wall_time_s",
    "error",
];

/// summary.csv's header for the keys set: `case`, the keys, [`SUMMARY_COLUMNS`].
pub fn summary_header(keys: &[&str]) -> Vec<String> {
    std::iter::once("case")
        .chain(keys.iter().copied())
        .chain(SUMMARY_COLUMNS)
        .map(str::to_owned)
        .collect()
}

/// One row of summary.csv. The extremes are over the frames written (up to
/// a blow-up for a failed case), `None` where there is none (no frame, no
/// anchor, an invalid case).
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// The case's index in the whole sweep (0-based; the product's order).
    pub case: usize,
    /// The values set, in the keys' order, as given.
    pub values: Vec<String>,
    /// Completed, failed or invalid.
    pub status: CaseStatus,
    /// The largest tension at the hang-off, N (series.csv's `top_tension`).
    pub max_top_tension: Option<f64>,
    /// The smallest, N.
    pub min_top_tension: Option<f64>,
    /// The largest pull on the anchor of a fixed end, N (`anchor_tension`).
    pub max_anchor_tension: Option<f64>,
    /// The largest distance of the end node from where it was at `t = 0`, m.
    pub max_tip_excursion: Option<f64>,
    /// Frames simulated.
    pub frames: usize,
    /// The last frame's time, s.
    pub t_end: Option<f64>,
    /// The case's wall time, s (the only column that varies between runs).
    pub wall_time_s: f64,
    /// Why it failed or is invalid; empty when completed.
    pub error: String,
}

impl SummaryRow {
    /// The row's fields, as summary.csv writes them (numbers in the shortest
    /// form that reads back to the same double).
    pub fn fields(&self) -> Vec<String> {
        let num = |v: Option<f64>| {
            v.map(|v| {
                let mut c = Csv::new();
                c.num(v);
                c.into_string()
            })
            .unwrap_or_default()
        };
        let mut out = vec![self.case.to_string()];
        out.extend(self.values.iter().cloned());
        out.extend([
            self.status.name().to_owned(),
            num(self.max_top_tension),
            num(self.min_top_tension),
            num(self.max_anchor_tension),
            num(self.max_tip_excursion),
            self.frames.to_string(),
            num(self.t_end),
            format!("{:.3}", self.wall_time_s),
            self.error.clone(),
        ]);
        out
    }

    /// The row as a CSV line (fields quoted where they must be), no newline.
    pub fn csv_line(&self) -> String {
        csv_line(&self.fields())
    }
}

/// Fields joined by commas, each holding a comma, a quote or a line break
/// quoted (RFC 4180).
pub fn csv_line(fields: &[String]) -> String {
    let quoted: Vec<String> = fields
        .iter()
        .map(|f| {
            if f.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", f.replace('"', "\"\""))
            } else {
                f.clone()
            }
        })
        .collect();
    quoted.join(",")
}

/// The extremes of a run's frames, as they arrive.
struct Extremes {
    top: usize,
    anchor: Option<usize>,
    /// The end node's coordinates in a row.
    tip: std::ops::Range<usize>,
    /// Frame times' decimals, as the files write them.
    decimals: Option<usize>,
    start: Option<Vec<f64>>,
    max_top: f64,
    min_top: f64,
    max_anchor: f64,
    max_excursion: f64,
    frames: usize,
    t_end: f64,
}

impl Extremes {
    fn new(columns: &Columns) -> Self {
        // The series' values follow `t` and the nodes in a row.
        let at = |name| {
            columns
                .series
                .iter()
                .position(|c| *c == name)
                .map(|j| columns.node_values() + j)
        };
        let nodes = columns.node_values();
        Extremes {
            top: at(series::TOP_TENSION).expect("series.csv has top_tension"),
            anchor: at(series::ANCHOR_TENSION),
            tip: 1 + nodes - columns.dims..1 + nodes,
            decimals: columns.decimals,
            start: None,
            max_top: f64::NEG_INFINITY,
            min_top: f64::INFINITY,
            max_anchor: f64::NEG_INFINITY,
            max_excursion: 0.0,
            frames: 0,
            t_end: f64::NAN,
        }
    }
}

impl Sink for Extremes {
    fn frame(&mut self, row: &[f64]) -> io::Result<()> {
        let top = row[self.top];
        self.max_top = self.max_top.max(top);
        self.min_top = self.min_top.min(top);
        if let Some(a) = self.anchor {
            self.max_anchor = self.max_anchor.max(row[a]);
        }
        let tip = &row[self.tip.clone()];
        let start = self.start.get_or_insert_with(|| tip.to_vec());
        let excursion = tip
            .iter()
            .zip(start.iter())
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        self.max_excursion = self.max_excursion.max(excursion);
        self.frames += 1;
        self.t_end = row[0];
        Ok(())
    }
}

/// Both sinks: the summary, and the CSV files of a kept case.
struct Tee<'a> {
    extremes: &'a mut Extremes,
    files: Option<&'a mut crate::writers::Writers>,
}

impl Sink for Tee<'_> {
    fn frame(&mut self, row: &[f64]) -> io::Result<()> {
        if let Some(w) = self.files.as_mut() {
            w.frame(row)?;
        }
        self.extremes.frame(row)
    }
}

/// Runs case `case` of a sweep: `base` with `settings` (`key`, value as
/// TOML text) applied. With `keep`, the case's files are written there as
/// `cable run --no-pictures` writes them (a blown-up case's too, marked
/// incomplete). Never fails: an invalid scenario, a blow-up or unwritable
/// files are the row's status and error.
pub fn run_case(
    base: &Base,
    case: usize,
    settings: &[(String, String)],
    keep: Option<&Path>,
) -> SummaryRow {
    let started = Instant::now();
    let mut row = SummaryRow {
        case,
        values: settings.iter().map(|(_, v)| v.clone()).collect(),
        status: CaseStatus::Completed,
        max_top_tension: None,
        min_top_tension: None,
        max_anchor_tension: None,
        max_tip_excursion: None,
        frames: 0,
        t_end: None,
        wall_time_s: 0.0,
        error: String::new(),
    };
    // Without files the output size limit does not apply.
    let flags = RunFlags {
        tensions: false,
        allow_large_output: keep.is_none(),
    };
    let result = base.with(settings, &flags).and_then(|scenario| {
        let label = base.label(settings);
        let p = simulation::prepare(&scenario, &label, false)?;
        let mut extremes = Extremes::new(&p.columns);
        let status = match keep {
            None => run_into(&p, &mut extremes, None, started),
            Some(dir) => {
                let aside = crate::output::begin(dir, "run")?;
                let status = run_into(&p, &mut extremes, Some(aside.path()), started)?;
                aside.publish(status == Status::Completed)?;
                Ok(status)
            }
        };
        fill(&mut row, &extremes);
        status
    });
    match result {
        Ok(Status::Completed) => {}
        Ok(Status::Failed { cause, .. }) => {
            row.status = CaseStatus::Failed;
            row.error = format!("the simulation blew up: {cause}");
        }
        Err(e @ (Error::Scenario(_) | Error::Usage(_))) => {
            row.status = CaseStatus::Invalid;
            row.error = e.to_string().replace('\n', "; ");
        }
        Err(e) => {
            row.status = CaseStatus::Failed;
            row.error = e.to_string().replace('\n', "; ");
        }
    }
    row.wall_time_s = started.elapsed().as_secs_f64();
    row
}

/// Streams `p` into `extremes` and, with `dir`, the CSV files and run.json there.
fn run_into(
    p: &simulation::Prepared<'_>,
    extremes: &mut Extremes,
    dir: Option<&Path>,
    started: Instant,
) -> Result<Status, Error> {
    use crate::simulation::output_error;
    let mut writers = match dir {
        Some(d) => Some(crate::writers::Writers::create(d, &p.columns)?),
        None => None,
    };
    let mut tee = Tee {
        extremes,
        files: writers.as_mut(),
    };
    let streamed = simulation::stream(p, &mut tee, Hooks::default());
    let out = dir.unwrap_or(Path::new("."));
    if let Some(w) = writers {
        w.finish().map_err(output_error(out))?;
    }
    let outcome = match streamed {
        Ok(o) => o,
        Err(Halt::Sink(e)) => return Err(output_error(out)(e)),
        Err(Halt::Cancelled { t }) => return Err(Error::Cancelled { t }),
    };
    if let Some(d) = dir {
        let json = crate::record::run_json(p, &outcome, started.elapsed().as_secs_f64());
        let path = d.join(cable_scenario::output::RUN_JSON);
        std::fs::write(&path, crate::record::json_text(&json)).map_err(output_error(&path))?;
    }
    Ok(outcome.status)
}

fn fill(row: &mut SummaryRow, e: &Extremes) {
    row.frames = e.frames;
    if e.frames == 0 {
        return;
    }
    row.max_top_tension = Some(e.max_top);
    row.min_top_tension = Some(e.min_top);
    row.max_anchor_tension = e.anchor.map(|_| e.max_anchor);
    row.max_tip_excursion = Some(e.max_excursion);
    // As frames.csv writes it.
    let mut t = Csv::new();
    t.time(e.t_end, e.decimals);
    row.t_end = Some(t.as_str().parse().unwrap_or(e.t_end));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_read_back_as_a_base_is_itself() {
        for (name, _) in cable_scenario::PRESETS {
            let s = Scenario::preset(name).unwrap();
            let base = Base::from_scenario(&s).unwrap();
            let again = base.with(&[], &RunFlags::default()).unwrap();
            assert_eq!(again, s, "{name}");
        }
    }

    #[test]
    fn settings_reach_the_scenario() {
        let base = Base::load("paper-free").unwrap();
        let set = |k: &str, v: &str| (k.to_string(), v.to_string());
        let s = base
            .with(
                &[
                    set("cable.links", "12"),
                    set("water.current", "1"),
                    set("initial.shape", "vertical"),
                ],
                &RunFlags::default(),
            )
            .unwrap();
        assert_eq!(s.cable.links, 12);
        assert_eq!(s.water.current, 1.0);
        let err = base
            .with(&[set("cable.links", "1.5")], &RunFlags::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("paper-free with cable.links=1.5: `cable.links`: invalid type"),
            "{err}"
        );
    }
}
