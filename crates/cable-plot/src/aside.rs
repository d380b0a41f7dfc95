//! The pictures are written aside and put into place together.
//!
//! Each picture is written to a hidden sibling of its target,
//! `.NAME.tmp-PID`, and only when all of them have been drawn and written
//! are they renamed into place, so a drawing or a write that fails (a full
//! disk) leaves the previous pictures, or none, and no temporary file:
//! never some new pictures beside old ones.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::PlotError;

/// A file written beside its target, removed when dropped unless it was
/// put into place by [`place_all`].
#[derive(Debug)]
pub struct Aside {
    temp: PathBuf,
    target: PathBuf,
    placed: bool,
}

impl Drop for Aside {
    fn drop(&mut self) {
        if !self.placed {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// `.NAME.KIND-PID` beside `target`.
fn sibling(target: &Path, kind: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "picture".into());
    target.with_file_name(format!(".{name}.{kind}-{}", std::process::id()))
}

fn output_error(path: &Path, cause: io::Error) -> PlotError {
    PlotError::Output {
        path: path.display().to_string(),
        cause,
    }
}

/// Writes `bytes` aside for `target`.
pub fn write(target: &Path, bytes: &[u8]) -> Result<Aside, PlotError> {
    write_with(target, |file| file.write_all(bytes))
}

/// [`write`], the bytes written by `write` (through a buffer), for a file
/// that need not be held in memory whole.
pub fn write_with(
    target: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<Aside, PlotError> {
    let aside = Aside {
        temp: sibling(target, "tmp"),
        target: target.to_path_buf(),
        placed: false,
    };
    let written = (|| {
        let mut file = io::BufWriter::with_capacity(1 << 16, fs::File::create(&aside.temp)?);
        write(&mut file)?;
        file.into_inner().map_err(|e| e.into_error())?;
        Ok(())
    })();
    // On failure `aside` is dropped, and what was written of it removed.
    written.map_err(|cause| output_error(target, cause))?;
    Ok(aside)
}

/// Renames every file of `files` into place, or none of them.
///
/// A target that is a directory is an error before anything is renamed.
/// Each target that exists is first linked to `.NAME.old-PID`, so that if a
/// rename fails part way those already renamed are put back as they were
/// (removed where there was none). Where the file system has no hard links
/// the previous file cannot be kept that way and is replaced without it
/// (only a rename failing after the checks would then lose it).
pub fn place_all(mut files: Vec<Aside>) -> Result<(), PlotError> {
    for f in &files {
        if fs::symlink_metadata(&f.target).is_ok_and(|m| m.is_dir()) {
            return Err(output_error(
                &f.target,
                io::Error::other("is a directory, not a file the picture can replace"),
            ));
        }
    }
    // The previous files, kept until the new ones are all in place.
    let kept: Vec<Option<PathBuf>> = files
        .iter()
        .map(|f| {
            fs::symlink_metadata(&f.target).ok()?;
            let old = sibling(&f.target, "old");
            let _ = fs::remove_file(&old);
            fs::hard_link(&f.target, &old).ok().map(|()| old)
        })
        .collect();
    let mut failed = None;
    for (i, f) in files.iter_mut().enumerate() {
        match fs::rename(&f.temp, &f.target) {
            Ok(()) => f.placed = true,
            Err(cause) => {
                failed = Some((i, output_error(&f.target, cause)));
                break;
            }
        }
    }
    if let Some((i, _)) = failed {
        // Back as they were: the previous file, or none.
        for (f, old) in files[..i].iter().zip(&kept) {
            match old {
                Some(old) => {
                    let _ = fs::rename(old, &f.target);
                }
                None => {
                    let _ = fs::remove_file(&f.target);
                }
            }
        }
    }
    for old in kept.iter().flatten() {
        let _ = fs::remove_file(old);
    }
    match failed {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(tag: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("cable-plot-aside-{}-{tag}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn files_are_placed_together_or_not_at_all() {
        let dir = fresh("together");
        fs::write(dir.join("a.png"), "old a").unwrap();
        fs::write(dir.join("c.gif"), "old c").unwrap();
        // A rename that fails after the first has been done (its target's
        // directory is missing): the first is put back.
        let mut c = write(&dir.join("c.gif"), b"new c").unwrap();
        c.target = dir.join("missing").join("c.gif");
        let files = vec![
            write(&dir.join("a.png"), b"new a").unwrap(),
            write(&dir.join("b.png"), b"new b").unwrap(),
            c,
        ];
        let err = place_all(files).unwrap_err();
        assert!(err.to_string().contains("missing"), "{err}");
        assert_eq!(names(&dir), ["a.png", "c.gif"]);
        assert_eq!(fs::read_to_string(dir.join("a.png")).unwrap(), "old a");

        // All of them placed: the new files, nothing aside left.
        let files = vec![
            write(&dir.join("a.png"), b"new a").unwrap(),
            write(&dir.join("b.png"), b"new b").unwrap(),
        ];
        assert_eq!(names(&dir).len(), 4, "two files aside");
        place_all(files).unwrap();
        assert_eq!(names(&dir), ["a.png", "b.png", "c.gif"]);
        assert_eq!(fs::read_to_string(dir.join("a.png")).unwrap(), "new a");

        // A target that is a directory: nothing renamed, nothing left aside.
        fs::create_dir(dir.join("d.html")).unwrap();
        let files = vec![
            write(&dir.join("a.png"), b"newer a").unwrap(),
            write(&dir.join("d.html"), b"d").unwrap(),
        ];
        let err = place_all(files).unwrap_err();
        assert!(err.to_string().contains("d.html: is a directory"), "{err}");
        assert_eq!(names(&dir), ["a.png", "b.png", "c.gif", "d.html"]);
        assert_eq!(fs::read_to_string(dir.join("a.png")).unwrap(), "new a");

        // A write that fails leaves nothing aside.
        let err = write_with(&dir.join("e.png"), |f| {
            f.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("e.png: disk full"), "{err}");
        assert_eq!(names(&dir), ["a.png", "b.png", "c.gif", "d.html"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
