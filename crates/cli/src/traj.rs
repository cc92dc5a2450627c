//! `sslplan traj`: JSON lines in, JSON lines out.

/// Arguments of `sslplan traj`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("sslplan traj: not implemented yet")
}
