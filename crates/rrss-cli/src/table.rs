//! The setpoint CSV: columns, units and the row loop.
//!
//! Floats are written in the shortest form that reads back to the same
//! f64 (ryu); positions in drive counts are whole numbers. Rows are
//! formatted into reused stack buffers: nothing is allocated per row.

use crate::args::{StateCols, Units};
use anyhow::{anyhow, Result};
use indicatif::ProgressBar;
use nalgebra::Vector4;
use rrss_config::Drive;
use rrss_core::{Positions, Setpoint, Setpoints, Trajectory};
use std::io::Write;

/// Column layout of a setpoint file.
pub struct Table {
    pub units: Units,
    pub state: StateCols,
    pub drive: Drive,
    float: ryu::Buffer,
    int: itoa::Buffer,
}

const POSE: [&str; 5] = ["t_s", "x_m", "y_m", "z_m", "theta_rad"];
const CART_FULL: [&str; 8] = [
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "omega_rad_s",
    "ax_m_s2",
    "ay_m_s2",
    "az_m_s2",
    "alpha_rad_s2",
];

impl Table {
    pub fn new(units: Units, state: StateCols, drive: Drive) -> Self {
        Table {
            units,
            state,
            drive,
            float: ryu::Buffer::new(),
            int: itoa::Buffer::new(),
        }
    }

    /// Column names, units in each.
    pub fn header(&self) -> Vec<String> {
        let u = match self.units {
            Units::Rad => "rad",
            Units::Deg => "deg",
            Units::Counts => "counts",
        };
        let mut h: Vec<String> = POSE.iter().map(|s| s.to_string()).collect();
        h.extend((1..=4).map(|i| format!("q{i}_{u}")));
        if self.state == StateCols::Full {
            h.extend(CART_FULL.iter().map(|s| s.to_string()));
            h.extend((1..=4).map(|i| format!("qd{i}_{u}_s")));
            h.extend((1..=4).map(|i| format!("qdd{i}_{u}_s2")));
        }
        h
    }

    #[inline]
    fn float<W: Write>(&mut self, w: &mut csv::Writer<W>, x: f64) -> Result<()> {
        if !x.is_finite() {
            return Err(anyhow!("non-finite value {x} in the setpoints"));
        }
        // `+ 0.0` writes -0.0 as 0.0.
        w.write_field(self.float.format_finite(x + 0.0))?;
        Ok(())
    }

    /// Arm angles (position) in the table's units.
    #[inline]
    fn angles<W: Write>(&mut self, w: &mut csv::Writer<W>, q: &Vector4<f64>) -> Result<()> {
        for i in 0..4 {
            match self.units {
                Units::Rad => self.float(w, q[i])?,
                Units::Deg => self.float(w, q[i].to_degrees())?,
                Units::Counts => {
                    let c = self.drive.counts(i, q[i]);
                    if !c.is_finite() {
                        return Err(anyhow!("non-finite drive position {c}"));
                    }
                    w.write_field(self.int.format(c.round() as i64))?;
                }
            }
        }
        Ok(())
    }

    /// Arm rates (velocity or acceleration) in the table's units.
    #[inline]
    fn rates<W: Write>(&mut self, w: &mut csv::Writer<W>, r: &Vector4<f64>) -> Result<()> {
        for i in 0..4 {
            let v = match self.units {
                Units::Rad => r[i],
                Units::Deg => r[i].to_degrees(),
                Units::Counts => self.drive.rate(i, r[i]),
            };
            self.float(w, v)?;
        }
        Ok(())
    }

    /// Writes the header row.
    pub fn write_header<W: Write>(&self, w: &mut csv::Writer<W>) -> Result<()> {
        w.write_record(self.header())?;
        Ok(())
    }

    /// Writes every setpoint of `stream`; returns the number of rows.
    pub fn write_path<P: Trajectory<f64>, W: Write>(
        &mut self,
        w: &mut csv::Writer<W>,
        stream: &Setpoints<'_, f64, P>,
        progress: &ProgressBar,
    ) -> Result<u64> {
        let n = stream.count_total();
        let at = |i: u32, e: rrss_core::Error| {
            anyhow!(
                "setpoint {i} at t = {} s: {e} (the path leaves the workspace between the checked samples)",
                stream.time(i)
            )
        };
        for i in 0..n {
            match self.state {
                StateCols::Positions => {
                    let Positions { t, pose, q } = stream.at(i).map_err(|e| at(i, e))?;
                    self.float(w, t)?;
                    for k in 0..4 {
                        self.float(w, pose[k])?;
                    }
                    self.angles(w, &q)?;
                }
                StateCols::Full => {
                    let sp: Setpoint<f64> = stream.at(i).map_err(|e| at(i, e))?;
                    self.float(w, sp.t)?;
                    for k in 0..4 {
                        self.float(w, sp.cartesian.pose[k])?;
                    }
                    self.angles(w, &sp.joints.q)?;
                    for k in 0..4 {
                        self.float(w, sp.cartesian.velocity[k])?;
                    }
                    for k in 0..4 {
                        self.float(w, sp.cartesian.acceleration[k])?;
                    }
                    self.rates(w, &sp.joints.qd)?;
                    self.rates(w, &sp.joints.qdd)?;
                }
            }
            w.write_record(None::<&[u8]>)?;
            if i % 4096 == 4095 {
                progress.inc(4096);
            }
        }
        progress.inc(u64::from(n % 4096));
        Ok(u64::from(n))
    }
}
