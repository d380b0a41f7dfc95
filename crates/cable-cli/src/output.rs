//! Where every command's output goes: written aside, then renamed into place.
//!
//! One rule for every command that writes: `--out` replaces only what `cable`
//! itself wrote. Every output directory carries a manifest, [`MARKER`], naming
//! the kind of output and the files `cable` wrote there. An existing target
//! directory is replaced only when it is empty, or when it carries the
//! manifest and holds nothing but regular files that the manifest lists; a
//! target file (`cable accel --out`) only when it is a regular file. Anything
//! else is refused (exit 2) before anything is written.
//!
//! An output is written into a hidden sibling of its target,
//! `.NAME.partial-PID`, a directory marked with a manifest as soon as it
//! exists (a single file is written inside one), and renamed into place when
//! it is whole; an old output is moved to `.NAME.old-PID` for that moment
//! and then removed. Every path
//! written aside is kept in a process-wide registry: SIGINT, SIGTERM and
//! SIGHUP remove them all, print one line and exit with 128 + the signal.
//! Publishing takes the registry's lock too, so a signal never lands halfway
//! through a rename. Debris of a process that no longer runs (killed with
//! SIGKILL, a crash, a power cut) is removed by the next command that writes
//! the same target, if it is marked as cable's; that of a live process, and
//! anything of such a name that cable did not mark, is left alone.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

/// The manifest's file name, in every output directory.
pub const MARKER: &str = ".cable-output";

/// The manifest's `format`.
const FORMAT: &str = "cable-output/1";

/// Why an output cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The target is something `cable` may not replace (exit 2); nothing was touched.
    #[error("{path}: {reason}; nothing written")]
    Refused {
        /// The target.
        path: String,
        /// Why it is refused.
        reason: String,
    },
    /// A file system operation failed (exit 1).
    #[error("{path}: {cause}")]
    Io {
        /// The file or directory.
        path: String,
        /// What failed.
        cause: io::Error,
    },
    /// Standard output cannot be written (exit 1): full, or not writable.
    #[error("<stdout>: cannot write the output: {cause}{kept}")]
    Stdout {
        /// What failed.
        cause: io::Error,
        /// What was written to files all the same, as `; ...`, or empty.
        kept: String,
    },
}

impl Error {
    /// 2 for a target that may not be replaced, 1 for output that cannot be written.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Refused { .. } => 2,
            Error::Io { .. } | Error::Stdout { .. } => 1,
        }
    }
}

/// Writes `text` to standard output, whole, and flushes it (`println!`
/// panics when it cannot). A reader that closed the pipe early (`cable
/// presets | head -1`) is not an error: the rest is dropped quietly and the
/// command succeeds, as `accel` does. `kept` is added to the error: what the
/// command has written to files all the same (`; ...`), or empty.
pub fn print(text: &str, kept: &str) -> Result<(), Error> {
    let mut stdout = io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(Error::Stdout {
            cause: e,
            kept: kept.to_owned(),
        }),
        _ => Ok(()),
    }
}

fn io_error(path: &Path) -> impl FnOnce(io::Error) -> Error + '_ {
    move |cause| Error::Io {
        path: path.display().to_string(),
        cause,
    }
}

fn refused(path: &Path, reason: impl Into<String>) -> Error {
    Error::Refused {
        path: path.display().to_string(),
        reason: reason.into(),
    }
}

/// What [`MARKER`] says: the kind of output (`run`, `static`, `modes`),
/// whether it is complete (a run that blew up is not) and the files written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Manifest {
    /// `run`, `static` or `modes`.
    pub kind: String,
    /// `false` for the frames of a run that blew up.
    pub complete: bool,
    /// The files `cable` wrote, by name, sorted.
    pub files: Vec<String>,
}

impl Manifest {
    fn to_json(&self) -> String {
        let value = serde_json::json!({
            "format": FORMAT,
            "kind": self.kind,
            "complete": self.complete,
            "cable_version": env!("CARGO_PKG_VERSION"),
            "files": self.files,
        });
        serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
    }

    /// The manifest of `dir`: `None` without one, `Err` for one that cannot be read.
    fn read(dir: &Path) -> Result<Option<Manifest>, String> {
        let path = dir.join(MARKER);
        let text = match fs::read_to_string(&path) {
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(e.to_string()),
            Ok(text) => text,
        };
        let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
        if json.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
            return Err(format!("not a `{FORMAT}` manifest"));
        }
        let files = json
            .get("files")
            .and_then(|f| f.as_array())
            .and_then(|a| {
                a.iter()
                    .map(|v| v.as_str().map(str::to_owned))
                    .collect::<Option<Vec<_>>>()
            })
            .ok_or("no list of files")?;
        Ok(Some(Manifest {
            kind: json
                .get("kind")
                .and_then(|k| k.as_str())
                .unwrap_or_default()
                .to_owned(),
            complete: json.get("complete").and_then(|c| c.as_bool()) == Some(true),
            files,
        }))
    }

    fn write(&self, path: &Path) -> Result<(), Error> {
        fs::write(path, self.to_json()).map_err(io_error(path))
    }
}

/// What an output directory's target holds now.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Existing {
    /// Nothing: the output is renamed there.
    Absent,
    /// An empty directory, replaced.
    Empty,
    /// An output of `cable`, replaced whole.
    Output(Manifest),
}

/// Whether `target` may be replaced by an output directory, and what it holds;
/// [`Error::Refused`] naming the reason (the foreign file, the missing
/// manifest) when it may not.
pub fn inspect_dir(target: &Path) -> Result<Existing, Error> {
    not_through_a_file(target)?;
    let meta = match fs::symlink_metadata(target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(io_error(target)(e)),
        Ok(meta) => meta,
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Err(refused(
            target,
            "is a symbolic link, not a directory that cable wrote; not replacing it",
        ));
    }
    if !kind.is_dir() {
        return Err(refused(
            target,
            format!(
                "exists and is not a directory ({}); not replacing it",
                describe(&meta)
            ),
        ));
    }
    let mut entries = Vec::new();
    for entry in fs::read_dir(target).map_err(io_error(target))? {
        let entry = entry.map_err(io_error(target))?;
        let file_type = entry.file_type().map_err(io_error(target))?;
        entries.push((entry.file_name().to_string_lossy().into_owned(), file_type));
    }
    if entries.is_empty() {
        return Ok(Existing::Empty);
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    let manifest = match entries.iter().find(|(name, _)| name == MARKER) {
        None => {
            return Err(refused(
                target,
                format!(
                    "is not empty and has no {MARKER}, so it is not an output of cable \
                     (it holds `{}`); cable replaces only directories it wrote",
                    entries[0].0
                ),
            ));
        }
        Some((_, t)) if !t.is_file() => {
            return Err(refused(
                target,
                format!("its {MARKER} is not a regular file"),
            ));
        }
        Some(_) => match Manifest::read(target) {
            Ok(Some(m)) => m,
            Ok(None) => return Err(refused(target, format!("its {MARKER} vanished"))),
            Err(why) => {
                return Err(refused(
                    target,
                    format!("its {MARKER} cannot be read ({why}), so it is not an output of cable"),
                ));
            }
        },
    };
    for (name, file_type) in entries.iter().filter(|(n, _)| n != MARKER) {
        if !manifest.files.iter().any(|f| f == name) {
            return Err(refused(
                target,
                format!(
                    "holds `{name}`, which cable did not write (it is not in {MARKER}); \
                     move it away or choose another --out"
                ),
            ));
        }
        if !file_type.is_file() {
            return Err(refused(
                target,
                format!("`{name}` is not a regular file, so cable did not write it"),
            ));
        }
    }
    Ok(Existing::Output(manifest))
}

/// A path that goes through a file (`--out afile/sub`) is refused as a
/// mistake in the path (exit 2), not reported as a failure to write.
fn not_through_a_file(target: &Path) -> Result<(), Error> {
    let through = target.parent().and_then(|p| {
        p.ancestors()
            .find(|a| !a.as_os_str().is_empty() && fs::metadata(a).is_ok_and(|m| !m.is_dir()))
    });
    match through {
        Some(file) => Err(refused(
            target,
            format!(
                "goes through `{}`, which is a file, not a directory",
                file.display()
            ),
        )),
        None => Ok(()),
    }
}

/// `a regular file`, `a directory`, `a character device`, ...
fn describe(meta: &fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a directory"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Whether `target` may be replaced by an output file: absent or a regular file.
pub fn inspect_file(target: &Path) -> Result<(), Error> {
    not_through_a_file(target)?;
    match fs::symlink_metadata(target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_error(target)(e)),
        Ok(meta) if meta.file_type().is_file() => Ok(()),
        Ok(meta) => Err(refused(
            target,
            format!(
                "is {}, not a regular file; not replacing it",
                describe(&meta)
            ),
        )),
    }
}

// --- The registry and the signals -------------------------------------------

/// Every path this process is writing aside.
static ASIDE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn registry() -> MutexGuard<'static, Vec<PathBuf>> {
    ASIDE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Whether the signals are caught, or left to the host ([`leave_signals`]).
static INSTALLED: Once = Once::new();

/// From now on SIGINT, SIGTERM and SIGHUP remove what is being written aside,
/// print one line and exit with 130, 143 or 129. Idempotent; nothing once
/// [`leave_signals`] was called.
pub fn catch_signals() {
    INSTALLED.call_once(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
            Ok(mut signals) => {
                let spawned = std::thread::Builder::new()
                    .name("signals".into())
                    .spawn(move || {
                        if let Some(signal) = signals.forever().next() {
                            interrupted(signal);
                        }
                    });
                if let Err(e) = spawned {
                    eprintln!("warning: cannot watch for signals: {e}");
                }
            }
            Err(e) => eprintln!("warning: cannot catch signals: {e}"),
        }
    });
}

/// For a host with its own handlers (an interpreter, where Ctrl-C is
/// `KeyboardInterrupt`): the signals are never caught here, from whichever
/// thread the output is first written. What is written aside is then
/// removed as it is dropped, when the host unwinds.
pub fn leave_signals() {
    INSTALLED.call_once(|| {});
}

/// Removes everything written aside and exits, holding the registry's lock
/// so that nothing is published or written aside after.
fn interrupted(signal: i32) -> ! {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut aside = registry();
    let removed: Vec<String> = aside
        .drain(..)
        .filter(|path| remove_any(path))
        .map(|path| path.display().to_string())
        .collect();
    let name = match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "a signal",
    };
    let line = if removed.is_empty() {
        format!("cable: interrupted by {name}; nothing was left behind")
    } else {
        format!(
            "cable: interrupted by {name}; removed the unfinished {}, nothing else was changed",
            removed.join(", ")
        )
    };
    // Not `eprintln!`, which panics when stderr is gone (a closed terminal
    // sends SIGHUP): the exit must happen all the same.
    let _ = writeln!(io::stderr(), "{line}");
    std::process::exit(128 + signal)
}

/// Removes a file or a directory tree; whether there was one. Retries a
/// little, for a directory that a writing thread adds to meanwhile.
fn remove_any(path: &Path) -> bool {
    let Ok(meta) = fs::symlink_metadata(path) else {
        return false;
    };
    if !meta.is_dir() {
        return fs::remove_file(path).is_ok();
    }
    for _ in 0..50 {
        match fs::remove_dir_all(path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            _ => return true,
        }
    }
    false
}

/// `.NAME.TAG-PID` beside `target`, `NAME` cut to [`stem`].
fn sibling(target: &Path, tag: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    target.with_file_name(format!(".{}.{tag}-{}", stem(&name), std::process::id()))
}

/// `name`, cut on a character boundary to 235 bytes: with the dot, the tag
/// and a process id of up to ten digits, the sibling's name then fits the
/// 255 bytes a file name may have, so a target whose own name nearly fills
/// them can still be written aside.
fn stem(name: &str) -> &str {
    const MOST: usize = 255 - ".".len() - ".partial-".len() - 10;
    if name.len() <= MOST {
        return name;
    }
    let mut end = MOST;
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    &name[..end]
}

/// Whether process `pid` runs (on a system without `/proc`, always: then
/// nothing is taken for debris).
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

/// Removes `.NAME.partial-PID` and `.NAME.old-PID` beside `target` whose
/// process no longer runs (an old output is put back if the target is gone):
/// only directories that show they are cable's, a partial one by the
/// manifest [`begin`] writes into it first, an old one by being a whole
/// output (see [`inspect_dir`]). Anything else of such a name, a file
/// included, is left alone with a note: it may be the user's.
fn clean_stale(target: &Path) {
    let (Some(name), parent) = (target.file_name(), target.parent()) else {
        return;
    };
    let parent = match parent {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let prefix = format!(".{}.", stem(&name.to_string_lossy()));
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    let own = std::process::id();
    let registered = registry().clone();
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some((tag, pid)) = file.strip_prefix(&prefix).and_then(|r| r.split_once('-')) else {
            continue;
        };
        let Ok(pid) = pid.parse::<u32>() else {
            continue;
        };
        let path = parent.join(&file);
        if !matches!(tag, "partial" | "old")
            || (pid != own && alive(pid))
            || registered
                .iter()
                .any(|p| p.file_name() == Some(entry.file_name().as_os_str()))
        {
            continue;
        }
        if !marked(&path, tag) {
            eprintln!(
                "note: left {} alone: it is named like an interrupted cable's (process \
                 {pid}), but cable did not mark it as its own",
                path.display()
            );
            continue;
        }
        if tag == "old"
            && fs::symlink_metadata(target).is_err()
            && fs::rename(&path, target).is_ok()
        {
            eprintln!(
                "note: put back {}, left aside by an interrupted cable (process {pid})",
                target.display()
            );
        } else if remove_any(&path) {
            eprintln!(
                "note: removed {}, left by an interrupted cable (process {pid})",
                path.display()
            );
        }
    }
}

/// Whether `path`, debris of kind `tag` by its name, is a directory that
/// cable marked as its own: a partial one with a manifest in it, an old one
/// a whole output.
fn marked(path: &Path, tag: &str) -> bool {
    let Ok(meta) = fs::symlink_metadata(path) else {
        return false;
    };
    if !meta.is_dir() {
        return false;
    }
    match tag {
        "partial" => matches!(Manifest::read(path), Ok(Some(_))),
        _ => matches!(inspect_dir(path), Ok(Existing::Output(_))),
    }
}

/// Creates the directory `dir` to write an output of `kind` into, and marks
/// it as cable's at once (a manifest of no files, not complete), so that a
/// later run may tell it from the user's if this one is killed.
fn create_marked(dir: &Path, kind: &str) -> Result<(), Error> {
    fs::create_dir(dir).map_err(io_error(dir))?;
    let marked = Manifest {
        kind: kind.to_owned(),
        complete: false,
        files: Vec::new(),
    }
    .write(&dir.join(MARKER));
    if marked.is_err() {
        // Created here, so cable's to remove.
        remove_any(dir);
    }
    marked
}

// --- Output directories -----------------------------------------------------

/// A directory being written aside for a target; removed unless published.
#[derive(Debug)]
pub struct Aside {
    dir: PathBuf,
    target: PathBuf,
    kind: &'static str,
    done: bool,
}

/// Checks that `target` may be replaced (see [`inspect_dir`]), creates its
/// parents, removes stale debris beside it and creates the directory to
/// write into, registered for the signals.
pub fn begin(target: &Path, kind: &'static str) -> Result<Aside, Error> {
    catch_signals();
    if target.file_name().is_none() {
        return Err(refused(
            target,
            "name a directory to write (not `.`, `..` or a root)",
        ));
    }
    inspect_dir(target)?;
    if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(parent).map_err(io_error(parent))?;
    }
    clean_stale(target);
    let dir = sibling(target, "partial");
    let mut aside = registry();
    create_marked(&dir, kind)?;
    aside.push(dir.clone());
    Ok(Aside {
        dir,
        target: target.to_owned(),
        kind,
        done: false,
    })
}

impl Aside {
    /// The directory to write into.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Writes the manifest and renames the directory into place, replacing an
    /// old output whole; `complete` is `false` for a run that blew up.
    pub fn publish(self, complete: bool) -> Result<(), Error> {
        let target = self.target.clone();
        self.publish_to(&target, complete)
    }

    /// [`Aside::publish`] to another target beside the first (`OUT.failed`).
    /// A partial output (`complete` false) never replaces a complete one:
    /// that is [`Error::Refused`], and the complete one stays.
    pub fn publish_to(mut self, target: &Path, complete: bool) -> Result<(), Error> {
        let mut files = Vec::new();
        for entry in fs::read_dir(&self.dir).map_err(io_error(&self.dir))? {
            let name = entry.map_err(io_error(&self.dir))?.file_name();
            let name = name.to_string_lossy().into_owned();
            if name != MARKER {
                files.push(name);
            }
        }
        files.sort();
        Manifest {
            kind: self.kind.to_owned(),
            complete,
            files,
        }
        .write(&self.dir.join(MARKER))?;
        if target != self.target {
            clean_stale(target);
        }
        let mut aside = registry();
        // Checked again: the target may have changed while this was written.
        let existing = inspect_dir(target)?;
        if !complete && matches!(&existing, Existing::Output(m) if m.complete) {
            // A partial output never replaces a complete one.
            return Err(refused(
                target,
                "holds a complete run, which is kept: a partial output does not replace it",
            ));
        }
        if existing == Existing::Absent {
            fs::rename(&self.dir, target).map_err(io_error(target))?;
        } else {
            let old = sibling(target, "old");
            remove_any(&old);
            fs::rename(target, &old).map_err(io_error(target))?;
            if let Err(cause) = fs::rename(&self.dir, target) {
                let _ = fs::rename(&old, target);
                return Err(io_error(target)(cause));
            }
            aside.retain(|p| *p != self.dir);
            self.done = true;
            // Published; the old output (cable's, checked above) goes.
            fs::remove_dir_all(&old).map_err(io_error(&old))?;
            return Ok(());
        }
        aside.retain(|p| *p != self.dir);
        self.done = true;
        Ok(())
    }

    /// Moves the files `names` (those that were written) into the existing
    /// directory `target`, each replacing its old one, and adds them to
    /// `target`'s manifest when it has one. For `cable plot`, whose target is
    /// an output directory of `cable run`; see [`begin_into`].
    pub fn publish_into(mut self, names: &[&str]) -> Result<(), Error> {
        let target = self.target.clone();
        let written: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| self.dir.join(n).is_file())
            .collect();
        let mut aside = registry();
        let manifest = check_files(&target, names)?;
        if let Some(mut m) = manifest {
            // First the manifest, then the files: a manifest that lists a
            // file not there yet is harmless, a file not listed is not.
            for name in &written {
                if !m.files.iter().any(|f| f == name) {
                    m.files.push((*name).to_owned());
                }
            }
            m.files.sort();
            let staged = self.dir.join(MARKER);
            m.write(&staged)?;
            let marker = target.join(MARKER);
            fs::rename(&staged, &marker).map_err(io_error(&marker))?;
        }
        for name in &written {
            let to = target.join(name);
            fs::rename(self.dir.join(name), &to).map_err(io_error(&to))?;
        }
        remove_any(&self.dir);
        aside.retain(|p| *p != self.dir);
        self.done = true;
        Ok(())
    }
}

/// Removes `target` when it is an earlier output of cable ([`inspect_dir`]:
/// its manifest lists everything in it), or an empty directory: renamed
/// aside first, as [`Aside::publish`] does an old output, so that it never
/// stays half-removed under its own name. `Ok(false)` when there is none;
/// [`Error::Refused`] for anything cable did not write, which is left alone.
pub fn remove_output(target: &Path) -> Result<bool, Error> {
    let _aside = registry();
    match inspect_dir(target)? {
        Existing::Absent => Ok(false),
        Existing::Empty | Existing::Output(_) => {
            let old = sibling(target, "old");
            remove_any(&old);
            fs::rename(target, &old).map_err(io_error(target))?;
            fs::remove_dir_all(&old).map_err(io_error(&old))?;
            Ok(true)
        }
    }
}

impl Drop for Aside {
    fn drop(&mut self) {
        if !self.done {
            let mut aside = registry();
            remove_any(&self.dir);
            aside.retain(|p| *p != self.dir);
        }
    }
}

/// Checks that each of `names` in the directory `target` is absent or a
/// regular file that `target`'s manifest lists; returns the manifest.
fn check_files(target: &Path, names: &[&str]) -> Result<Option<Manifest>, Error> {
    let manifest = Manifest::read(target).map_err(|why| {
        refused(
            target,
            format!("its {MARKER} cannot be read ({why}), so it is not an output of cable"),
        )
    })?;
    for name in names {
        let path = target.join(name);
        let meta = match fs::symlink_metadata(&path) {
            Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
            Err(e) => return Err(io_error(&path)(e)),
            Ok(meta) => meta,
        };
        if !meta.file_type().is_file() {
            return Err(refused(
                target,
                format!(
                    "`{name}` is {}, not a picture that cable drew; not replacing it",
                    describe(&meta)
                ),
            ));
        }
        match &manifest {
            Some(m) if m.files.iter().any(|f| f == name) => {}
            Some(_) => {
                return Err(refused(
                    target,
                    format!(
                        "holds `{name}`, which cable did not write (it is not in {MARKER}); \
                         not replacing it"
                    ),
                ));
            }
            None => {
                return Err(refused(
                    target,
                    format!(
                        "holds `{name}` but has no {MARKER}, so cable did not write it; \
                         not replacing it"
                    ),
                ));
            }
        }
    }
    Ok(manifest)
}

/// Files `names` to be written into the existing directory `target`: checks
/// that each is absent or one that `cable` wrote (listed in the manifest),
/// and creates a directory beside `target` to write them into.
pub fn begin_into(target: &Path, names: &[&str]) -> Result<Aside, Error> {
    catch_signals();
    check_files(target, names)?;
    // A name to put the directory beside, also for `.` and `..`.
    let target = fs::canonicalize(target).map_err(io_error(target))?;
    if target.file_name().is_none() {
        return Err(refused(&target, "cannot write beside a root directory"));
    }
    clean_stale(&target);
    let dir = sibling(&target, "partial");
    let mut aside = registry();
    create_marked(&dir, "pictures")?;
    aside.push(dir.clone());
    Ok(Aside {
        dir,
        target,
        kind: "pictures",
        done: false,
    })
}

// --- Output files -----------------------------------------------------------

/// A file being written aside for a target, in a directory of its own
/// beside it that cable marks as its own (as [`begin`]'s); removed unless
/// committed.
#[derive(Debug)]
pub struct AsideFile {
    dir: PathBuf,
    path: PathBuf,
    target: PathBuf,
    file: Option<fs::File>,
}

/// Checks that `target` may be replaced (absent or a regular file), removes
/// stale debris beside it and creates the file to write into, registered for
/// the signals.
pub fn begin_file(target: &Path) -> Result<AsideFile, Error> {
    catch_signals();
    if target.file_name().is_none() {
        return Err(refused(target, "name a file to write"));
    }
    inspect_file(target)?;
    clean_stale(target);
    let dir = sibling(target, "partial");
    let mut aside = registry();
    create_marked(&dir, "file")?;
    aside.push(dir.clone());
    let path = dir.join(target.file_name().unwrap_or_else(|| "out".as_ref()));
    let file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
        .map_err(io_error(target))?;
    Ok(AsideFile {
        dir,
        path,
        target: target.to_owned(),
        file: Some(file),
    })
}

impl AsideFile {
    /// The file to write.
    pub fn file(&mut self) -> &mut fs::File {
        self.file.as_mut().expect("open until committed")
    }

    /// Flushes the file to disk and renames it into place.
    pub fn commit(mut self) -> Result<(), Error> {
        if let Some(file) = self.file.take() {
            file.sync_all().map_err(io_error(&self.target))?;
        }
        let mut aside = registry();
        inspect_file(&self.target)?;
        fs::rename(&self.path, &self.target).map_err(io_error(&self.target))?;
        remove_any(&self.dir);
        aside.retain(|p| *p != self.dir);
        Ok(())
    }
}

impl Drop for AsideFile {
    fn drop(&mut self) {
        let mut aside = registry();
        if aside.contains(&self.dir) {
            self.file = None;
            remove_any(&self.dir);
            aside.retain(|p| *p != self.dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_manifest_reads_back() {
        let dir = std::env::temp_dir().join(format!("cable-output-unit-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let m = Manifest {
            kind: "run".into(),
            complete: false,
            files: vec!["frames.csv".into(), "run.json".into()],
        };
        m.write(&dir.join(MARKER)).unwrap();
        assert_eq!(Manifest::read(&dir), Ok(Some(m)));
        fs::write(dir.join("frames.csv"), "t\n").unwrap();
        assert!(matches!(inspect_dir(&dir), Ok(Existing::Output(_))));
        fs::write(dir.join("thesis.tex"), "mine").unwrap();
        let err = inspect_dir(&dir).unwrap_err();
        assert!(err.to_string().contains("`thesis.tex`"), "{err}");
        assert_eq!(err.exit_code(), 2);
        fs::remove_dir_all(&dir).unwrap();
    }
}
