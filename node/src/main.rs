//! `avalanche-node SCENARIO.toml [flags]`: see `--help` and node/README.md.

fn main() -> std::process::ExitCode {
    match avalanche_node::cli::parse() {
        Ok(args) => avalanche_node::cli::main_with(args),
        Err(code) => code,
    }
}
