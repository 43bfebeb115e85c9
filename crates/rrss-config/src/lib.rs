//! # rrss-config
//!
//! The robot file of rrss: one TOML file with the robot's dimensions,
//! joint limits, arm limits and drive table, shared by the `rrss`
//! command-line tool and the Python module.
//!
//! ```toml
//! [geometry]          # m, rad (the paper's symbols; rrss_core::Geometry)
//! r1 = 0.15
//! r2 = 0.06
//! l1 = 0.2
//! l2 = 0.45
//! zeta1 = 2.0943951023931953
//! zeta2 = 0.17453292519943295
//! zeta3 = 0.17453292519943295
//!
//! [limits]            # rad, m, dimensionless (rrss_core::RobotLimits)
//! alpha_min = -1.0471975511965976
//! alpha_max = 1.4835298641951802
//! min_transmission = 0.1
//! min_parallel = 0.08
//! work_plane_z = -0.45
//! branch = "elbow-out"  # or "elbow-in"
//!
//! [arm_limits]        # rad/s, rad/s^2 (rrss_core::ArmLimits)
//! qd_max = 15.0
//! qdd_max = 150.0
//!
//! [drive]             # per axis 1..4: sign (+1/-1) and zero offset (rad)
//! counts_per_rev = 1048576
//! gear_ratio = 10.0
//! sign = [1, 1, 1, 1]
//! zero_offset = [0.0, 0.0, 0.0, 0.0]
//! ```
//!
//! Every table and every key is optional; a missing one takes the
//! default of the core's `Default` impls (and, for the drive, a 20-bit
//! encoder behind a 10:1 gear, signs +1, offsets 0). Unknown keys are
//! errors. Values are checked by the core ([`rrss_core::Robot::try_new`],
//! [`rrss_core::ArmLimits::validate`]) and by [`DriveTable`] itself; every
//! error names the file, the key (`table.key`) and the reason.
//!
//! ```
//! let cfg = rrss_config::Config::from_toml("[geometry]\nl2 = 0.5\n", "inline").unwrap();
//! assert_eq!(cfg.robot.geometry().l2, 0.5);
//! let err = rrss_config::Config::from_toml("[geometry]\nl2 = -1\n", "inline").unwrap_err();
//! assert!(err.to_string().contains("geometry.l2"));
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]

use nalgebra::Vector4;
use rrss_core::{ArmLimits, Branch, Geometry, Robot, RobotLimits};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// Counts per encoder revolution of the default drive: a 20-bit encoder.
pub const DEFAULT_COUNTS_PER_REV: u64 = 1 << 20;
/// Gear ratio of the default drive (motor turns per arm turn).
pub const DEFAULT_GEAR_RATIO: f64 = 10.0;

/// The `[geometry]` table: dimensions in m and rad ([`rrss_core::Geometry`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometryTable {
    /// Static-platform radius R1 (m).
    pub r1: f64,
    /// Moving-platform radius R2 (m).
    pub r2: f64,
    /// Active-arm length L1 (m).
    pub l1: f64,
    /// Parallelogram-rod length L2 (m).
    pub l2: f64,
    /// Moving-platform structure angle zeta1 (rad, obtuse).
    pub zeta1: f64,
    /// Moving-platform offset angle zeta2 (rad).
    pub zeta2: f64,
    /// Static-platform offset angle zeta3 (rad).
    pub zeta3: f64,
}

impl Default for GeometryTable {
    fn default() -> Self {
        Self::from(&Geometry::<f64>::default())
    }
}

impl From<&Geometry<f64>> for GeometryTable {
    fn from(g: &Geometry<f64>) -> Self {
        GeometryTable {
            r1: g.r1,
            r2: g.r2,
            l1: g.l1,
            l2: g.l2,
            zeta1: g.zeta1,
            zeta2: g.zeta2,
            zeta3: g.zeta3,
        }
    }
}

impl GeometryTable {
    /// The core's geometry (not yet validated).
    pub fn to_core(&self) -> Geometry<f64> {
        Geometry {
            r1: self.r1,
            r2: self.r2,
            l1: self.l1,
            l2: self.l2,
            zeta1: self.zeta1,
            zeta2: self.zeta2,
            zeta3: self.zeta3,
        }
    }
}

/// The assembly branch as written in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchName {
    /// `"elbow-out"`.
    ElbowOut,
    /// `"elbow-in"`.
    ElbowIn,
}

impl From<Branch> for BranchName {
    fn from(b: Branch) -> Self {
        match b {
            Branch::ElbowOut => BranchName::ElbowOut,
            Branch::ElbowIn => BranchName::ElbowIn,
        }
    }
}

impl From<BranchName> for Branch {
    fn from(b: BranchName) -> Self {
        match b {
            BranchName::ElbowOut => Branch::ElbowOut,
            BranchName::ElbowIn => Branch::ElbowIn,
        }
    }
}

/// The `[limits]` table: joint limits, singularity margins, work plane
/// and branch ([`rrss_core::RobotLimits`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsTable {
    /// Lowest arm angle (rad; 0 horizontal, positive down).
    pub alpha_min: f64,
    /// Highest arm angle (rad).
    pub alpha_max: f64,
    /// Least transmission index, in [0, 1).
    pub min_transmission: f64,
    /// Least normalized parallel-singularity measure, in [0, 1).
    pub min_parallel: f64,
    /// Height of the work plane (m, < 0).
    pub work_plane_z: f64,
    /// Assembly branch, `"elbow-out"` or `"elbow-in"`.
    pub branch: BranchName,
}

impl Default for LimitsTable {
    fn default() -> Self {
        Self::from(&RobotLimits::<f64>::default())
    }
}

impl From<&RobotLimits<f64>> for LimitsTable {
    fn from(l: &RobotLimits<f64>) -> Self {
        LimitsTable {
            alpha_min: l.alpha_min,
            alpha_max: l.alpha_max,
            min_transmission: l.min_transmission,
            min_parallel: l.min_parallel,
            work_plane_z: l.work_plane_z,
            branch: l.branch.into(),
        }
    }
}

impl LimitsTable {
    /// The core's limits (not yet validated).
    pub fn to_core(&self) -> RobotLimits<f64> {
        RobotLimits {
            branch: self.branch.into(),
            alpha_min: self.alpha_min,
            alpha_max: self.alpha_max,
            min_transmission: self.min_transmission,
            min_parallel: self.min_parallel,
            work_plane_z: self.work_plane_z,
        }
    }
}

/// The `[arm_limits]` table: the arm limits of the constrained k_mix
/// rule ([`rrss_core::ArmLimits`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmLimitsTable {
    /// Largest |arm angular velocity| (rad/s).
    pub qd_max: f64,
    /// Largest |arm angular acceleration| (rad/s^2).
    pub qdd_max: f64,
}

impl Default for ArmLimitsTable {
    fn default() -> Self {
        let a = ArmLimits::<f64>::default();
        ArmLimitsTable {
            qd_max: a.qd_max,
            qdd_max: a.qdd_max,
        }
    }
}

impl ArmLimitsTable {
    /// The core's arm limits (not yet validated).
    pub fn to_core(&self) -> ArmLimits<f64> {
        ArmLimits {
            qd_max: self.qd_max,
            qdd_max: self.qdd_max,
        }
    }
}

/// The `[drive]` table: how arm angles become drive counts.
///
/// `counts_i = sign_i * (alpha_i - zero_offset_i) * gear_ratio * counts_per_rev / (2 pi)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriveTable {
    /// Encoder counts per motor revolution (> 0).
    pub counts_per_rev: u64,
    /// Motor revolutions per arm revolution (> 0).
    pub gear_ratio: f64,
    /// Counting direction of axes 1..4: +1 or -1.
    pub sign: [i64; 4],
    /// Arm angle of axes 1..4 at count 0 (rad).
    pub zero_offset: [f64; 4],
}

impl Default for DriveTable {
    fn default() -> Self {
        DriveTable {
            counts_per_rev: DEFAULT_COUNTS_PER_REV,
            gear_ratio: DEFAULT_GEAR_RATIO,
            sign: [1; 4],
            zero_offset: [0.0; 4],
        }
    }
}

impl DriveTable {
    /// Checks the table and returns the drive.
    pub fn to_drive(&self) -> Result<Drive, (String, String)> {
        let bad = |key: &str, why: String| Err((format!("drive.{key}"), why));
        if self.counts_per_rev == 0 {
            return bad(
                "counts_per_rev",
                "counts_per_rev must be greater than zero".into(),
            );
        }
        if !self.gear_ratio.is_finite() {
            return bad(
                "gear_ratio",
                "gear_ratio must be finite (got NaN or infinity)".into(),
            );
        }
        if self.gear_ratio <= 0.0 {
            return bad("gear_ratio", "gear_ratio must be greater than zero".into());
        }
        let mut sign = [1.0; 4];
        for (i, &s) in self.sign.iter().enumerate() {
            if s != 1 && s != -1 {
                return bad(
                    "sign",
                    format!("sign of axis {} must be 1 or -1 (got {s})", i + 1),
                );
            }
            sign[i] = s as f64;
        }
        for (i, o) in self.zero_offset.iter().enumerate() {
            if !o.is_finite() {
                return bad(
                    "zero_offset",
                    format!(
                        "zero_offset of axis {} must be finite (got NaN or infinity)",
                        i + 1
                    ),
                );
            }
        }
        Ok(Drive {
            counts_per_rev: self.counts_per_rev,
            gear_ratio: self.gear_ratio,
            sign,
            zero_offset: self.zero_offset,
        })
    }
}

/// A checked drive table: converts arm angles (rad) into drive counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// Encoder counts per motor revolution.
    pub counts_per_rev: u64,
    /// Motor revolutions per arm revolution.
    pub gear_ratio: f64,
    /// Counting direction of each axis, +1.0 or -1.0.
    pub sign: [f64; 4],
    /// Arm angle at count 0 of each axis (rad).
    pub zero_offset: [f64; 4],
}

impl Default for Drive {
    fn default() -> Self {
        // The default table is valid.
        DriveTable::default().to_drive().unwrap_or(Drive {
            counts_per_rev: DEFAULT_COUNTS_PER_REV,
            gear_ratio: DEFAULT_GEAR_RATIO,
            sign: [1.0; 4],
            zero_offset: [0.0; 4],
        })
    }
}

impl Drive {
    /// Counts per radian of arm motion of `axis` (0..4), sign included.
    #[inline]
    pub fn counts_per_rad(&self, axis: usize) -> f64 {
        self.sign[axis] * self.gear_ratio * self.counts_per_rev as f64 / core::f64::consts::TAU
    }

    /// Drive position of `axis` (0..4) at arm angle `alpha` (rad), in
    /// counts, not rounded:
    /// `sign * (alpha - zero_offset) * gear_ratio * counts_per_rev / (2 pi)`.
    #[inline]
    pub fn counts(&self, axis: usize, alpha: f64) -> f64 {
        self.sign[axis]
            * (alpha - self.zero_offset[axis])
            * self.gear_ratio
            * self.counts_per_rev as f64
            / core::f64::consts::TAU
    }

    /// Drive position of `axis` rounded to the nearest whole count.
    #[inline]
    pub fn counts_rounded(&self, axis: usize, alpha: f64) -> i64 {
        self.counts(axis, alpha).round() as i64
    }

    /// A rate of `axis` (rad/s or rad/s^2) in counts/s or counts/s^2
    /// (sign and gear applied, no offset).
    #[inline]
    pub fn rate(&self, axis: usize, rate: f64) -> f64 {
        self.counts_per_rad(axis) * rate
    }

    /// Arm angle (rad) of `axis` at drive position `counts`.
    #[inline]
    pub fn angle(&self, axis: usize, counts: f64) -> f64 {
        counts / self.counts_per_rad(axis) + self.zero_offset[axis]
    }

    /// Drive positions of all four axes, rounded to whole counts.
    pub fn positions(&self, alpha: &Vector4<f64>) -> [i64; 4] {
        core::array::from_fn(|i| self.counts_rounded(i, alpha[i]))
    }
}

/// A robot file as written, every key present (missing ones filled with
/// the defaults), not yet checked for physical sense.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotFile {
    /// `[geometry]`.
    pub geometry: GeometryTable,
    /// `[limits]`.
    pub limits: LimitsTable,
    /// `[arm_limits]`.
    pub arm_limits: ArmLimitsTable,
    /// `[drive]`.
    pub drive: DriveTable,
}

/// What went wrong with a robot file.
#[derive(Debug)]
pub enum ConfigError {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The text is not valid TOML, has an unknown key or a value of the
    /// wrong type.
    Parse {
        /// File name or other origin of the text.
        origin: String,
        /// 1-based line and column of the offending text, when known.
        location: Option<(usize, usize)>,
        /// `table.key` (or `[table]`) of the offending text, when known.
        key: Option<String>,
        /// The parser's reason.
        message: String,
    },
    /// A value is not physical (checked by the core or the drive table).
    Invalid {
        /// File name or other origin of the text.
        origin: String,
        /// `table.key` of the offending value.
        key: String,
        /// The reason (the core's error message).
        message: String,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Read { path, source } => {
                write!(f, "cannot read robot file {}: {source}", path.display())
            }
            ConfigError::Parse {
                origin,
                location,
                key,
                message,
            } => {
                write!(f, "{origin}")?;
                if let Some((line, col)) = location {
                    write!(f, ":{line}:{col}")?;
                }
                if let Some(key) = key {
                    write!(f, ": key `{key}`")?;
                }
                write!(f, ": {message}")
            }
            ConfigError::Invalid {
                origin,
                key,
                message,
            } => write!(f, "{origin}: key `{key}`: {message}"),
        }
    }
}

impl std::error::Error for ConfigError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ConfigError::Read { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl ConfigError {
    /// The `table.key` the error is about, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            ConfigError::Read { .. } => None,
            ConfigError::Parse { key, .. } => key.as_deref(),
            ConfigError::Invalid { key, .. } => Some(key),
        }
    }
}

const GEOMETRY_KEYS: [&str; 7] = ["r1", "r2", "l1", "l2", "zeta1", "zeta2", "zeta3"];
const LIMITS_KEYS: [&str; 6] = [
    "alpha_min",
    "alpha_max",
    "min_transmission",
    "min_parallel",
    "work_plane_z",
    "branch",
];
const ARM_KEYS: [&str; 2] = ["qd_max", "qdd_max"];

/// The `table.key` of a parameter named by a core error.
fn key_of_param(param: &str) -> String {
    let table = if GEOMETRY_KEYS.contains(&param) {
        "geometry"
    } else if LIMITS_KEYS.contains(&param) {
        "limits"
    } else if ARM_KEYS.contains(&param) {
        "arm_limits"
    } else {
        return param.to_string();
    };
    format!("{table}.{param}")
}

/// The `table.key` a core error is about.
fn key_of_core_error(e: &rrss_core::Error) -> String {
    use rrss_core::Error as E;
    match e {
        E::NonFinite(p) | E::NotPositive(p) | E::Negative(p) | E::OutOfRange(p, _) => {
            key_of_param(p)
        }
        // "l2 must be longer than l1": the first word is the key.
        E::Geometry(why) => match why.split_whitespace().next() {
            Some(w) if GEOMETRY_KEYS.contains(&w) => key_of_param(w),
            _ => "geometry".to_string(),
        },
        _ => "robot".to_string(),
    }
}

/// Line and column (1-based) of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// The `table.key` at byte `offset` of a TOML text: the last table
/// header before it and the key of its line.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line = text[line_start..line_end].trim();
    let mut table = None;
    for l in text[..line_start].lines() {
        let l = l.trim();
        if l.starts_with('[') {
            if let Some(end) = l.find(']') {
                table = Some(l[1..end].trim_matches(['[', ']', ' ']).to_string());
            }
        }
    }
    if line.starts_with('[') {
        let name = line
            .trim_start_matches('[')
            .split(']')
            .next()
            .unwrap_or("")
            .trim();
        return Some(format!("[{name}]"));
    }
    let key = line
        .split('=')
        .next()
        .map(str::trim)
        .filter(|k| !k.is_empty() && !k.starts_with('#'))?;
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

impl RobotFile {
    /// Parses the text of a robot file; `origin` (a file name) prefixes errors.
    ///
    /// This checks syntax, keys and types only; [`RobotFile::build`]
    /// checks the values.
    pub fn parse(text: &str, origin: &str) -> Result<RobotFile, ConfigError> {
        toml::from_str(text).map_err(|e| {
            let span = e.span();
            ConfigError::Parse {
                origin: origin.to_string(),
                location: span.as_ref().map(|s| line_col(text, s.start)),
                key: span.and_then(|s| key_at(text, s.start)),
                message: e.message().trim().to_string(),
            }
        })
    }

    /// Checks every value and builds the robot, its arm limits and drive.
    pub fn build(&self, origin: &str) -> Result<Config, ConfigError> {
        let invalid = |key: String, message: String| ConfigError::Invalid {
            origin: origin.to_string(),
            key,
            message,
        };
        let robot = Robot::try_new(self.geometry.to_core(), self.limits.to_core())
            .map_err(|e| invalid(key_of_core_error(&e), e.to_string()))?;
        let arm_limits = self.arm_limits.to_core();
        arm_limits
            .validate()
            .map_err(|e| invalid(key_of_core_error(&e), e.to_string()))?;
        let drive = self.drive.to_drive().map_err(|(k, m)| invalid(k, m))?;
        Ok(Config {
            file: *self,
            robot,
            arm_limits,
            drive,
        })
    }

    /// The file as TOML text, every key written, with unit comments.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).unwrap_or_default();
        let mut out = String::from(
            "# rrss robot file. Units: m, rad, s. Every table and key is optional;\n\
             # missing ones take these defaults, unknown keys are errors.\n",
        );
        for line in body.lines() {
            let comment = match line {
                "[geometry]" => Some("# Dimensions in the paper's symbols: R1, R2, L1, L2 (m), zeta1..3 (rad)."),
                "[limits]" => Some(
                    "# Arm angle range (rad, 0 horizontal, positive down), singularity margins in [0, 1),\n\
                     # work plane height (m) and assembly branch (\"elbow-out\" or \"elbow-in\").",
                ),
                "[arm_limits]" => {
                    Some("# Arm angular velocity (rad/s) and acceleration (rad/s^2) limits of the constrained k_mix rule.")
                }
                "[drive]" => Some(
                    "# counts = sign * (alpha - zero_offset) * gear_ratio * counts_per_rev / (2 pi), per axis 1..4.",
                ),
                _ => None,
            };
            if let Some(c) = comment {
                out.push('\n');
                out.push_str(c);
                out.push('\n');
            }
            if !line.is_empty() {
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    }
}

/// A checked robot file: the robot, the arm limits and the drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The file it was built from, every key filled.
    pub file: RobotFile,
    /// The validated robot.
    pub robot: Robot<f64>,
    /// Default arm limits of the constrained k_mix rule.
    pub arm_limits: ArmLimits<f64>,
    /// The drive table.
    pub drive: Drive,
}

impl Default for Config {
    /// The built-in default robot.
    fn default() -> Self {
        Config {
            file: RobotFile::default(),
            robot: Robot::default(),
            arm_limits: ArmLimits::default(),
            drive: Drive::default(),
        }
    }
}

impl Config {
    /// Parses and checks the text of a robot file; `origin` prefixes errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Config, ConfigError> {
        RobotFile::parse(text, origin)?.build(origin)
    }

    /// Reads, parses and checks a robot file.
    pub fn load(path: &Path) -> Result<Config, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }
}

/// The default robot file as TOML text (what `rrss robot` prints).
pub fn default_toml() -> String {
    RobotFile::default().to_toml()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> ConfigError {
        Config::from_toml(text, "robot.toml").unwrap_err()
    }

    #[test]
    fn empty_file_is_the_default_robot() {
        let c = Config::from_toml("", "robot.toml").unwrap();
        assert_eq!(c, Config::default());
        assert_eq!(c.robot, Robot::<f64>::default());
        assert_eq!(c.drive.counts_per_rev, 1 << 20);
        assert_eq!(c.drive.gear_ratio, 10.0);
    }

    #[test]
    fn default_toml_round_trips_exactly() {
        let text = default_toml();
        for table in ["[geometry]", "[limits]", "[arm_limits]", "[drive]"] {
            assert!(text.contains(table), "{text}");
        }
        assert!(text.contains("branch = \"elbow-out\""), "{text}");
        assert!(text.contains("sign = [1, 1, 1, 1]"), "{text}");
        let c = Config::from_toml(&text, "default").unwrap();
        assert_eq!(c, Config::default());
        assert_eq!(
            RobotFile::parse(&c.file.to_toml(), "again").unwrap(),
            c.file
        );
    }

    #[test]
    fn partial_tables_keep_defaults() {
        let c = Config::from_toml(
            "[geometry]\nl2 = 0.5\n[limits]\nbranch = \"elbow-in\"\n[drive]\nsign = [1, -1, 1, -1]\ngear_ratio = 5\n",
            "x",
        )
        .unwrap();
        let g = c.robot.geometry();
        assert_eq!(g.l2, 0.5);
        assert_eq!(g.r1, Geometry::<f64>::default().r1);
        assert_eq!(c.robot.limits().branch, Branch::ElbowIn);
        assert_eq!(c.drive.sign, [1.0, -1.0, 1.0, -1.0]);
        assert_eq!(c.drive.gear_ratio, 5.0);
        assert_eq!(c.drive.zero_offset, [0.0; 4]);
    }

    #[test]
    fn unknown_keys_and_tables_are_named() {
        let e = err("[geometry]\nr1 = 0.15\nfoo = 2\n");
        assert_eq!(e.key(), Some("geometry.foo"));
        let s = e.to_string();
        assert!(
            s.contains("robot.toml:3:1") && s.contains("unknown field `foo`"),
            "{s}"
        );
        let e = err("[geometery]\nr1 = 0.15\n");
        assert_eq!(e.key(), Some("[geometery]"), "{e}");
        let e = err("[drive]\nsigns = [1, 1, 1, 1]\n");
        assert_eq!(e.key(), Some("drive.signs"), "{e}");
    }

    #[test]
    fn wrong_types_are_named() {
        let e = err("[geometry]\nr1 = \"big\"\n");
        assert_eq!(e.key(), Some("geometry.r1"), "{e}");
        let e = err("[limits]\nbranch = \"sideways\"\n");
        assert_eq!(e.key(), Some("limits.branch"), "{e}");
        assert!(e.to_string().contains("elbow-out"), "{e}");
        let e = err("[drive]\nsign = [1, 1]\n");
        assert_eq!(e.key(), Some("drive.sign"), "{e}");
        let e = err("[drive]\ncounts_per_rev = -5\n");
        assert_eq!(e.key(), Some("drive.counts_per_rev"), "{e}");
        let e = err("[geometry\n");
        assert!(matches!(e, ConfigError::Parse { .. }), "{e}");
    }

    #[test]
    fn non_physical_values_name_the_key() {
        let cases = [
            (
                "[geometry]\nr1 = -0.1\n",
                "geometry.r1",
                "greater than zero",
            ),
            ("[geometry]\nl2 = nan\n", "geometry.l2", "finite"),
            ("[geometry]\nl2 = 0.1\n", "geometry.l2", "longer than l1"),
            ("[geometry]\nzeta1 = 1.0\n", "geometry.zeta1", "obtuse"),
            (
                "[limits]\nalpha_max = -2.0\n",
                "limits.alpha_max",
                "greater than alpha_min",
            ),
            (
                "[limits]\nmin_transmission = 1.5\n",
                "limits.min_transmission",
                "[0, 1)",
            ),
            (
                "[limits]\nwork_plane_z = 0.2\n",
                "limits.work_plane_z",
                "below",
            ),
            (
                "[arm_limits]\nqd_max = 0\n",
                "arm_limits.qd_max",
                "greater than zero",
            ),
            (
                "[arm_limits]\nqdd_max = inf\n",
                "arm_limits.qdd_max",
                "finite",
            ),
            (
                "[drive]\ncounts_per_rev = 0\n",
                "drive.counts_per_rev",
                "greater than zero",
            ),
            (
                "[drive]\ngear_ratio = -3\n",
                "drive.gear_ratio",
                "greater than zero",
            ),
            ("[drive]\nsign = [1, 0, 1, 1]\n", "drive.sign", "axis 2"),
            (
                "[drive]\nzero_offset = [0, 0, nan, 0]\n",
                "drive.zero_offset",
                "axis 3",
            ),
        ];
        for (text, key, why) in cases {
            let e = err(text);
            assert_eq!(e.key(), Some(key), "{text}: {e}");
            let s = e.to_string();
            assert!(s.starts_with("robot.toml: key `"), "{s}");
            assert!(s.contains(why), "{text}: {s}");
        }
    }

    #[test]
    fn unreadable_file_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("missing.toml");
        let e = Config::load(&p).unwrap_err();
        assert!(matches!(e, ConfigError::Read { .. }));
        assert!(e.to_string().contains("missing.toml"), "{e}");
        let ok = dir.path().join("robot.toml");
        std::fs::write(&ok, default_toml()).unwrap();
        assert_eq!(Config::load(&ok).unwrap(), Config::default());
    }

    #[test]
    fn drive_counts_follow_the_formula() {
        let d = DriveTable {
            counts_per_rev: 4096,
            gear_ratio: 7.5,
            sign: [1, -1, 1, -1],
            zero_offset: [0.1, -0.2, 0.0, 0.3],
        }
        .to_drive()
        .unwrap();
        let tau = core::f64::consts::TAU;
        for axis in 0..4 {
            for alpha in [-1.0, -0.1, 0.0, 0.25, 1.3] {
                let want = d.sign[axis] * (alpha - d.zero_offset[axis]) * 7.5 * 4096.0 / tau;
                assert_eq!(d.counts(axis, alpha), want);
                assert_eq!(d.counts_rounded(axis, alpha), want.round() as i64);
                assert!((d.angle(axis, d.counts(axis, alpha)) - alpha).abs() < 1e-12);
                assert!((d.rate(axis, 2.0) - 2.0 * d.sign[axis] * 7.5 * 4096.0 / tau).abs() < 1e-9);
            }
        }
        // Default: 2^20 counts/rev, 10:1, so a quarter turn of the arm is 2.5 * 2^20 counts.
        let d = Drive::default();
        assert_eq!(d.counts_rounded(0, core::f64::consts::FRAC_PI_2), 2_621_440);
        let q = Vector4::new(0.0, core::f64::consts::PI, -core::f64::consts::PI, 0.5);
        assert_eq!(d.positions(&q), [0, 5_242_880, -5_242_880, 834_430]);
    }
}
