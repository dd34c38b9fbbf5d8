//! Writes both `modelDescription.xml` from the variable table: FMI 2.0 to the first path given,
//! FMI 3.0 to the second; without paths, FMI 2.0 to stdout.
//!
//! `cargo run -p avalanche-fmu --bin gen-model-description -- modelDescription.xml fmu/modelDescription.fmi3.xml`

use avalanche_fmu::state_machine::Version;
use std::process::ExitCode;

fn main() -> ExitCode {
    let paths: Vec<_> = std::env::args_os().skip(1).collect();
    if paths.is_empty() {
        print!("{}", avalanche_fmu::model_description(Version::Fmi2));
        return ExitCode::SUCCESS;
    }
    for (path, version) in paths.iter().zip([Version::Fmi2, Version::Fmi3]) {
        if let Err(e) = std::fs::write(path, avalanche_fmu::model_description(version)) {
            eprintln!("error: cannot write {}: {e}", path.to_string_lossy());
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
