//! What every measurement needs, independent of rrss-core: output and the
//! rest of the semihosting link, an instruction counter, a stack gauge and
//! the marks for the instruction trace.

mod clock;
pub mod host;
mod out;
pub mod stack;
mod trace;

pub use clock::{Clock, Meter};
pub use out::Out;
pub use trace::traced;
