//! Packages the shared library into both archives, `<MODEL_IDENTIFIER>.fmu` (FMI 2.0) and
//! `<MODEL_IDENTIFIER>_fmi3.fmu` (FMI 3.0): each with its `modelDescription.xml` from the
//! generator, the library under its version's platform folder and `documentation/index.html`.
//!
//! `package-fmu LIBRARY OUT_DIR` (scripts/build-fmu.sh runs it after the release build).

use avalanche_fmu::MODEL_IDENTIFIER;
use avalanche_fmu::model_description::platform_folder;
use avalanche_fmu::state_machine::Version;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zip::write::SimpleFileOptions;

const DOCUMENTATION: &str = include_str!("../../documentation/index.html");

/// The archive's name for `version`.
fn archive_name(version: Version) -> String {
    match version {
        Version::Fmi2 => format!("{MODEL_IDENTIFIER}.fmu"),
        Version::Fmi3 => format!("{MODEL_IDENTIFIER}_fmi3.fmu"),
    }
}

fn write_archive(version: Version, library: &[u8], out: &Path) -> Result<(), String> {
    let tmp = out.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut z = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let binary = format!("binaries/{}/{MODEL_IDENTIFIER}.so", platform_folder(version));
    let description = avalanche_fmu::model_description(version);
    let entries: [(&str, &[u8]); 3] = [
        ("modelDescription.xml", description.as_bytes()),
        (&binary, library),
        ("documentation/index.html", DOCUMENTATION.as_bytes()),
    ];
    for (name, bytes) in entries {
        z.start_file(name, options).map_err(|e| format!("{name}: {e}"))?;
        z.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    z.finish().map_err(|e| format!("cannot finish {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, out).map_err(|e| format!("cannot write {}: {e}", out.display()))
}

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [library, out_dir] = args.as_slice() else {
        eprintln!("usage: package-fmu LIBRARY OUT_DIR");
        return ExitCode::FAILURE;
    };
    let run = || -> Result<(), String> {
        let lib = std::fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
        std::fs::create_dir_all(out_dir).map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
        for version in [Version::Fmi2, Version::Fmi3] {
            let out = out_dir.join(archive_name(version));
            write_archive(version, &lib, &out)?;
            println!("package-fmu: wrote {}", out.display());
        }
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
