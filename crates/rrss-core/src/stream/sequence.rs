//! Sequences of gate moves with dwells: a work cycle of many picks and
//! places, one continuous trajectory, over a slice the caller owns.

use super::trajectory::{poses_one_by_one, states_one_by_one};
use super::Trajectory;
use crate::lanes::{PoseBlock, BLOCK};
use crate::motion::max_duration;
use crate::plan::{CartesianState, GatePlan};
use crate::real::{c, non_negative, Real};
use crate::Error;
use nalgebra::Vector4;

/// A dwell (s): finite, >= 0 and at most [`max_duration`], the longest
/// plan (so that a cycle's or a sequence's duration stays finite).
pub(super) fn dwell<T: Real>(dwell: T) -> Result<T, Error> {
    if non_negative(dwell, "dwell")? <= max_duration() {
        Ok(dwell)
    } else {
        Err(Error::out_of_range(
            "dwell",
            "is longer than the longest plan (max_duration: 1e4 s in f32, 1e9 s in f64)",
        ))
    }
}

/// How far (m, rad; every coordinate) a move of a [`Sequence`] may start
/// from where the previous move ends: 1e-9 in f64; in f32 16 epsilon
/// (1.9e-6), the larger.
pub fn join_tolerance<T: Real>() -> T {
    c::<T>(1e-9).max(T::default_epsilon() * c(16.0))
}

/// One move of a [`Sequence`]: a gate plan and the rest after it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move<T> {
    /// The move.
    pub plan: GatePlan<T>,
    /// Rest at the move's place pose before the next move starts (s,
    /// finite, from 0 to [`crate::motion::max_duration`]).
    pub dwell: T,
    /// Start time in the sequence (s), written by [`Sequence::new`].
    start: T,
}

impl<T: Real> Move<T> {
    /// `plan` followed by a rest of `dwell` (s; checked by
    /// [`Sequence::new`]).
    pub fn new(plan: GatePlan<T>, dwell: T) -> Self {
        Move {
            plan,
            dwell,
            start: T::zero(),
        }
    }

    /// Start time of the move in its sequence (s): the durations and
    /// dwells of the moves before it (0 before [`Sequence::new`]).
    pub fn start(&self) -> T {
        self.start
    }
}

/// Gate moves one after another, each followed by its dwell: a
/// [`Trajectory`] of `sum(duration + dwell)` (s), continuous in pose,
/// velocity and acceleration (every move starts and ends at rest, where
/// the previous one ended).
///
/// Allocation-free: it borrows the caller's moves. Before the start it
/// rests at the first move's pick pose, from the end on at the last
/// move's place pose.
#[derive(Clone, Copy, Debug)]
pub struct Sequence<'a, T> {
    moves: &'a [Move<T>],
    duration: T,
}

impl<'a, T: Real> Sequence<'a, T> {
    /// The sequence of `moves` (at least one), in order. Checks that
    /// every dwell is finite and >= 0 and that every move starts where the
    /// previous one ends, to [`join_tolerance`] in every coordinate, and
    /// writes each move's start time ([`Move::start`]).
    ///
    /// On error returns the index of the first bad move and why: its
    /// dwell ([`Error::NonFinite`], [`Error::Negative`], or
    /// [`Error::OutOfRange`] beyond [`crate::motion::max_duration`]) or its pick pose
    /// ([`Error::OutOfRange`] on `pick`); an empty slice is
    /// [`Error::OutOfRange`] on `moves` at index 0.
    pub fn new(moves: &'a mut [Move<T>]) -> Result<Self, (usize, Error)> {
        if moves.is_empty() {
            return Err((0, Error::out_of_range("moves", "a sequence needs a move")));
        }
        let tolerance = join_tolerance::<T>();
        let mut t = T::zero();
        let mut end: Option<Vector4<T>> = None;
        for (i, m) in moves.iter_mut().enumerate() {
            let dwell = dwell(m.dwell).map_err(|e| (i, e))?;
            let gate = &m.plan.legs().gate;
            if let Some(end) = end {
                // `!(d <= tol)`: NaN fails too.
                if !((gate.pick - end).amax() <= tolerance) {
                    let why = "must be where the previous move ends";
                    return Err((i, Error::out_of_range("pick", why)));
                }
            }
            end = Some(gate.place);
            m.start = t;
            t += m.plan.duration() + dwell;
        }
        Ok(Sequence { moves, duration: t })
    }

    /// The moves, with their start times.
    pub fn moves(&self) -> &'a [Move<T>] {
        self.moves
    }

    /// Index of the move running at time `t` (s): the last that starts at
    /// or before `t`, the first for earlier times (and NaN). A move's
    /// dwell belongs to it (at rest at its place pose).
    pub fn move_at(&self, t: T) -> usize {
        self.moves
            .partition_point(|m| m.start <= t)
            .saturating_sub(1)
    }

    /// The move running at `t` as a [`Piece`].
    #[inline(always)]
    fn piece(&self, t: T) -> Piece<'a, T> {
        let i = self.move_at(t);
        let moves = self.moves;
        let m = &moves[i.min(moves.len() - 1)];
        let last = i + 1 >= moves.len();
        Piece {
            start: m.start,
            plan: &m.plan,
            from: (i > 0).then_some(m.start),
            until: moves.get(i + 1).map(|n| n.start),
            end: last.then_some(self.duration),
        }
    }
}

impl<T: Real> Trajectory<T> for Sequence<'_, T> {
    /// Every move and every dwell (s).
    fn duration(&self) -> T {
        self.duration
    }

    fn state(&self, t: T) -> CartesianState<T> {
        self.piece(t).state(t)
    }

    fn pose(&self, t: T) -> Vector4<T> {
        self.piece(t).pose(t)
    }

    #[inline(always)]
    fn pose_block(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        pose_block_of(t, block, |t| self.piece(t))
    }

    #[inline(always)]
    fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        state_block_of(t, |t| self.piece(t))
    }
}

/// A gate plan in a longer trajectory (a [`Sequence`] or a
/// [`super::Cycle`]): where it starts (s), and the times it runs for,
/// `from <= t < until` (`None`: unbounded on that side).
#[derive(Clone, Copy)]
pub(super) struct Piece<'p, T> {
    pub(super) start: T,
    pub(super) plan: &'p GatePlan<T>,
    pub(super) from: Option<T>,
    pub(super) until: Option<T>,
    /// The end of the whole trajectory (s), for its last piece: from it
    /// on the plan is at its end, although `t - start` may round below
    /// the plan's duration there.
    pub(super) end: Option<T>,
}

impl<T: Real> Piece<'_, T> {
    /// Whether `t` (s) is one of the piece's times (not for NaN, unless
    /// the piece is unbounded on both sides).
    #[inline(always)]
    fn holds(&self, t: T) -> bool {
        self.from.is_none_or(|a| t >= a) & self.until.is_none_or(|b| t < b)
    }

    /// The plan's time at trajectory time `t` (s): `t - start`, and the
    /// plan's end from the trajectory's end on.
    #[inline(always)]
    fn local(&self, t: T) -> T {
        match self.end {
            Some(end) if t >= end => self.plan.duration(),
            _ => t - self.start,
        }
    }

    /// The plan's state at trajectory time `t` (s).
    #[inline(always)]
    pub(super) fn state(&self, t: T) -> CartesianState<T> {
        self.plan.state(self.local(t))
    }

    /// The plan's pose at trajectory time `t` (s).
    #[inline(always)]
    pub(super) fn pose(&self, t: T) -> Vector4<T> {
        self.plan.pose(self.local(t))
    }
}

/// [`Trajectory::pose_block`] of a trajectory whose piece at time `t` is
/// `piece(t)`: the plan's own block path when the piece of the first time
/// holds them all (a block of a fixed-period stream, mostly), else
/// pose by pose; bit for bit `piece(t).pose(t)` either way.
#[inline(always)]
pub(super) fn pose_block_of<'p, T: Real + 'p>(
    t: &[T; BLOCK],
    block: &mut PoseBlock<T>,
    piece: impl Fn(T) -> Piece<'p, T>,
) {
    let p = piece(t[0]);
    if t.iter().fold(true, |all, &t| all & p.holds(t)) {
        p.plan.pose_block(&t.map(|t| p.local(t)), block);
    } else {
        poses_one_by_one(t, block, |t| piece(t).pose(t));
    }
}

/// [`Trajectory::state_block`] of a trajectory whose piece at time `t`
/// is `piece(t)`, as [`pose_block_of`].
#[inline(always)]
pub(super) fn state_block_of<'p, T: Real + 'p>(
    t: &[T; BLOCK],
    piece: impl Fn(T) -> Piece<'p, T>,
) -> [PoseBlock<T>; 3] {
    let p = piece(t[0]);
    if t.iter().fold(true, |all, &t| all & p.holds(t)) {
        p.plan.state_block(&t.map(|t| p.local(t)))
    } else {
        states_one_by_one(t, |t| piece(t).state(t))
    }
}
