//! Planning: `plan_fixed`, `plan_constrained` and `plan_belt_pick`, their
//! mean instructions and their stack.

use core::fmt::{self, Write};
use core::hint::black_box;

use crate::harness::stack::{stack_use, PAINT_PLAN};
use crate::harness::{Meter, Out};
use crate::kernels::{Error, GatePlan, Real, Robot};
use crate::plan::{plan_belt_pick, plan_constrained, plan_fixed, ReportError};

/// Repetitions timed: planning is long enough that a few give the mean.
const FIXED_REPS: u64 = 10;
const CONSTRAINED_REPS: u64 = 2;

type Planner<T> = fn(&Robot<T>) -> Result<GatePlan<T>, Error>;

/// Times the planners and returns their plans: `[fixed, constrained,
/// belt pick approach]`.
pub fn time<T: Real>(
    m: Meter<'_>,
    out: &mut Out,
    tag: &str,
    robot: &Robot<T>,
) -> Result<[GatePlan<T>; 3], ReportError> {
    let fixed = mean(m, out, tag, robot, ("plan_fixed", plan_fixed), FIXED_REPS)?;
    let constrained = mean(
        m,
        out,
        tag,
        robot,
        ("plan_constrained", plan_constrained),
        CONSTRAINED_REPS,
    )?;
    let belt = mean(
        m,
        out,
        tag,
        robot,
        ("plan_belt_pick", plan_belt_pick),
        CONSTRAINED_REPS,
    )?;
    Ok([fixed, constrained, belt])
}

/// Plans `reps` times in a row, prints the mean and returns the plan.
fn mean<T: Real>(
    m: Meter<'_>,
    out: &mut Out,
    tag: &str,
    robot: &Robot<T>,
    (name, planner): (&str, Planner<T>),
    reps: u64,
) -> Result<GatePlan<T>, ReportError> {
    let (ticks, plan) = m.ticks(|| {
        let mut p = planner(black_box(robot));
        for _ in 1..reps {
            p = planner(black_box(robot));
        }
        p
    });
    let plan = plan?;
    m.count(out, tag, &name, ticks, reps)?;
    Ok(plan)
}

/// Prints the stack each planner needs.
pub fn stack<T: Real>(out: &mut Out, tag: &str, robot: &Robot<T>) -> fmt::Result {
    let plan_stack = [
        stack_use(PAINT_PLAN, || {
            black_box(plan_fixed::<T>(black_box(robot)).ok());
        }),
        stack_use(PAINT_PLAN, || {
            black_box(plan_constrained::<T>(black_box(robot)).ok());
        }),
        stack_use(PAINT_PLAN, || {
            black_box(plan_belt_pick::<T>(black_box(robot)).ok());
        }),
    ];
    writeln!(
        out,
        "stack {} plan plan_fixed={} plan_constrained={} plan_belt_pick={} (bytes)",
        tag, plan_stack[0], plan_stack[1], plan_stack[2]
    )
}
