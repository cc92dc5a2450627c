//! Where the program's output goes. Every output path is checked, and its missing parent
//! directories created, before any work starts, so a typo costs nothing; standard output
//! tells a reader that went away (closed pipe: quiet end) from a full disk (an error naming
//! standard output).

use anyhow::{bail, Context, Result};
use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Exit status when standard output was closed by its reader: the conventional 128 +
/// SIGPIPE, as a program killed by the signal reports it in a shell.
pub const EXIT_STDOUT_CLOSED: u8 = 141;

/// The reader of standard output went away (closed pipe): the program ends quietly with
/// [`EXIT_STDOUT_CLOSED`].
#[derive(Debug)]
pub struct StdoutClosed;

impl std::fmt::Display for StdoutClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed")
    }
}

impl std::error::Error for StdoutClosed {}

/// Whether `e` (or one of its causes) is a closed standard output.
pub fn is_stdout_closed(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.is::<StdoutClosed>())
}

/// The error for a failed write to standard output: [`StdoutClosed`] for a closed pipe,
/// otherwise the cause with standard output named (a full disk, `> /dev/full`).
pub fn stdout_error(e: io::Error) -> anyhow::Error {
    if e.kind() == io::ErrorKind::BrokenPipe {
        anyhow::Error::new(StdoutClosed)
    } else {
        anyhow::Error::new(e).context("cannot write standard output")
    }
}

/// Writes `text` to standard output and flushes it.
pub fn print(text: &str) -> Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(stdout_error)
}

/// `println!` for results: writes a line to standard output and returns from the enclosing
/// function with the error of [`print`] when that fails (closed pipe, full disk).
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::output::print(&format!("{}\n", format_args!($($arg)*)))?
    };
}
pub(crate) use outln;

/// A message for the user on standard error. A closed or full standard error is ignored
/// (there is nowhere left to report it), never a panic.
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}
pub(crate) use note;

/// An output file, created (with its missing parent directories) before the work whose
/// result it will hold.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    file: File,
}

/// Creates the missing parent directories of `path`; `what` names the output in errors.
fn create_parents(path: &Path, what: &str) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the directory of {what} {}", path.display())),
        _ => Ok(()),
    }
}

impl OutputFile {
    /// Checks and opens `path` for writing (truncating it): a directory is an error,
    /// missing parent directories are created. `what` names the output in errors, such as
    /// `"--json file"`.
    pub fn create(path: &Path, what: &str) -> Result<OutputFile> {
        if path.is_dir() {
            bail!("{what} {} is a directory; give a file name", path.display());
        }
        create_parents(path, what)?;
        let file = File::create(path)
            .with_context(|| format!("cannot create {what} {}", path.display()))?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            file,
        })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The open file, for streaming output; errors of writes to it should name
    /// [`OutputFile::path`].
    pub fn file(&mut self) -> &mut File {
        &mut self.file
    }

    /// Writes `bytes` as the whole content; the error names the file.
    pub fn write_all(mut self, bytes: &[u8]) -> Result<()> {
        self.file
            .write_all(bytes)
            .and_then(|()| self.file.flush())
            .with_context(|| format!("cannot write {}", self.path.display()))
    }
}

/// Where a `--json PATH` output goes: a file, or standard output for `-`.
#[derive(Debug)]
pub enum JsonOut {
    /// `-`: standard output.
    Stdout,
    /// A file, created before the work.
    File(OutputFile),
}

impl JsonOut {
    /// Checks `path` (`-` is standard output) before the work; see [`OutputFile::create`].
    pub fn create(path: &Path, what: &str) -> Result<JsonOut> {
        if path.as_os_str() == "-" {
            Ok(JsonOut::Stdout)
        } else {
            OutputFile::create(path, what).map(JsonOut::File)
        }
    }

    /// Writes `text` and a newline.
    pub fn write(self, text: &str) -> Result<()> {
        let line = format!("{text}\n");
        match self {
            JsonOut::Stdout => print(&line),
            JsonOut::File(f) => f.write_all(line.as_bytes()),
        }
    }
}

/// Checks an output directory before the work: creates it (and its parents); a file of
/// that name is an error. `what` names the output in errors, such as `"--figures"`.
pub fn create_dir(dir: &Path, what: &str) -> Result<PathBuf> {
    if dir.exists() && !dir.is_dir() {
        bail!("{what} {} is a file, not a directory", dir.display());
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create {what} directory {}", dir.display()))?;
    Ok(dir.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("sslplan-output-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_file_gets_its_missing_parents_and_its_content() {
        let d = scratch("parents");
        let p = d.join("a/b/c.json");
        let f = OutputFile::create(&p, "--json file").unwrap();
        assert!(p.exists(), "created before the work");
        f.write_all(b"{}").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "{}");
    }

    #[test]
    fn a_directory_as_a_file_and_a_file_as_a_directory_are_errors() {
        let d = scratch("kinds");
        let e = OutputFile::create(&d, "--json file")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("is a directory") && e.contains("--json file"),
            "{e}"
        );
        let f = d.join("plain");
        std::fs::write(&f, "x").unwrap();
        let e = create_dir(&f, "--figures").unwrap_err().to_string();
        assert!(e.contains("is a file") && e.contains("--figures"), "{e}");
    }

    #[test]
    fn a_closed_pipe_is_told_apart_from_other_write_errors() {
        let closed = stdout_error(io::Error::from(io::ErrorKind::BrokenPipe));
        assert!(is_stdout_closed(&closed));
        let full = stdout_error(io::Error::from_raw_os_error(28));
        assert!(!is_stdout_closed(&full));
        assert!(format!("{full:#}").contains("standard output"), "{full:#}");
    }
}
