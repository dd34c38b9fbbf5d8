//! `avalanche-node SCENARIO.toml [flags]`: see `--help` and node/README.md.

use clap::Parser;

fn main() -> std::process::ExitCode {
    avalanche_node::cli::main_with(avalanche_node::cli::Args::parse())
}
