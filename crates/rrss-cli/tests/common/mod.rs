//! Helpers shared by the integration tests: run the real `rrss` binary
//! in a temporary directory and read what it wrote.
#![allow(dead_code)]

use assert_cmd::Command;
use std::collections::BTreeMap;
use std::path::Path;

/// The `rrss` binary under test: the one cargo built for these tests, or
/// `RRSS_TEST_BIN` when set (to run the tests against another build,
/// e.g. to show that a test fails on the code before a change).
pub fn bin() -> std::path::PathBuf {
    std::env::var_os("RRSS_TEST_BIN").map_or_else(|| env!("CARGO_BIN_EXE_rrss").into(), Into::into)
}

/// The `rrss` binary under test ([`bin`]), run in `dir`.
pub fn rrss(dir: &Path) -> Command {
    let mut c = Command::new(bin());
    c.current_dir(dir);
    c
}

/// A CSV file as header and numeric rows.
pub struct Csv {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Csv {
    pub fn parse(text: &str) -> Csv {
        let mut lines = text.lines();
        let header = lines
            .next()
            .expect("a header row")
            .split(',')
            .map(str::to_string)
            .collect::<Vec<_>>();
        let rows = lines
            .map(|l| {
                let r: Vec<f64> = l
                    .split(',')
                    .map(|v| {
                        v.parse()
                            .unwrap_or_else(|_| panic!("`{v}` is not a number in `{l}`"))
                    })
                    .collect();
                assert_eq!(r.len(), header.len(), "row `{l}`");
                r
            })
            .collect();
        Csv { header, rows }
    }

    pub fn read(path: &Path) -> Csv {
        Csv::parse(
            &std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        )
    }

    /// Index of a column by name.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }

    /// One column's values.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let j = self.col(name);
        self.rows.iter().map(|r| r[j]).collect()
    }
}

/// Every file in `dir` with its contents, to show that a failed run
/// changed nothing.
pub fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            let data = if e.path().is_file() {
                std::fs::read(e.path()).unwrap()
            } else {
                b"<dir>".to_vec()
            };
            (name, data)
        })
        .collect()
}

/// `|a - b| <= tol * max(1, |a|, |b|)`.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

/// A robot file with a non-trivial drive table (the default robot
/// otherwise), for the unit-conversion tests.
pub const DRIVE_ROBOT: &str = "\
[drive]
counts_per_rev = 4096
gear_ratio = 7.5
sign = [1, -1, 1, -1]
zero_offset = [0.1, -0.2, 0.0, 0.3]
";
