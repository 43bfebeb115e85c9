//! Output sinks, by what the output path is:
//!
//! * `-` (and `/dev/stdout`, `/dev/fd/1`, `/proc/self/fd/1`): stdout;
//! * a regular file, or a path that does not exist yet: written to a
//!   temporary file beside it and renamed onto it only when complete, so
//!   a failed or interrupted run never leaves a partial file or clobbers
//!   an existing one ([`AtomicFile`]);
//! * a symbolic link: the same for the file it points to (followed to
//!   the end of the chain); the link itself stays;
//! * a character device (`/dev/null`) or a FIFO, and the other
//!   `/dev/fd/N` aliases: opened and written straight through (no
//!   temporary file, no rename: they cannot be replaced);
//! * a directory, a block device or a socket: refused.

use crate::interrupt;
use anyhow::{anyhow, Context, Result};
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// Buffer size of file and stdout writers.
pub const BUFFER: usize = 1 << 16;

/// Where an output path leads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Dest {
    /// This process's stdout.
    Stdout,
    /// A regular file (existing or new) at this path, replaced atomically.
    Atomic(PathBuf),
    /// A device or FIFO at this path, written straight through.
    Direct(PathBuf),
}

/// Paths that are this process's stdout.
fn is_stdout_alias(p: &Path) -> bool {
    ["-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"]
        .iter()
        .any(|a| p.as_os_str() == *a)
}

/// Paths that name an open file descriptor (`/dev/stderr`, `/dev/fd/N`,
/// `/proc/self/fd/N`, `/proc/PID/fd/N`): what they lead to is not ours to
/// replace.
fn is_fd_alias(p: &Path) -> bool {
    let s = p.to_string_lossy();
    s == "/dev/stderr"
        || s.starts_with("/dev/fd/")
        || (s.starts_with("/proc/") && s.split('/').nth(3) == Some("fd"))
}

impl Dest {
    /// Classifies `path` (given as `flag`'s value), following symbolic
    /// links to the file they point to.
    pub fn of(path: &Path, flag: &str) -> Result<Dest> {
        let shown = path.display();
        let mut cur = path.to_path_buf();
        for _ in 0..40 {
            if is_stdout_alias(&cur) {
                return Ok(Dest::Stdout);
            }
            if is_fd_alias(&cur) {
                return Ok(Dest::Direct(cur));
            }
            let meta = match fs::symlink_metadata(&cur) {
                Ok(m) => m,
                // A new file (or one we may not look at: creating the
                // temporary file beside it then says why not).
                Err(_) => return Ok(Dest::Atomic(cur)),
            };
            let kind = meta.file_type();
            if kind.is_symlink() {
                let to = fs::read_link(&cur)
                    .with_context(|| format!("{flag} {shown}: cannot read the link"))?;
                cur = match cur.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
                continue;
            }
            if kind.is_file() {
                return Ok(Dest::Atomic(cur));
            }
            if kind.is_dir() {
                return Err(anyhow!("{flag} {}: is a directory", via(path, &cur)));
            }
            #[cfg(unix)]
            {
                use std::os::unix::fs::FileTypeExt;
                if kind.is_block_device() {
                    return Err(anyhow!(
                        "{flag} {}: is a block device (not written: a setpoint file is no disk image)",
                        via(path, &cur)
                    ));
                }
                if kind.is_socket() {
                    return Err(anyhow!("{flag} {}: is a socket", via(path, &cur)));
                }
            }
            // A character device or a FIFO.
            return Ok(Dest::Direct(cur));
        }
        Err(anyhow!("{flag} {shown}: too many levels of symbolic links"))
    }
}

/// `path`, or `path (-> target)` when a link led elsewhere.
fn via(path: &Path, target: &Path) -> String {
    if path == target {
        path.display().to_string()
    } else {
        format!("{} (-> {})", path.display(), target.display())
    }
}

/// A file that appears at its target path only on [`AtomicFile::commit`];
/// until then its data is in a temporary file beside the target
/// (`.NAME.XXXXXX.tmp`), which is removed if the run fails or is
/// interrupted ([`crate::interrupt`]).
pub struct AtomicFile {
    tmp: Option<BufWriter<NamedTempFile>>,
    tmp_path: PathBuf,
    target: PathBuf,
    /// The path as given, with the target when a link led to it.
    shown: String,
    flag: &'static str,
}

impl AtomicFile {
    /// Creates the temporary file beside `target` (a regular file or a
    /// new one), reached from the path `given` (through symbolic links);
    /// messages name `flag` and `given`.
    pub fn create(given: &Path, target: &Path, flag: &'static str) -> Result<Self> {
        let shown = via(given, target);
        if target.is_dir() {
            return Err(anyhow!("{flag} {shown}: is a directory"));
        }
        let name = target
            .file_name()
            .ok_or_else(|| anyhow!("{flag} {shown}: not a file name"))?;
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
                "{flag} {shown}: cannot create a file in {}: {e}",
                dir.display()
            )
        })?;
        let tmp_path = tmp.path().to_path_buf();
        interrupt::register(&tmp_path);
        Ok(AtomicFile {
            tmp: Some(BufWriter::with_capacity(BUFFER, tmp)),
            tmp_path,
            target: target.to_path_buf(),
            shown,
            flag,
        })
    }

    /// Flushes the data and renames the temporary file onto the target.
    pub fn commit(mut self) -> Result<()> {
        let (flag, shown) = (self.flag, &self.shown);
        let Some(tmp) = self.tmp.take() else {
            return Ok(());
        };
        let tmp = tmp
            .into_inner()
            .map_err(|e| anyhow!("{flag} {shown}: {}", e.error()))?;
        tmp.as_file()
            .sync_data()
            .with_context(|| format!("{flag} {shown}"))?;
        interrupt::finish(&self.tmp_path, || tmp.persist(&self.target)).map_err(|e| {
            anyhow!(
                "{flag} {shown}: cannot rename the finished file onto it: {}",
                e.error
            )
        })?;
        Ok(())
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<NamedTempFile>> {
        self.tmp
            .as_mut()
            .ok_or_else(|| io::Error::other("the output file is already committed"))
    }
}

/// An unfinished file is removed (by `NamedTempFile`) and forgotten.
impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            // Remove before unregistering: a signal in between still finds it.
            drop(tmp);
            interrupt::unregister(&self.tmp_path);
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer()?.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer()?.write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

/// A device or FIFO, written straight through.
pub struct DirectFile {
    w: BufWriter<fs::File>,
    shown: String,
    flag: &'static str,
}

/// Where output goes: stdout, an atomic file or a device.
pub enum Sink {
    Stdout(BufWriter<io::StdoutLock<'static>>),
    File(AtomicFile),
    Direct(DirectFile),
}

impl Sink {
    /// `None` or `-` is stdout; otherwise as [`Dest::of`] says.
    pub fn open(out: Option<&Path>, flag: &'static str) -> Result<Sink> {
        let Some(p) = out else {
            return Ok(Sink::stdout());
        };
        match Dest::of(p, flag)? {
            Dest::Stdout => Ok(Sink::stdout()),
            Dest::Atomic(target) => Ok(Sink::File(AtomicFile::create(p, &target, flag)?)),
            Dest::Direct(target) => {
                let shown = via(p, &target);
                // Written, not created or truncated: it is a device or a FIFO.
                let file = fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| anyhow!("{flag} {shown}: cannot open it for writing: {e}"))?;
                Ok(Sink::Direct(DirectFile {
                    w: BufWriter::with_capacity(BUFFER, file),
                    shown,
                    flag,
                }))
            }
        }
    }

    pub fn stdout() -> Sink {
        Sink::Stdout(BufWriter::with_capacity(BUFFER, io::stdout().lock()))
    }

    /// True when `out` is stdout (`None`, `-`, `/dev/stdout`, or a link
    /// to it).
    pub fn is_stdout(out: Option<&Path>) -> bool {
        out.is_none_or(|p| matches!(Dest::of(p, ""), Ok(Dest::Stdout)))
    }

    /// Flushes stdout or the device, or commits the file.
    pub fn finish(self) -> Result<()> {
        match self {
            Sink::Stdout(mut w) => {
                w.flush()?;
                Ok(())
            }
            Sink::File(f) => f.commit(),
            Sink::Direct(mut d) => {
                d.w.flush()
                    .map_err(|e| anyhow!("{} {}: {e}", d.flag, d.shown))
            }
        }
    }

    fn writer(&mut self) -> &mut dyn Write {
        match self {
            Sink::Stdout(w) => w,
            Sink::File(f) => f,
            Sink::Direct(d) => &mut d.w,
        }
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer().write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer().write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.writer().flush()
    }
}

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

/// Writes `text` to `out` (stdout for `None`/`-`), as [`Sink::open`] says.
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
            let mut f = AtomicFile::create(&target, &target, "--out").unwrap();
            f.write_all(b"partial").unwrap();
        }
        assert_eq!(fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        let mut f = AtomicFile::create(&target, &target, "--out").unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn paths_are_classified_by_what_they_are() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("f.csv");
        fs::write(&file, "x").unwrap();
        let new = dir.path().join("new.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("f.csv", &link).unwrap();
        let dangling = dir.path().join("dangling.csv");
        std::os::unix::fs::symlink("sub/none.csv", &dangling).unwrap();
        let of = |p: &Path| Dest::of(p, "--out");
        assert_eq!(of(&file).unwrap(), Dest::Atomic(file.clone()));
        assert_eq!(of(&new).unwrap(), Dest::Atomic(new.clone()));
        assert_eq!(of(&link).unwrap(), Dest::Atomic(dir.path().join("f.csv")));
        assert_eq!(
            of(&dangling).unwrap(),
            Dest::Atomic(dir.path().join("sub/none.csv"))
        );
        for p in ["-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
            assert_eq!(of(Path::new(p)).unwrap(), Dest::Stdout, "{p}");
        }
        assert_eq!(
            of(Path::new("/dev/null")).unwrap(),
            Dest::Direct("/dev/null".into())
        );
        assert!(matches!(
            of(Path::new("/dev/stderr")).unwrap(),
            Dest::Direct(_)
        ));
        let e = of(dir.path()).unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        let inner = dir.path().join("a");
        std::os::unix::fs::symlink("b", &inner).unwrap();
        std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
        let e = of(&inner).unwrap_err().to_string();
        assert!(e.contains("symbolic links"), "{e}");
    }
}
