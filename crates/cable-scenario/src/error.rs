//! Reading a scenario file: [`ScenarioError`], which lists every problem of
//! a file with its line and field.

use std::path::{Path, PathBuf};

use crate::schema::Scenario;
use crate::span::{clip, clip_message, locate, serde_location};
use crate::validate::{Problem, RunFlags};

/// One problem of a scenario file, where it can be told.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// 1-based line, where it can be told.
    pub line: Option<usize>,
    /// The dotted field, e.g. `cable.length`.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

/// Why a scenario cannot be read or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("{file}: cannot read the file: {message}")]
    Unreadable {
        /// The file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// The file is malformed (then one diagnostic), or its values are
    /// non-physical or out of bounds (then every one of them). Displayed one
    /// line each, as `file:line: `field`: message`.
    #[error("{}", lines(file, diagnostics))]
    Invalid {
        /// The file (or preset) it came from, with any command-line overrides.
        file: String,
        /// What is wrong, in the order of the file.
        diagnostics: Vec<Diagnostic>,
    },
}

fn lines(file: &str, diagnostics: &[Diagnostic]) -> String {
    let mut out = String::new();
    for (i, d) in diagnostics.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(file);
        if let Some(line) = d.line {
            out.push_str(&format!(":{line}"));
        }
        if let Some(field) = &d.field {
            out.push_str(&format!(": `{field}`"));
        }
        out.push_str(&format!(": {}", d.message));
    }
    out
}

impl ScenarioError {
    /// One problem with no line (e.g. of a scenario changed on the command line).
    pub fn single(file: &str, field: Option<&str>, message: impl Into<String>) -> Self {
        ScenarioError::Invalid {
            file: file.to_string(),
            diagnostics: vec![Diagnostic {
                line: None,
                field: field.map(str::to_string),
                message: message.into(),
            }],
        }
    }

    /// Validation's problems, with the line of each field in `text` if given.
    pub fn from_problems(file: &str, text: Option<&str>, problems: Vec<Problem>) -> Self {
        Self::from_problems_overridden(file, text, problems, &[])
    }

    /// [`ScenarioError::from_problems`] of a scenario whose `overridden`
    /// fields were set in place of the text's ([`Overrides`]): a problem at
    /// one of them has no line of the text and says where its value came from.
    fn from_problems_overridden(
        file: &str,
        text: Option<&str>,
        problems: Vec<Problem>,
        overridden: &[&str],
    ) -> Self {
        let mut diagnostics: Vec<Diagnostic> = problems
            .into_iter()
            .map(|p| {
                if overridden.contains(&p.field.as_str()) {
                    Diagnostic {
                        line: None,
                        message: format!("{} (the value given on the command line)", p.message),
                        field: Some(p.field),
                    }
                } else {
                    Diagnostic {
                        line: text.and_then(|t| locate(t, &p.field)),
                        field: Some(p.field),
                        message: p.message,
                    }
                }
            })
            .collect();
        diagnostics.sort_by_key(|d| d.line.unwrap_or(usize::MAX));
        ScenarioError::Invalid {
            file: file.to_string(),
            diagnostics,
        }
    }

    /// Every problem (none for an unreadable file).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            ScenarioError::Unreadable { .. } => &[],
            ScenarioError::Invalid { diagnostics, .. } => diagnostics,
        }
    }

    /// The first problem's field, if it names one.
    pub fn field(&self) -> Option<&str> {
        self.diagnostics().first()?.field.as_deref()
    }
}

/// Values given on the command line in place of a scenario file's (`cable
/// run --links --duration --frame-dt`). They are set before the scenario is
/// validated, so that it is checked, and its problems told, as it will run:
/// a flag can mend a file, and a problem at an overridden field names no
/// line of the file but the command line.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Overrides {
    /// `cable.links`.
    pub links: Option<usize>,
    /// `simulation.duration`, s.
    pub duration: Option<f64>,
    /// `simulation.frame_dt`, s.
    pub frame_dt: Option<f64>,
}

impl Overrides {
    /// Sets the values given on `s`; the dotted fields set.
    pub fn apply(&self, s: &mut Scenario) -> Vec<&'static str> {
        let mut set = Vec::new();
        if let Some(n) = self.links {
            s.cable.links = n;
            set.push("cable.links");
        }
        if let Some(d) = self.duration {
            s.simulation.duration = d;
            set.push("simulation.duration");
        }
        if let Some(f) = self.frame_dt {
            s.simulation.frame_dt = f;
            set.push("simulation.frame_dt");
        }
        set
    }
}

impl Scenario {
    /// Parses and validates TOML text; `file` names it in errors. Relative
    /// paths in it (`platform.track`) are read from the current directory.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_with(text, file, &RunFlags::default())
    }

    /// [`Scenario::from_toml`] for a run with `flags`.
    pub fn from_toml_with(text: &str, file: &str, flags: &RunFlags) -> Result<Self, ScenarioError> {
        Self::from_toml_overridden(text, file, flags, &Overrides::default())
    }

    /// [`Scenario::from_toml_with`] with `overrides` set in place of the
    /// text's values before the scenario is validated.
    pub fn from_toml_overridden(
        text: &str,
        file: &str,
        flags: &RunFlags,
        overrides: &Overrides,
    ) -> Result<Self, ScenarioError> {
        let mut scenario = Self::parse(text, file)?;
        scenario.validate_overridden(file, text, flags, overrides)?;
        Ok(scenario)
    }

    /// Sets `overrides`, then validates; problems are located in `text`.
    fn validate_overridden(
        &mut self,
        file: &str,
        text: &str,
        flags: &RunFlags,
        overrides: &Overrides,
    ) -> Result<(), ScenarioError> {
        let overridden = overrides.apply(self);
        self.validate_with(flags).map_err(|problems| {
            ScenarioError::from_problems_overridden(file, Some(text), problems, &overridden)
        })
    }

    /// Parses TOML text without the physical checks. A malformed file has
    /// one diagnostic, except that every unknown key is listed: serde stops
    /// at the first, so each is taken out of the file's table and the rest
    /// read again.
    pub fn parse(text: &str, file: &str) -> Result<Self, ScenarioError> {
        let e = match toml::from_str(text) {
            Ok(s) => return Ok(s),
            Err(e) => e,
        };
        let message = clip_message(e.message());
        let (line, field) = serde_location(text, e.span(), &message);
        let mut diagnostics = vec![Diagnostic {
            line,
            field: field.as_deref().map(clip),
            message,
        }];
        if let (true, Some(field)) = (is_unknown(e.message()), field) {
            diagnostics.extend(more_unknown_keys(text, field));
            diagnostics.sort_by_key(|d| d.line.unwrap_or(usize::MAX));
        }
        Err(ScenarioError::Invalid {
            file: file.to_string(),
            diagnostics,
        })
    }

    /// Reads and validates a scenario file.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        Self::from_file_with(path, &RunFlags::default())
    }

    /// [`Scenario::from_file`] for a run with `flags`. Relative paths in the
    /// file (`platform.track`) are read from its directory
    /// ([`Scenario::source_dir`]).
    pub fn from_file_with(path: &Path, flags: &RunFlags) -> Result<Self, ScenarioError> {
        Self::from_file_overridden(path, flags, &Overrides::default())
    }

    /// [`Scenario::from_file_with`] with `overrides` set in place of the
    /// file's values before the scenario is validated.
    pub fn from_file_overridden(
        path: &Path,
        flags: &RunFlags,
        overrides: &Overrides,
    ) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Unreadable {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let mut scenario = Self::parse(&text, &file)?;
        scenario.source_dir = Some(Self::source_dir_of(path));
        scenario.validate_overridden(&file, &text, flags, overrides)?;
        Ok(scenario)
    }

    /// The directory of the scenario file `path`, absolute (and canonical
    /// where it exists), so that a later change of the working directory (a
    /// Python session's `os.chdir`, an executor's worker) still finds the
    /// files the scenario names.
    pub fn source_dir_of(path: &Path) -> PathBuf {
        let dir = match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir,
            _ => Path::new("."),
        };
        std::fs::canonicalize(dir)
            .or_else(|_| std::path::absolute(dir))
            .unwrap_or_else(|_| dir.to_path_buf())
    }

    /// The scenario as TOML, as it will run.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// The most unknown keys listed for one file.
const MAX_UNKNOWN: usize = 100;

/// Whether a serde message is about an unknown key.
fn is_unknown(message: &str) -> bool {
    message.starts_with("unknown field ")
}

/// The unknown keys after `first`, in the order serde meets them: each
/// one found is taken out of the file's table, which is written out and
/// read again. A key it then misses in the same table (a misspelling's
/// own: `raduis` for `radius`) gets the value taken out, so that reading
/// goes on; it stops once the table reads or fails otherwise (that failure
/// is left to be reported once the keys are fixed). Each key keeps its
/// line in `text`.
fn more_unknown_keys(text: &str, first: String) -> Vec<Diagnostic> {
    let Ok(mut table) = text.parse::<toml::Table>() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut taken: Vec<(String, toml::Value)> = Vec::new();
    let mut field = Some(first);
    for _ in 0..2 * MAX_UNKNOWN {
        if let Some(f) = field.take() {
            let Some(value) = remove(&mut table, &f) else {
                break;
            };
            taken.push((parent(&f).to_string(), value));
        }
        let Ok(pruned) = toml::to_string(&table) else {
            break;
        };
        let Err(e) = toml::from_str::<Scenario>(&pruned) else {
            break;
        };
        let message = clip_message(e.message());
        let Some(at) = serde_location(&pruned, e.span(), &message).1 else {
            break;
        };
        if is_unknown(e.message()) && out.len() < MAX_UNKNOWN {
            out.push(Diagnostic {
                line: locate(text, &at),
                field: Some(clip(&at)),
                message,
            });
            field = Some(at);
        } else if e.message().starts_with("missing field ") {
            let Some(i) = taken.iter().position(|(p, _)| p == parent(&at)) else {
                break;
            };
            let (_, value) = taken.remove(i);
            if !insert(&mut table, &at, value) {
                break;
            }
        } else {
            break;
        }
    }
    out
}

/// The table a dotted key is in: `cable` of `cable.radius`.
fn parent(field: &str) -> &str {
    field.rsplit_once('.').map_or("", |(p, _)| p)
}

/// The table holding the dotted key `field`, if every table on the way is.
fn table_of<'a>(table: &'a mut toml::Table, field: &str) -> Option<&'a mut toml::Table> {
    let mut t = table;
    if let Some((path, _)) = field.rsplit_once('.') {
        for k in path.split('.') {
            match t.get_mut(k) {
                Some(toml::Value::Table(inner)) => t = inner,
                _ => return None,
            }
        }
    }
    Some(t)
}

/// Puts `value` at the dotted key `field`; whether its table is there.
fn insert(table: &mut toml::Table, field: &str, value: toml::Value) -> bool {
    let key = field.rsplit_once('.').map_or(field, |(_, k)| k);
    table_of(table, field)
        .map(|t| t.insert(key.to_string(), value))
        .is_some()
}

/// Takes the dotted key `field` out of `table`, with its value.
fn remove(table: &mut toml::Table, field: &str) -> Option<toml::Value> {
    let key = field.rsplit_once('.').map_or(field, |(_, k)| k);
    table_of(table, field)?.remove(key)
}
