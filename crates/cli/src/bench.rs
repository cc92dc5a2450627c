//! `sslplan bench ...`.

/// Arguments of `sslplan bench`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("sslplan bench: not implemented yet")
}
