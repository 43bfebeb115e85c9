//! Ctrl-C (SIGINT) and SIGTERM while an output file is being written:
//! the temporary files of unfinished outputs are removed and the program
//! exits with the conventional status 128 + the signal's number (130,
//! 143).
//!
//! The handler is installed when the first temporary file is registered
//! (before that a signal ends the program as usual: there is nothing to
//! clean up). It runs on a thread of its own (`signal-hook`'s iterator:
//! the signal handler proper only wakes it), so it may take the lock that
//! [`AtomicFile`](crate::output::AtomicFile) holds while it renames a
//! finished file: a signal during the rename waits for it, finds the
//! file no longer registered and leaves the finished output in place.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, OnceLock};

/// Temporary files to remove on a signal.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temps() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic elsewhere while the lock is held leaves the list usable.
    TEMPS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Installs the handler once; failing to install it (no thread, no
/// pipe) leaves the default behaviour, which only loses the clean-up.
fn install() {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("rrss-signals".into())
            .spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    // Held until the exit, so that no rename can follow.
                    let list = temps();
                    for p in list.iter() {
                        let _ = std::fs::remove_file(p);
                    }
                    let name = if sig == SIGINT { "SIGINT" } else { "SIGTERM" };
                    let _ = writeln!(
                        std::io::stderr(),
                        "rrss: interrupted ({name}): the output was not written"
                    );
                    std::process::exit(128 + sig);
                }
            });
    });
}

/// Registers `path` for removal on a signal.
pub fn register(path: &Path) {
    install();
    temps().push(path.to_path_buf());
}

/// Unregisters `path` (it was renamed onto its target, or removed).
pub fn unregister(path: &Path) {
    temps().retain(|p| p != path);
}

/// Runs `f` (a rename) with the registry locked, then unregisters `path`:
/// a signal either comes before (and removes the file) or after (and
/// leaves the finished output alone).
pub fn finish<R>(path: &Path, f: impl FnOnce() -> R) -> R {
    let mut list = temps();
    let r = f();
    list.retain(|p| p != path);
    r
}
