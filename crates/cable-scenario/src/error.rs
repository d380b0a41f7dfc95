//! Reading a scenario file: [`ScenarioError`], which lists every problem of
//! a file with its line and field.

use std::path::Path;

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
        let mut diagnostics: Vec<Diagnostic> = problems
            .into_iter()
            .map(|p| Diagnostic {
                line: text.and_then(|t| locate(t, &p.field)),
                field: Some(p.field),
                message: p.message,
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

impl Scenario {
    /// Parses and validates TOML text; `file` names it in errors. Relative
    /// paths in it (`platform.track`) are read from the current directory.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_with(text, file, &RunFlags::default())
    }

    /// [`Scenario::from_toml`] for a run with `flags`.
    pub fn from_toml_with(text: &str, file: &str, flags: &RunFlags) -> Result<Self, ScenarioError> {
        let scenario = Self::parse(text, file)?;
        scenario
            .validate_with(flags)
            .map_err(|problems| ScenarioError::from_problems(file, Some(text), problems))?;
        Ok(scenario)
    }

    /// Parses TOML text without the physical checks.
    pub fn parse(text: &str, file: &str) -> Result<Self, ScenarioError> {
        toml::from_str(text).map_err(|e| {
            let message = clip_message(e.message());
            let (line, field) = serde_location(text, e.span(), &message);
            ScenarioError::Invalid {
                file: file.to_string(),
                diagnostics: vec![Diagnostic {
                    line,
                    field: field.map(|f| clip(&f)),
                    message,
                }],
            }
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
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Unreadable {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let mut scenario = Self::parse(&text, &file)?;
        scenario.source_dir = Some(path.parent().unwrap_or(Path::new("")).to_path_buf());
        scenario
            .validate_with(flags)
            .map_err(|problems| ScenarioError::from_problems(&file, Some(&text), problems))?;
        Ok(scenario)
    }

    /// The scenario as TOML, as it will run.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}
