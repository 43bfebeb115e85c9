//! Output sinks: stdout, or a file written to a temporary file beside
//! the target and renamed onto it only when complete, so a failed run
//! never leaves a partial file or clobbers an existing one.

use anyhow::{anyhow, Context, Result};
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// Buffer size of file and stdout writers.
pub const BUFFER: usize = 1 << 16;

/// A file that appears at its target path only on [`AtomicFile::commit`].
pub struct AtomicFile {
    tmp: BufWriter<NamedTempFile>,
    target: PathBuf,
    flag: &'static str,
}

impl AtomicFile {
    /// Creates the temporary file beside `target`; `flag` names the
    /// option in error messages.
    pub fn create(target: &Path, flag: &'static str) -> Result<Self> {
        if target.is_dir() {
            return Err(anyhow!("{flag} {}: is a directory", target.display()));
        }
        let name = target
            .file_name()
            .ok_or_else(|| anyhow!("{flag} {}: not a file name", target.display()))?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        let prefix = format!(".{}.", name.to_string_lossy());
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // Keep the mode of a file being replaced; new files get rw-r--r--.
            let mode = fs::metadata(target).map_or(0o644, |m| m.permissions().mode() & 0o7777);
            builder.permissions(fs::Permissions::from_mode(mode));
        }
        let tmp = builder.tempfile_in(dir).map_err(|e| {
            anyhow!(
                "{flag} {}: cannot create a file in {}: {e}",
                target.display(),
                dir.display()
            )
        })?;
        Ok(AtomicFile {
            tmp: BufWriter::with_capacity(BUFFER, tmp),
            target: target.to_path_buf(),
            flag,
        })
    }

    /// Flushes the data and renames the temporary file onto the target.
    pub fn commit(self) -> Result<()> {
        let (flag, target) = (self.flag, self.target);
        let tmp = self
            .tmp
            .into_inner()
            .map_err(|e| anyhow!("{flag} {}: {}", target.display(), e.error()))?;
        tmp.as_file()
            .sync_data()
            .with_context(|| format!("{flag} {}", target.display()))?;
        tmp.persist(&target).map_err(|e| {
            anyhow!(
                "{flag} {}: cannot rename the finished file onto it: {}",
                target.display(),
                e.error
            )
        })?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.tmp.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.tmp.write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.tmp.flush()
    }
}

/// Where output goes: stdout or an atomic file.
pub enum Sink {
    Stdout(BufWriter<io::StdoutLock<'static>>),
    File(AtomicFile),
}

impl Sink {
    /// `None` or `-` is stdout.
    pub fn open(out: Option<&Path>, flag: &'static str) -> Result<Sink> {
        match out {
            None => Ok(Sink::stdout()),
            Some(p) if p.as_os_str() == "-" => Ok(Sink::stdout()),
            Some(p) => Ok(Sink::File(AtomicFile::create(p, flag)?)),
        }
    }

    pub fn stdout() -> Sink {
        Sink::Stdout(BufWriter::with_capacity(BUFFER, io::stdout().lock()))
    }

    /// True for stdout.
    pub fn is_stdout(out: Option<&Path>) -> bool {
        out.is_none_or(|p| p.as_os_str() == "-")
    }

    /// Flushes stdout, or commits the file.
    pub fn finish(self) -> Result<()> {
        match self {
            Sink::Stdout(mut w) => {
                w.flush()?;
                Ok(())
            }
            Sink::File(f) => f.commit(),
        }
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Sink::Stdout(w) => w.write(buf),
            Sink::File(f) => f.write(buf),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match self {
            Sink::Stdout(w) => w.write_all(buf),
            Sink::File(f) => f.write_all(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match self {
            Sink::Stdout(w) => w.flush(),
            Sink::File(f) => f.flush(),
        }
    }
}

/// Writes `text` to `out` (stdout for `None`/`-`) atomically.
/// Prints a command's report on stdout: pretty JSON with `json`, else
/// the text that `text` makes of it.
pub fn print_report<R: serde::Serialize>(
    report: &R,
    json: bool,
    text: impl FnOnce(&R) -> String,
) -> Result<()> {
    let mut out = io::stdout().lock();
    if json {
        out.write_all(serde_json::to_string_pretty(report)?.as_bytes())?;
        out.write_all(b"\n")?;
    } else {
        out.write_all(text(report).as_bytes())?;
    }
    out.flush()?;
    Ok(())
}

pub fn write_text(out: Option<&Path>, flag: &'static str, text: &str) -> Result<()> {
    let mut sink = Sink::open(out, flag)?;
    sink.write_all(text.as_bytes())?;
    sink.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_file_leaves_nothing_and_commit_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        fs::write(&target, "old").unwrap();
        {
            let mut f = AtomicFile::create(&target, "--out").unwrap();
            f.write_all(b"partial").unwrap();
        }
        assert_eq!(fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        let mut f = AtomicFile::create(&target, "--out").unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
