//! The reachable region and the conditioning over a grid: one
//! [`Cell`] per pose, classified by [`Robot::reach`] (the planner's
//! checks) and measured by [`Robot::conditioning`].

use super::grid::Grid;
use crate::real::Real;
use crate::robot::{Reach, Robot};
use crate::Error;

/// One cell of a map: whether its pose is reachable (or the first check
/// it fails) and how well conditioned it is there.
///
/// The three measures are those of [`Robot::conditioning`] (no margin
/// applied), NaN where it cannot be computed: where a chain does not
/// close, is serially singular or is outside its joint limits (and the
/// condition number also where `J` is exactly singular). Where the
/// status is [`Reach::ParallelSingularity`] they show how far below the
/// margin the pose is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell<T> {
    /// The pose's status.
    pub reach: Reach,
    /// The smallest transmission index of the four chains (0 serially
    /// singular, 1 best).
    pub transmission: T,
    /// Normalized `|det J_x|` (0 parallel-singular, 1 best).
    pub parallel: T,
    /// 2-norm condition number of `J` (rotation column divided by r2; 1
    /// best).
    pub condition: T,
}

impl<T: Real> Default for Cell<T> {
    /// Reachable with NaN measures (a buffer's initial value).
    fn default() -> Self {
        Cell {
            reach: Reach::Ok,
            transmission: crate::real::nan::<T>(),
            parallel: crate::real::nan::<T>(),
            condition: crate::real::nan::<T>(),
        }
    }
}

/// The status and the measures of pose `x`.
pub fn cell<T: Real>(robot: &Robot<T>, x: &nalgebra::Vector4<T>) -> Result<Cell<T>, Error> {
    let reach = robot.reach(x)?;
    let nan = crate::real::nan::<T>();
    let (transmission, parallel, condition) = match robot.conditioning(x) {
        Ok(k) => (k.transmission.min(), k.parallel, k.condition),
        // Where `J` is exactly singular (its condition number infinite).
        Err(Error::ParallelSingularity) => (nan, T::zero(), nan),
        Err(_) => (nan, nan, nan),
    };
    Ok(Cell {
        reach,
        transmission,
        parallel,
        condition,
    })
}

/// The map of `grid`: `out[k]` is the [`Cell`] of `grid.pose(k)`.
///
/// Fails on an invalid grid (naming its axis: `x`, `y`, `z`, `theta`),
/// or with [`Error::BufferTooSmall`] when `out` is shorter than
/// [`Grid::len`]. Cost: one [`Robot::reach`] and one
/// [`Robot::conditioning`] per cell (about 1 us).
///
/// ```
/// use rrss_core::robot::workspace::{map, Axis, Cell, Grid, Plane};
/// use rrss_core::Robot;
/// let robot = Robot::<f64>::default();
/// let axis = Axis { min: -0.3, max: 0.3, n: 7 };
/// let grid = Grid { plane: Plane::Xy { z: -0.45 }, u: axis, v: axis, theta: 0.0 };
/// let mut cells = vec![Cell::default(); grid.len()];
/// map(&robot, &grid, &mut cells).unwrap();
/// assert!(cells[grid.index(3, 3)].reach.is_ok()); // the centre
/// ```
pub fn map<T: Real>(robot: &Robot<T>, grid: &Grid<T>, out: &mut [Cell<T>]) -> Result<(), Error> {
    grid.validate()?;
    let n = grid.len();
    if out.len() < n {
        return Err(Error::BufferTooSmall { needed: n });
    }
    for (k, c) in out[..n].iter_mut().enumerate() {
        *c = cell(robot, &grid.pose(k))?;
    }
    Ok(())
}

/// The statuses alone of `grid`: `out[k]` is [`Robot::reach`] of
/// `grid.pose(k)` (cheaper than [`map`]: no condition number).
///
/// Fails like [`map`].
pub fn reach_map<T: Real>(
    robot: &Robot<T>,
    grid: &Grid<T>,
    out: &mut [Reach],
) -> Result<(), Error> {
    grid.validate()?;
    let n = grid.len();
    if out.len() < n {
        return Err(Error::BufferTooSmall { needed: n });
    }
    for (k, r) in out[..n].iter_mut().enumerate() {
        *r = robot.reach(&grid.pose(k))?;
    }
    Ok(())
}
