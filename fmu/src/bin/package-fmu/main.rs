//! Packages the shared library into both archives, `<MODEL_IDENTIFIER>.fmu` (FMI 2.0) and
//! `<MODEL_IDENTIFIER>_fmi3.fmu` (FMI 3.0): each with its `modelDescription.xml` from the
//! generator, the library under its version's platform folder, `documentation/index.html` (with
//! the version and every enumeration's values), the licence texts in `documentation/licenses/`,
//! the model icon ([`icon`]) and the reference results of the default experiment ([`reference`]).
//!
//! `package-fmu LIBRARY OUT_DIR [--binary PLATFORM=FILE]...` (scripts/build-fmu.sh runs it after
//! the release build). LIBRARY is the x86_64 Linux library; each `--binary` adds one built
//! elsewhere for the FMI 3.0 platform tuple PLATFORM (`x86_64-windows`, `aarch64-linux`, …), in
//! the FMI 2.0 archive too where FMI 2.0 has a folder for it. Each file is checked to be a shared
//! library of its platform's format and processor before it is packed.

use avalanche_fmu::MODEL_IDENTIFIER;
use avalanche_fmu::model_description::{LICENSE_TEXTS, VERSION};
use avalanche_fmu::state_machine::Version;
use avalanche_fmu::variables::EnumType;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zip::write::SimpleFileOptions;

mod icon;
mod reference;

const DOCUMENTATION: &str = include_str!("../../../documentation/index.html");

/// Where the generated part of the documentation goes.
const GENERATED: &str = "<!-- generated: version and enumerations -->";

/// A platform the archives can hold a binary for: its FMI 3.0 tuple, its FMI 2.0 folder (none
/// for the processors FMI 2.0 does not name), the library's file extension, and the format and
/// processor its binary must have.
#[derive(Debug)]
struct Platform {
    fmi3: &'static str,
    fmi2: Option<&'static str>,
    extension: &'static str,
    format: Format,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Format {
    /// ELF with this `e_machine`.
    Elf(u16),
    /// PE with this machine type.
    Pe(u16),
    /// Mach-O with this CPU type (or a universal binary).
    MachO(u32),
}

const PLATFORMS: &[Platform] = &[
    Platform { fmi3: "x86_64-linux", fmi2: Some("linux64"), extension: "so", format: Format::Elf(62) },
    Platform { fmi3: "x86-linux", fmi2: Some("linux32"), extension: "so", format: Format::Elf(3) },
    Platform { fmi3: "aarch64-linux", fmi2: None, extension: "so", format: Format::Elf(183) },
    Platform { fmi3: "x86_64-windows", fmi2: Some("win64"), extension: "dll", format: Format::Pe(0x8664) },
    Platform { fmi3: "x86-windows", fmi2: Some("win32"), extension: "dll", format: Format::Pe(0x14c) },
    Platform { fmi3: "aarch64-windows", fmi2: None, extension: "dll", format: Format::Pe(0xaa64) },
    Platform { fmi3: "x86_64-darwin", fmi2: Some("darwin64"), extension: "dylib", format: Format::MachO(0x0100_0007) },
    Platform { fmi3: "aarch64-darwin", fmi2: None, extension: "dylib", format: Format::MachO(0x0100_000c) },
];

fn platform(tuple: &str) -> Result<&'static Platform, String> {
    PLATFORMS.iter().find(|p| p.fmi3 == tuple).ok_or_else(|| {
        let known: Vec<&str> = PLATFORMS.iter().map(|p| p.fmi3).collect();
        format!("unknown platform `{tuple}`: the FMI 3.0 platform tuples are {}", known.join(", "))
    })
}

/// The format and processor of the shared library `bytes`, or why it is none.
fn format_of(bytes: &[u8]) -> Option<Format> {
    let u16_at = |k: usize| Some(u16::from_le_bytes(bytes.get(k..k + 2)?.try_into().ok()?));
    let u32_at = |k: usize| Some(u32::from_le_bytes(bytes.get(k..k + 4)?.try_into().ok()?));
    match bytes.get(..4)? {
        [0x7f, b'E', b'L', b'F'] => Some(Format::Elf(u16_at(18)?)),
        [b'M', b'Z', ..] => {
            let pe = u32_at(0x3c)? as usize;
            (bytes.get(pe..pe + 4)? == b"PE\0\0").then_some(())?;
            Some(Format::Pe(u16_at(pe + 4)?))
        }
        [0xcf, 0xfa, 0xed, 0xfe] => Some(Format::MachO(u32_at(4)?)),
        _ => None,
    }
}

/// The binary `bytes` checked to be a library of `p`.
fn check_binary(p: &Platform, path: &Path, bytes: &[u8]) -> Result<(), String> {
    let universal = bytes.starts_with(&[0xca, 0xfe, 0xba, 0xbe]) && matches!(p.format, Format::MachO(_));
    match format_of(bytes) {
        Some(f) if f == p.format => Ok(()),
        _ if universal => Ok(()),
        found => Err(format!(
            "{} is not a shared library for {} (expected {:?}, found {}): build it for that platform",
            path.display(),
            p.fmi3,
            p.format,
            found.map_or("no ELF, PE or Mach-O header".into(), |f| format!("{f:?}"))
        )),
    }
}

/// The archive's name for `version`.
fn archive_name(version: Version) -> String {
    match version {
        Version::Fmi2 => format!("{MODEL_IDENTIFIER}.fmu"),
        Version::Fmi3 => format!("{MODEL_IDENTIFIER}_fmi3.fmu"),
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// `documentation/index.html`: the written pages with the version and each enumeration's values.
fn documentation() -> String {
    let mut g = format!("<h2>Version</h2>\n<p>avalanche_simsol FMU {VERSION}.</p>\n<h2>Enumerations</h2>\n");
    for e in EnumType::all() {
        g.push_str(&format!(
            "<h3>{}</h3>\n<table>\n<tr><th>value</th><th>name</th><th>meaning</th></tr>\n",
            esc(&e.name())
        ));
        for (name, value, description) in e.items() {
            g.push_str(&format!(
                "<tr><td>{value}</td><td><code>{}</code></td><td>{}</td></tr>\n",
                esc(name),
                esc(description)
            ));
        }
        g.push_str("</table>\n");
    }
    DOCUMENTATION.replace(GENERATED, &g)
}

fn write_archive(version: Version, binaries: &[(String, Vec<u8>)], out: &Path) -> Result<(), String> {
    let tmp = out.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut z = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let description = avalanche_fmu::model_description(version);
    let documentation = documentation();
    let mut entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), description.as_bytes()),
        ("documentation/index.html".into(), documentation.as_bytes()),
    ];
    for (name, text) in LICENSE_TEXTS {
        entries.push((format!("documentation/licenses/{name}"), text.as_bytes()));
    }
    let icon = icon::png()?;
    let icon_path = match version {
        Version::Fmi2 => "model.png",
        Version::Fmi3 => "terminalsAndIcons/icon.png",
    };
    entries.push((icon_path.into(), &icon));
    let (manifest, results) = (reference::manifest(), reference::csv()?);
    entries.push((format!("{}/fmi-ls-manifest.xml", reference::FOLDER), manifest.as_bytes()));
    entries.push((format!("{}/reference.csv", reference::FOLDER), results.as_bytes()));
    entries.extend(binaries.iter().map(|(name, bytes)| (name.clone(), bytes.as_slice())));
    for (name, bytes) in entries {
        z.start_file(name.as_str(), options).map_err(|e| format!("{name}: {e}"))?;
        z.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    z.finish().map_err(|e| format!("cannot finish {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, out).map_err(|e| format!("cannot write {}: {e}", out.display()))
}

const USAGE: &str = "usage: package-fmu LIBRARY OUT_DIR [--binary PLATFORM=FILE]...";

fn run(args: &[String]) -> Result<(), String> {
    let [library, out_dir, rest @ ..] = args else { return Err(USAGE.into()) };
    let mut given = vec![("x86_64-linux".to_string(), PathBuf::from(library))];
    let mut rest = rest.iter();
    while let Some(a) = rest.next() {
        let spec = match a.as_str() {
            "--binary" => rest.next().ok_or_else(|| format!("--binary needs PLATFORM=FILE\n{USAGE}"))?,
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        };
        let (tuple, file) = spec.split_once('=').ok_or_else(|| format!("--binary {spec}: not PLATFORM=FILE"))?;
        if given.iter().any(|(t, _)| t == tuple) {
            return Err(format!("--binary {spec}: a binary for {tuple} is given twice"));
        }
        given.push((tuple.to_string(), PathBuf::from(file)));
    }
    let mut per_version: [Vec<(String, Vec<u8>)>; 2] = [Vec::new(), Vec::new()];
    for (tuple, path) in &given {
        let p = platform(tuple)?;
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        check_binary(p, path, &bytes)?;
        let file = format!("{MODEL_IDENTIFIER}.{}", p.extension);
        per_version[Version::Fmi3 as usize].push((format!("binaries/{}/{file}", p.fmi3), bytes.clone()));
        match p.fmi2 {
            Some(folder) => per_version[Version::Fmi2 as usize].push((format!("binaries/{folder}/{file}"), bytes)),
            None => println!("package-fmu: {tuple} goes into the FMI 3.0 archive only (FMI 2.0 has no folder for it)"),
        }
    }
    let out_dir = Path::new(out_dir);
    std::fs::create_dir_all(out_dir).map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    for version in [Version::Fmi2, Version::Fmi3] {
        let out = out_dir.join(archive_name(version));
        write_archive(version, &per_version[version as usize], &out)?;
        println!("package-fmu: wrote {}", out.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A header of `len` bytes with `fill` written at the offsets given.
    fn header(fill: &[(usize, &[u8])]) -> Vec<u8> {
        let mut b = vec![0u8; 512];
        for (at, bytes) in fill {
            b[*at..*at + bytes.len()].copy_from_slice(bytes);
        }
        b
    }

    #[test]
    fn each_binary_must_be_a_library_of_its_platform() {
        let elf = |machine: u16| header(&[(0, b"\x7fELF"), (18, &machine.to_le_bytes())]);
        let pe = |machine: u16| {
            header(&[(0, b"MZ"), (0x3c, &0x80u32.to_le_bytes()), (0x80, b"PE\0\0"), (0x84, &machine.to_le_bytes())])
        };
        let macho = |cpu: u32| header(&[(0, &[0xcf, 0xfa, 0xed, 0xfe]), (4, &cpu.to_le_bytes())]);
        let path = Path::new("lib");
        let ok = |tuple: &str, b: &[u8]| check_binary(platform(tuple).unwrap(), path, b);
        ok("x86_64-linux", &elf(62)).unwrap();
        ok("aarch64-linux", &elf(183)).unwrap();
        ok("x86_64-windows", &pe(0x8664)).unwrap();
        ok("aarch64-darwin", &macho(0x0100_000c)).unwrap();
        ok("x86_64-darwin", &header(&[(0, &[0xca, 0xfe, 0xba, 0xbe])])).unwrap();
        let e = ok("aarch64-linux", &elf(62)).unwrap_err();
        assert!(e.contains("not a shared library for aarch64-linux") && e.contains("Elf(62)"), "{e}");
        assert!(ok("x86_64-windows", &elf(62)).is_err());
        assert!(ok("x86_64-linux", b"text").unwrap_err().contains("no ELF, PE or Mach-O header"));
        assert!(platform("x86_64-win64").unwrap_err().contains("x86_64-windows"));
    }

    #[test]
    fn fmi_2_has_folders_for_the_platforms_it_names_only() {
        let folder = |t: &str| platform(t).unwrap().fmi2;
        assert_eq!(folder("x86_64-linux"), Some("linux64"));
        assert_eq!(folder("x86_64-windows"), Some("win64"));
        assert_eq!(folder("x86_64-darwin"), Some("darwin64"));
        assert_eq!(folder("aarch64-linux"), None);
    }
}
