use crate::args::PlotArgs;
use crate::setup::Ctx;
pub fn run(_ctx: &Ctx, _a: &PlotArgs) -> anyhow::Result<()> { todo!() }
