//! What `--out` does with what is already at the path (issue 19, items
//! 11 and 12): regular files are replaced atomically, symbolic links are
//! followed (the target replaced, the link kept), devices, FIFOs and
//! stdout are written straight through; an interrupted write leaves no
//! temporary file and the previous file as it was; outputs above
//! `--max-size` are refused before anything is written.
#![cfg(unix)]

mod common;

use common::{rrss, snapshot};
use std::fs;
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The default plan's CSV, as `rrss plan` prints it on stdout.
fn default_csv(dir: &Path) -> Vec<u8> {
    let out = rrss(dir).arg("plan").output().unwrap();
    assert!(out.status.success());
    assert!(out.stdout.starts_with(b"t_s,"));
    out.stdout
}

/// Waits for `child` up to `limit`; kills it and returns `None` if it is
/// still running then.
fn wait_for(child: &mut Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Names of the files in `dir`.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_fifo_is_written_through_and_stays_a_fifo() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.csv");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success(), "mkfifo");
    let want = default_csv(dir.path());
    // The reader: `cat` blocks until rrss opens the FIFO for writing.
    let got_path = dir.path().join("read-back");
    let mut cat = Command::new("cat")
        .arg("pipe.csv")
        .current_dir(dir.path())
        .stdout(fs::File::create(&got_path).unwrap())
        .spawn()
        .unwrap();
    rrss(dir.path())
        .args(["plan", "--out", "pipe.csv"])
        .assert()
        .success();
    let status = wait_for(&mut cat, Duration::from_secs(10));
    assert!(
        status.is_some_and(|s| s.success()),
        "the reader of the FIFO got no end of file: rrss did not write the FIFO"
    );
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(fs::read(&got_path).unwrap(), want);
    assert_eq!(names(dir.path()), ["pipe.csv", "read-back"]);
}

/// Writes the default plan to the character device `dev` (or a link to
/// one), which must stay one; `dir` must gain no file.
fn write_to_device(dir: &Path, dev: &Path) {
    let before = names(dir);
    rrss(dir)
        .args(["plan", "--out"])
        .arg(dev)
        .assert()
        .success();
    let meta = fs::metadata(dev).unwrap();
    assert!(
        meta.file_type().is_char_device(),
        "{} is no longer a character device",
        dev.display()
    );
    assert_eq!(names(dir), before);
}

#[test]
fn dev_null_stays_a_character_device() {
    let dir = tempfile::tempdir().unwrap();
    // As root, first on a private copy of /dev/null (major 1, minor 3),
    // so that a regression replaces that one and fails here before the
    // system's is tried.
    let private = dir.path().join("null");
    let made = Command::new("mknod")
        .arg(&private)
        .args(["c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if made {
        write_to_device(dir.path(), &private);
    }
    write_to_device(dir.path(), Path::new("/dev/null"));
    // Through a link to it as well: the link and the device stay.
    std::os::unix::fs::symlink("/dev/null", dir.path().join("to-null")).unwrap();
    write_to_device(dir.path(), &dir.path().join("to-null"));
    assert!(fs::symlink_metadata(dir.path().join("to-null"))
        .unwrap()
        .file_type()
        .is_symlink());
}

#[test]
fn dash_and_dev_stdout_are_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let want = default_csv(dir.path());
    // A private link to /dev/stdout first: a regression replaces it and
    // fails here, before the system's /dev/stdout is tried.
    std::os::unix::fs::symlink("/dev/stdout", dir.path().join("my-stdout")).unwrap();
    for out in ["my-stdout", "-", "/dev/stdout"] {
        let got = rrss(dir.path())
            .args(["plan", "--out", out])
            .output()
            .unwrap();
        assert!(got.status.success(), "--out {out}");
        assert_eq!(got.stdout, want, "--out {out}");
    }
    // Also when stdout is a file the shell opened: it is written through
    // its descriptor, not replaced (the shell's file keeps the data).
    let dir_s = dir.path().display().to_string();
    let script = format!(
        "{} plan --out /dev/stdout > {dir_s}/shell.csv 2>/dev/null",
        common::bin().display()
    );
    assert!(Command::new("sh")
        .arg("-c")
        .arg(&script)
        .status()
        .unwrap()
        .success());
    assert_eq!(fs::read(dir.path().join("shell.csv")).unwrap(), want);
    assert_eq!(names(dir.path()), ["my-stdout", "shell.csv"]);
    // `--json` needs the setpoints in a file: /dev/stdout is stdout.
    rrss(dir.path())
        .args(["plan", "--json", "--out", "/dev/stdout"])
        .assert()
        .code(2);
}

#[test]
fn a_symlink_is_followed_its_target_replaced_and_the_link_kept() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fs::create_dir(d.join("data")).unwrap();
    fs::write(d.join("data/real.csv"), "old\n").unwrap();
    std::os::unix::fs::symlink("data/real.csv", d.join("link.csv")).unwrap();
    // A chain: chain.csv -> link.csv -> data/real.csv.
    std::os::unix::fs::symlink("link.csv", d.join("chain.csv")).unwrap();
    // A dangling link: its target is created.
    std::os::unix::fs::symlink("data/new.csv", d.join("dangling.csv")).unwrap();
    let want = default_csv(d);
    for (link, target, shown) in [
        ("link.csv", "data/real.csv", "data/real.csv"),
        ("chain.csv", "data/real.csv", "link.csv"),
        ("dangling.csv", "data/new.csv", "data/new.csv"),
    ] {
        fs::write(d.join("data/real.csv"), "old\n").unwrap();
        rrss(d).args(["plan", "--out", link]).assert().success();
        let meta = fs::symlink_metadata(d.join(link)).unwrap();
        assert!(meta.file_type().is_symlink(), "{link} was replaced");
        assert_eq!(fs::read_link(d.join(link)).unwrap(), Path::new(shown));
        assert_eq!(fs::read(d.join(target)).unwrap(), want, "{link}");
    }
    // No temporary file left in either directory.
    assert_eq!(names(d), ["chain.csv", "dangling.csv", "data", "link.csv"]);
    assert_eq!(names(&d.join("data")), ["new.csv", "real.csv"]);
    // A link to a directory is refused and changes nothing.
    std::os::unix::fs::symlink("data", d.join("dir-link")).unwrap();
    let before = snapshot(d);
    let out = rrss(d)
        .args(["plan", "--out", "dir-link"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--out dir-link (-> data): is a directory"),
        "{err}"
    );
    assert_eq!(snapshot(d), before);
}

/// SIGTERM and SIGINT (Ctrl-C) during a long write: exit status 143 and
/// 130, no temporary file left, the previous file unchanged.
#[test]
fn an_interrupted_write_leaves_the_previous_file_and_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        fs::write(d.join("big.csv"), "previous\n").unwrap();
        // About 1.3 GB of full-state rows: seconds of writing.
        let mut child = std::process::Command::new(common::bin())
            .args([
                "plan",
                "--cycle",
                "--dwell",
                "20",
                "--dt",
                "1e-5",
                "--state",
                "full",
                "--max-size",
                "2G",
                "--out",
                "big.csv",
            ])
            .current_dir(d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the temporary file has data, then interrupt.
        let start = Instant::now();
        let tmp = loop {
            let found = fs::read_dir(d).unwrap().find_map(|e| {
                let e = e.unwrap();
                let name = e.file_name().to_string_lossy().into_owned();
                let len = e.metadata().map_or(0, |m| m.len());
                (name.starts_with(".big.csv.") && name.ends_with(".tmp") && len > 0).then_some(name)
            });
            if let Some(name) = found {
                break name;
            }
            assert!(
                child.try_wait().unwrap().is_none(),
                "rrss ended before writing"
            );
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "no temporary file"
            );
            std::thread::sleep(Duration::from_millis(10));
        };
        let sent = Command::new("kill")
            .args(["-s", signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let status = wait_for(&mut child, Duration::from_secs(20)).expect("rrss did not stop");
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        assert_eq!(
            status.code(),
            Some(code),
            "SIG{signal}: {status:?}, stderr {err}"
        );
        assert!(err.contains("interrupted"), "{err}");
        assert_eq!(names(d), ["big.csv"], "SIG{signal}: {tmp} left behind");
        assert_eq!(fs::read_to_string(d.join("big.csv")).unwrap(), "previous\n");
    }
}
