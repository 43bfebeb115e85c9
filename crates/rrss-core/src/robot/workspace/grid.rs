//! The grids the maps are drawn on: a plane through the workspace
//! (horizontal at a height, or a vertical section), two evenly spaced
//! axes in it, and the platform angle.

use crate::real::{c, finite, Real};
use crate::Error;
use nalgebra::Vector4;

/// `n` evenly spaced values from `min` to `max` (both included; `n = 1`
/// is `min` alone), in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis<T> {
    /// First value (m).
    pub min: T,
    /// Last value (m).
    pub max: T,
    /// Number of values (>= 1).
    pub n: usize,
}

impl<T: Real> Axis<T> {
    /// The axis from `min` to `max` with at most `step` between values
    /// (m; the fewest values that keep the spacing at or below `step`).
    pub fn with_step(min: T, max: T, step: T, name: &'static str) -> Result<Self, Error> {
        let (min, max) = (finite(min, name)?, finite(max, name)?);
        if !(step > T::zero() && step.is_finite()) {
            return Err(Error::not_positive("step"));
        }
        if !(max >= min) {
            return Err(Error::out_of_range(name, "range must have min <= max"));
        }
        // A range that is a whole number of steps to rounding (0.2 / 0.01
        // = 20.000000000000004) takes that number.
        let ratio = (max - min) / step;
        let intervals = (ratio - ratio * T::default_epsilon() * c(8.0)).ceil();
        if !(intervals < c(crate::robot::workspace::MAX_CELLS as f64)) {
            return Err(Error::out_of_range(
                "step",
                "too small for the range: more than 2^24 values on one axis",
            ));
        }
        Ok(Axis {
            min,
            max,
            n: intervals.truncate_to_i32() as usize + 1,
        })
    }

    /// Value `i` (0-based; m).
    pub fn value(&self, i: usize) -> T {
        if self.n <= 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * c::<T>(i as f64) / c::<T>((self.n - 1) as f64)
        }
    }

    /// Spacing of the values (m; 0 for one value).
    pub fn step(&self) -> T {
        if self.n <= 1 {
            T::zero()
        } else {
            (self.max - self.min) / c::<T>((self.n - 1) as f64)
        }
    }

    /// Checks the axis, naming it `name`.
    pub fn validate(&self, name: &'static str) -> Result<(), Error> {
        let (min, max) = (finite(self.min, name)?, finite(self.max, name)?);
        if self.n == 0 {
            return Err(Error::out_of_range(name, "must have at least one value"));
        }
        if self.n > super::MAX_CELLS {
            return Err(Error::out_of_range(
                name,
                "has more than 2^24 values on one axis",
            ));
        }
        if !(max >= min) {
            return Err(Error::out_of_range(name, "range must have min <= max"));
        }
        if self.n > 1 && !(max > min) {
            return Err(Error::out_of_range(
                name,
                "range must have min < max for more than one value",
            ));
        }
        Ok(())
    }
}

/// The plane a map is drawn in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Plane<T> {
    /// Horizontal at height `z` (m): the map's axes are x and y.
    Xy {
        /// Height (m, negative below the static platform).
        z: T,
    },
    /// Vertical section at `y` (m): the map's axes are x and z.
    Xz {
        /// The section's y (m).
        y: T,
    },
}

impl<T: Real> Plane<T> {
    /// The names of the plane's two axes and of its fixed coordinate:
    /// `("x", "y", "z")` or `("x", "z", "y")`.
    pub const fn names(&self) -> (&'static str, &'static str, &'static str) {
        match self {
            Plane::Xy { .. } => ("x", "y", "z"),
            Plane::Xz { .. } => ("x", "z", "y"),
        }
    }
}

/// A map's cells: the poses `(u_i, v_j)` of a plane, at platform angle
/// `theta`, in row-major order (`k = j * u.n + i`: `u` varies fastest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid<T> {
    /// The plane.
    pub plane: Plane<T>,
    /// The first axis: x.
    pub u: Axis<T>,
    /// The second axis: y ([`Plane::Xy`]) or z ([`Plane::Xz`]).
    pub v: Axis<T>,
    /// Platform angle of every cell (rad); for the rotation maps, the
    /// reference angle every range contains.
    pub theta: T,
}

impl<T: Real> Grid<T> {
    /// Checks the grid: finite values, axes of at least one value and at
    /// most [`super::MAX_CELLS`] cells in all.
    pub fn validate(&self) -> Result<(), Error> {
        let (u, v, fixed) = self.plane.names();
        match self.plane {
            Plane::Xy { z } => finite(z, fixed)?,
            Plane::Xz { y } => finite(y, fixed)?,
        };
        finite(self.theta, "theta")?;
        self.u.validate(u)?;
        self.v.validate(v)?;
        if self.u.n.saturating_mul(self.v.n) > super::MAX_CELLS {
            return Err(Error::out_of_range(
                v,
                "makes the grid larger than 2^24 cells",
            ));
        }
        Ok(())
    }

    /// Number of cells, `u.n * v.n`.
    pub fn len(&self) -> usize {
        self.u.n.saturating_mul(self.v.n)
    }

    /// Whether the grid has no cells (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The pose `(x, y, z, theta)` of cell `k` (m, rad).
    pub fn pose(&self, k: usize) -> Vector4<T> {
        let n = self.u.n.max(1);
        let (u, v) = (self.u.value(k % n), self.v.value(k / n));
        match self.plane {
            Plane::Xy { z } => Vector4::new(u, v, z, self.theta),
            Plane::Xz { y } => Vector4::new(u, y, v, self.theta),
        }
    }

    /// The cell of indices `(i, j)` on the axes `u` and `v`.
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.u.n + i
    }
}
