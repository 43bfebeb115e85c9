//! Point-to-point motion laws in closed form (paper section 3): the
//! shapes ([`law`]), the pieces they are built from ([`segment`]) and a
//! law planned over a distance ([`profile`]).
//!
//! This side knows nothing of the robot: a motion law moves one
//! coordinate (m or rad) from rest to rest.

pub mod law;
pub mod profile;
pub mod segment;

pub use law::Law;
pub use profile::{max_duration, Coefficients, Peaks, Profile, Span, WorkingRange};
pub use segment::{MotionState, Segment};
