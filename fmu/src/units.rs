//! Units as the tables write them (`m`, `m/s2`, `1/s`, `rad`, `kg/m3`, `Pa`): their SI base-unit
//! exponents, so that `<UnitDefinitions>` is derived from the units the variables use, and a
//! derivative's unit from its state's.

/// The base units the tables use, in the attribute order of `<BaseUnit>`.
pub const BASE: [&str; 4] = ["kg", "m", "s", "rad"];

/// Exponents of [`BASE`].
pub type Exponents = [i32; 4];

/// The named derived units the tables use, with their exponents.
const NAMED: &[(&str, Exponents)] = &[("Pa", [1, -1, -2, 0])];

/// The exponents of a unit written `a b2/c d3` style (`1` for none): factors separated by `*`,
/// one `/` at most, each factor a base unit with an optional integer power; or a named unit
/// (`Pa`) alone.
pub fn parse(unit: &str) -> Result<Exponents, String> {
    if let Some((_, e)) = NAMED.iter().find(|(n, _)| *n == unit) {
        return Ok(*e);
    }
    let mut e = [0; 4];
    let (num, den) = unit.split_once('/').unwrap_or((unit, ""));
    for (part, sign) in [(num, 1), (den, -1)] {
        for factor in part.split('*').filter(|f| !f.is_empty() && *f != "1") {
            let digits = factor.find(|c: char| c.is_ascii_digit() || c == '-').unwrap_or(factor.len());
            let (base, power) = factor.split_at(digits);
            let power: i32 =
                if power.is_empty() { 1 } else { power.parse().map_err(|_| format!("bad power in {unit}"))? };
            let k = BASE
                .iter()
                .position(|b| *b == base)
                .ok_or_else(|| format!("unknown base unit `{base}` in `{unit}`"))?;
            e[k] += sign * power;
        }
    }
    Ok(e)
}

/// The canonical name of exponents: `m/s2`, `1/s`, `m2`, `rad`.
pub fn name(e: &Exponents) -> String {
    let part = |positive: bool| {
        let v: Vec<String> = BASE
            .iter()
            .zip(e)
            .filter(|(_, p)| if positive { **p > 0 } else { **p < 0 })
            .map(|(b, p)| if p.abs() == 1 { b.to_string() } else { format!("{b}{}", p.abs()) })
            .collect();
        v.join("*")
    };
    let (num, den) = (part(true), part(false));
    match (num.is_empty(), den.is_empty()) {
        (_, true) if num.is_empty() => "1".into(),
        (_, true) => num,
        (true, false) => format!("1/{den}"),
        (false, false) => format!("{num}/{den}"),
    }
}

/// The unit of the time derivative of a quantity in `unit`.
pub fn per_second(unit: &str) -> String {
    let mut e = parse(unit).unwrap_or([0; 4]);
    e[2] -= 1;
    name(&e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_read_and_write_back_in_their_canonical_form() {
        for u in ["m", "m/s", "m/s2", "m2", "s", "rad", "1/s", "1", "kg/m3", "m3", "m3/s"] {
            assert_eq!(name(&parse(u).unwrap()), u);
        }
        assert_eq!(parse("m/s2").unwrap(), [0, 1, -2, 0]);
        assert_eq!(parse("Pa").unwrap(), parse("kg/m*s2").unwrap());
        assert_eq!(per_second("1"), "1/s");
        assert_eq!(per_second("m/s"), "m/s2");
        assert_eq!(per_second("m3"), "m3/s");
        assert!(parse("N").unwrap_err().contains("`N`"));
    }
}
