//! One name per quantity, and the table that maps it in every face: the scenario files' keys
//! (the stem with its unit's suffix), the FMU's variables (the stem, FMI's structured names,
//! with the SI unit and display unit), the Zenoh node's state messages (the output table's
//! names) and Python's keywords and columns. [`name_table`] writes the table the README shows,
//! from the parameter table, the output table, the field's keys and the located values; a test
//! keeps the README's copy equal to it, and the FMU's and the node's tests check their names
//! against the same tables.

use crate::model::table::{Fmi, Form, PARAMETERS, unit_suffix};
use crate::outputs::{Group, LOCATED, OUTPUTS, PROBE_QUANTITIES, SECTION_QUANTITIES, csv_header};
use crate::scenario::FIELD_KEYS;

/// The FMU variable of a station slot's position setting: `probe[K].x` of `[[probe]] x_m`.
pub fn slot_setting_name(table: &str, stem: &str, k: usize) -> String {
    format!("{table}[{k}].{stem}")
}

/// `name [unit, shown in display]` for a table cell.
fn with_unit(name: &str, unit: &str, display: &str) -> String {
    match (unit, display) {
        ("" | "1", _) => format!("`{name}`"),
        (u, d) if d.is_empty() || d == u => format!("`{name}` [{u}]"),
        (u, d) => format!("`{name}` [{u}, shown in {d}]"),
    }
}

fn code(s: &str) -> String {
    format!("`{s}`")
}

/// The table (Markdown) of every name in every face.
pub fn name_table() -> String {
    let mut rows: Vec<[String; 6]> = Vec::new();
    let dash = || "—".to_string();
    for p in PARAMETERS {
        let key = |f: Form| p.key(f).map_or_else(dash, |k| format!("`[{}] {}`", k.section, k.key));
        let fmu = match p.fmi {
            Fmi::No => dash(),
            _ => {
                let (unit, display) = match p.kind {
                    crate::model::table::ParamKind::Real { unit, display, .. } => (unit, display),
                    _ => ("", ""),
                };
                with_unit(p.name, unit, display)
            }
        };
        let python: Vec<String> = [Form::Physical, Form::Dimensionless]
            .into_iter()
            .filter_map(|f| p.key(f).map(|k| code(k.key)))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        rows.push([
            p.description.to_string(),
            key(Form::Physical),
            key(Form::Dimensionless),
            fmu,
            dash(),
            if python.is_empty() { dash() } else { python.join(", ") },
        ]);
    }
    for k in FIELD_KEYS.iter().filter(|k| k.section != "grid" && k.unit != "1") {
        rows.push([
            if k.description.contains(k.section) {
                k.description.to_string()
            } else {
                format!("{}, of a {}", k.description, k.section)
            },
            format!("`[[{}]] {}`", k.section, k.key),
            format!("`[[{}]] {}`", k.section, k.stem()),
            with_unit(&slot_setting_name(k.section, k.stem(), 0).replace("[0]", "[K]"), k.unit, ""),
            dash(),
            dash(),
        ]);
    }
    for o in OUTPUTS.iter().filter(|o| matches!(o.group, Group::Physical | Group::Dimensionless | Group::Discrete)) {
        let physical_csv = o.group.in_run_csv().then(|| code(&csv_header(o)));
        let dimensionless_csv = o.dimensionless_column.map(code);
        let python = [physical_csv.clone(), dimensionless_csv.clone()].into_iter().flatten().collect::<Vec<_>>();
        rows.push([
            o.description.to_string(),
            physical_csv.map_or_else(dash, |c| format!("CSV {c}")),
            dimensionless_csv.map_or_else(dash, |c| format!("CSV {c}")),
            with_unit(o.name, o.unit, ""),
            code(o.name),
            if python.is_empty() { dash() } else { format!("column {}", python.join(", ")) },
        ]);
    }
    let slot = |prefix: &str, stem: &str| slot_setting_name(prefix, stem, 0).replace("[0]", "[K]");
    for q in PROBE_QUANTITIES {
        let name = slot("probe", q.stem);
        let csv = q.flow.then(|| format!("`probe` CSV `{}{}`", q.stem, unit_suffix(q.unit)));
        rows.push([
            format!("{} probe K", q.description),
            csv.unwrap_or_else(dash),
            dash(),
            with_unit(&name, q.unit, ""),
            code(&name),
            dash(),
        ]);
    }
    for q in SECTION_QUANTITIES {
        let name = slot("section", q.stem);
        rows.push([
            format!("{} section K", q.description),
            dash(),
            dash(),
            with_unit(&name, q.unit, ""),
            code(&name),
            dash(),
        ]);
    }
    for q in LOCATED {
        let station = if q.of_probe() { "PROBE" } else { "SECTION" };
        rows.push([
            q.description.to_string(),
            dash(),
            dash(),
            dash(),
            dash(),
            format!(
                "`simulate_many` output `{station}.{}{}` (dimensionless: `{station}.{}`)",
                q.stem,
                unit_suffix(q.measure.unit()),
                q.stem
            ),
        ]);
    }
    let mut out = String::from(
        "| quantity | scenario file, physical | scenario file, dimensionless | FMU variable [SI unit] | Zenoh state | Python |\n\
         | --- | --- | --- | --- | --- | --- |\n",
    );
    for mut r in rows {
        // A `|` in a description would end its cell.
        r[0] = r[0].replace('|', "\\|");
        out.push_str(&format!("| {} |\n", r.join(" | ")));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const BEGIN: &str = "<!-- names: generated by src/names.rs (name_table) -->\n";
    const END: &str = "<!-- names: end -->";

    /// The README's table of names is the one the tables make; AVALANCHE_WRITE_NAMES=1 writes it.
    #[test]
    fn the_readme_maps_every_name_in_every_face_as_the_tables_do() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
        let readme = std::fs::read_to_string(&path).unwrap();
        let (Some(a), Some(b)) = (readme.find(BEGIN), readme.find(END)) else {
            panic!("README.md lacks the markers {BEGIN:?} … {END:?} of the names table");
        };
        let fresh = name_table();
        let shipped = &readme[a + BEGIN.len()..b];
        if shipped != fresh {
            if std::env::var("AVALANCHE_WRITE_NAMES").is_ok_and(|v| v == "1") {
                std::fs::write(&path, format!("{}{fresh}{}", &readme[..a + BEGIN.len()], &readme[b..])).unwrap();
            } else {
                panic!(
                    "README.md's names table is not the tables': regenerate it with\n  AVALANCHE_WRITE_NAMES=1 cargo test -p avalanche-simsol --lib names"
                );
            }
        }
    }

    #[test]
    fn a_quantity_has_one_stem_in_every_face() {
        let t = name_table();
        assert!(
            t.contains("| `[slope] angle_deg` | `[dimensionless] zeta_deg` | `slope.angle` [rad, shown in deg] |"),
            "{t}"
        );
        assert!(t.contains("| `[[probe]] x_m` | `[[probe]] x` | `probe[K].x` [m] |"), "{t}");
        assert!(t.contains("| CSV `x_c_m` | — | `x_c` [m] | `x_c` | column `x_c_m` |"), "{t}");
        assert!(t.contains("| — | CSV `x_c` | `x_c_dimless` | `x_c_dimless` | column `x_c` |"), "{t}");
        assert!(t.contains("`probe[K].pressure` [Pa] | `probe[K].pressure` |"), "{t}");
        assert!(t.contains("`simulate_many` output `PROBE.peak_pressure_pa`"), "{t}");
    }
}
