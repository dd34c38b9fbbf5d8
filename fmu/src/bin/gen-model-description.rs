//! Writes `modelDescription.xml` from the variable table: to the path given, or to stdout.
//!
//! `cargo run -p avalanche-fmu --bin gen-model-description -- modelDescription.xml`

use std::process::ExitCode;

fn main() -> ExitCode {
    let xml = avalanche_fmu::model_description();
    match std::env::args_os().nth(1) {
        Some(path) => match std::fs::write(&path, xml) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot write {}: {e}", path.to_string_lossy());
                ExitCode::FAILURE
            }
        },
        None => {
            print!("{xml}");
            ExitCode::SUCCESS
        }
    }
}
