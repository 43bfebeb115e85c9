use crate::args::MovesArgs;
use crate::setup::Ctx;
pub fn run(_ctx: &Ctx, _a: &MovesArgs) -> anyhow::Result<()> { todo!() }
