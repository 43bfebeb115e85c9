use crate::args::KmixArgs;
use crate::setup::Ctx;
pub fn run(_ctx: &Ctx, _a: &KmixArgs) -> anyhow::Result<()> { todo!() }
