use crate::args::LawsArgs;
use crate::setup::Ctx;
pub fn run(_ctx: &Ctx, _a: &LawsArgs) -> anyhow::Result<()> { todo!() }
