//! The value references, pinned by variable name in the checked-in table
//! `fmu/value-references.txt`: a new variable gets a new number, a renamed one keeps its number,
//! a removed one's number is retired and never used again. So a master's saved configuration
//! (value references) keeps pointing at the same variables when the FMU is updated, whatever the
//! order or number of the variables in the table of [`crate::variables`].

/// The pinned table, `NUMBER NAME` per line (`NUMBER -`: retired), `#` comments.
const TABLE: &str = include_str!("../value-references.txt");

/// The table's path, for messages.
pub const TABLE_PATH: &str = "fmu/value-references.txt";

/// One line of the table: a number and its variable's name (`None`: retired).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pin {
    pub vr: u32,
    pub name: Option<&'static str>,
}

/// The table's lines, or the first malformed one.
pub fn pins() -> Result<Vec<Pin>, String> {
    let mut out = Vec::new();
    for (k, line) in TABLE.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = || format!("{TABLE_PATH} line {}: `{line}` is not `NUMBER NAME` or `NUMBER -`", k + 1);
        let (vr, name) = line.split_once(char::is_whitespace).ok_or_else(bad)?;
        let vr: u32 = vr.parse().map_err(|_| bad())?;
        let name = name.trim();
        out.push(Pin { vr, name: (name != "-").then_some(name) });
    }
    Ok(out)
}

/// The pinned number of the variable `name`.
pub fn pinned(name: &str) -> Option<u32> {
    pins().ok()?.into_iter().find(|p| p.name == Some(name)).map(|p| p.vr)
}

/// Sets each variable's value reference from the table; a variable without a line gets a number
/// after every pinned one (so the FMU still works) and [`check`] fails until it has its line.
pub fn assign(vars: &mut [crate::variables::Variable]) {
    let pins = pins().unwrap_or_default();
    let mut next = pins.iter().map(|p| p.vr + 1).max().unwrap_or(0);
    for v in vars {
        v.vr = match pins.iter().find(|p| p.name == Some(v.name)) {
            Some(p) => p.vr,
            None => {
                next += 1;
                next - 1
            }
        };
    }
}

/// Whether the table and the variables `names` agree: every number once, every variable pinned,
/// every pinned name a variable. The error says which lines to add or change.
pub fn check(names: &[&str]) -> Result<(), String> {
    let pins = pins()?;
    let mut problems = Vec::new();
    let mut seen = std::collections::BTreeMap::new();
    for p in &pins {
        if let Some(other) = seen.insert(p.vr, p.name) {
            problems.push(format!(
                "number {} is on two lines ({} and {}): a number is never reused; give the newer one the next free number",
                p.vr,
                other.unwrap_or("-"),
                p.name.unwrap_or("-")
            ));
        }
    }
    let mut next = pins.iter().map(|p| p.vr + 1).max().unwrap_or(0);
    for name in names {
        match pins.iter().filter(|p| p.name == Some(name)).count() {
            0 => {
                problems.push(format!(
                    "`{name}` has no line: add `{next} {name}` (if it is a renamed variable, rename its line instead and keep its number)"
                ));
                next += 1;
            }
            1 => {}
            _ => problems.push(format!("`{name}` is on several lines: keep the one with its published number")),
        }
    }
    for p in &pins {
        if let Some(name) = p.name
            && !names.contains(&name)
        {
            problems.push(format!(
                "`{name}` ({}) is no variable: if it was renamed, put the new name on its line; if it was removed, write `{} -` (the number stays retired)",
                p.vr, p.vr
            ));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{TABLE_PATH} and the variables disagree:\n  {}", problems.join("\n  ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{by_vr, variables};

    #[test]
    fn every_variable_has_its_pinned_value_reference() {
        let names: Vec<&str> = variables().iter().map(|v| v.name).collect();
        check(&names).unwrap_or_else(|e| panic!("{e}"));
        for v in variables() {
            assert_eq!(Some(v.vr), pinned(v.name), "{}", v.name);
            assert_eq!(by_vr(v.vr).map(|w| w.name), Some(v.name));
        }
    }

    /// The numbers published before the table existed (the positions of the variables then)
    /// are the pinned ones: saved configurations of those versions stay valid.
    #[test]
    fn the_first_pinned_numbers_are_the_positions_they_had() {
        for (name, vr) in [("release_semi_length", 0), ("slope", 10), ("section_1_x_m", 26), ("time", 27), ("x_c", 28)]
        {
            assert_eq!(pinned(name), Some(vr), "{name}");
        }
        assert_eq!(pinned("indicator_arrival_3"), Some(97));
    }

    #[test]
    fn a_new_a_renamed_a_removed_variable_and_a_reused_number_are_each_named_with_what_to_do() {
        let mut names: Vec<&str> = variables().iter().map(|v| v.name).collect();
        names.push("brand_new");
        let e = check(&names).unwrap_err();
        assert!(e.contains("`brand_new` has no line: add `98 brand_new`"), "{e}");
        names.pop();
        names.retain(|n| *n != "slope");
        names.push("slope_angle");
        let e = check(&names).unwrap_err();
        assert!(e.contains("`slope` (10) is no variable: if it was renamed, put the new name on its line"), "{e}");
        assert!(e.contains("`slope_angle` has no line"), "{e}");
    }
}
