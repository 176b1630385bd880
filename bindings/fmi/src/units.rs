//! Units: the model's unit strings (`kg/m^3`, `rad/s^2`, `N`, `-`) as FMI `<Unit>`
//! definitions, each with the exponents of the SI base units (`<BaseUnit kg="1" m="-3"/>`),
//! and the unit of a time derivative (`m/s` -> `m/s^2`). A symbol that is not SI is an
//! error naming it: the FMU is not written with a unit an importer would misread.

use std::collections::BTreeMap;

/// The exponents of `kg, m, s, A, K, mol, cd, rad` (FMI's `BaseUnit` attributes, `rad`
/// kept apart as FMI does).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct Dimension(pub [i32; 8]);

/// FMI's names of the base-unit exponents, in [`Dimension`] order.
pub const BASE_NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

impl Dimension {
    fn times(self, other: Dimension, power: i32) -> Dimension {
        Dimension(std::array::from_fn(|i| self.0[i] + power * other.0[i]))
    }
}

/// The SI symbols a model's units may use, with their dimensions.
fn symbol(s: &str) -> Option<Dimension> {
    let d = |kg, m, s, a, k, mol, cd, rad| Some(Dimension([kg, m, s, a, k, mol, cd, rad]));
    match s {
        "kg" => d(1, 0, 0, 0, 0, 0, 0, 0),
        "m" => d(0, 1, 0, 0, 0, 0, 0, 0),
        "s" => d(0, 0, 1, 0, 0, 0, 0, 0),
        "A" => d(0, 0, 0, 1, 0, 0, 0, 0),
        "K" => d(0, 0, 0, 0, 1, 0, 0, 0),
        "mol" => d(0, 0, 0, 0, 0, 1, 0, 0),
        "cd" => d(0, 0, 0, 0, 0, 0, 1, 0),
        "rad" => d(0, 0, 0, 0, 0, 0, 0, 1),
        "N" => d(1, 1, -2, 0, 0, 0, 0, 0),
        "J" => d(1, 2, -2, 0, 0, 0, 0, 0),
        "W" => d(1, 2, -3, 0, 0, 0, 0, 0),
        "Pa" => d(1, -1, -2, 0, 0, 0, 0, 0),
        "Hz" => d(0, 0, -1, 0, 0, 0, 0, 0),
        "1" => d(0, 0, 0, 0, 0, 0, 0, 0),
        _ => None,
    }
}

/// True for the spelling of a pure number (no `unit` attribute in the FMU).
pub fn is_dimensionless(unit: &str) -> bool {
    matches!(unit.trim(), "" | "-" | "1")
}

/// The dimension of `unit`: factors `SYMBOL` or `SYMBOL^N` (N an integer, possibly
/// negative or in parentheses) joined by `*` and `/`, each `/` dividing by the next
/// factor only (`kg/m/s` is `kg m^-1 s^-1`), a leading `1/` allowed.
pub fn parse(unit: &str) -> Result<Dimension, String> {
    let mut dim = Dimension::default();
    let mut sign = 1;
    let mut rest = unit.trim();
    if rest.is_empty() {
        return Err("an empty unit".into());
    }
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let factor = rest[..end].trim();
        let (name, power) = match factor.split_once('^') {
            None => (factor, 1),
            Some((n, p)) => {
                let p = p.trim().trim_start_matches('(').trim_end_matches(')');
                let p: i32 = p.parse().map_err(|_| {
                    format!("`{factor}` in `{unit}`: the exponent is not an integer")
                })?;
                (n.trim(), p)
            }
        };
        let d = symbol(name).ok_or_else(|| {
            format!(
                "`{name}` in `{unit}` is not an SI symbol this FMU writer knows (kg, m, s, A, \
                 K, mol, cd, rad, N, J, W, Pa, Hz)"
            )
        })?;
        dim = dim.times(d, sign * power);
        if end == rest.len() {
            return Ok(dim);
        }
        sign = if rest.as_bytes()[end] == b'/' { -1 } else { 1 };
        rest = &rest[end + 1..];
    }
}

/// The unit of the time derivative of a quantity in `unit`: `m` -> `m/s`, `m/s` ->
/// `m/s^2`, `rad/s^2` -> `rad/s^3`, a pure number -> `1/s`.
pub fn per_second(unit: &str) -> String {
    let u = unit.trim();
    if is_dimensionless(u) {
        return "1/s".into();
    }
    if let Some(base) = u.strip_suffix("/s") {
        return format!("{base}/s^2");
    }
    if let Some((base, p)) = u.rsplit_once("/s^")
        && let Ok(n) = p.parse::<i32>()
    {
        return format!("{base}/s^{}", n + 1);
    }
    format!("{u}/s")
}

/// The units an FMU uses, by name, each parsed once.
#[derive(Clone, Debug, Default)]
pub struct UnitTable {
    units: BTreeMap<String, Dimension>,
}

impl UnitTable {
    /// Add `unit` (used by `who`, for the error); `Ok(None)` for a pure number, which
    /// gets no `unit` attribute, else the name to write.
    pub fn add(&mut self, unit: &str, who: &str) -> Result<Option<String>, String> {
        if is_dimensionless(unit) {
            return Ok(None);
        }
        let dim = parse(unit).map_err(|e| format!("{who}: unit {e}"))?;
        self.units.insert(unit.trim().to_string(), dim);
        Ok(Some(unit.trim().to_string()))
    }

    /// Every unit with its dimension, by name (the order of `<UnitDefinitions>`).
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Dimension)> {
        self.units.iter().map(|(k, v)| (k.as_str(), v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_models_units_parse() {
        let d = |u| parse(u).unwrap().0;
        assert_eq!(d("kg/m^3"), [1, -3, 0, 0, 0, 0, 0, 0]);
        assert_eq!(d("m/s^2"), [0, 1, -2, 0, 0, 0, 0, 0]);
        assert_eq!(d("rad/s"), [0, 0, -1, 0, 0, 0, 0, 1]);
        assert_eq!(d("N"), [1, 1, -2, 0, 0, 0, 0, 0]);
        assert_eq!(d("kg*m^2"), [1, 2, 0, 0, 0, 0, 0, 0]);
        assert_eq!(d("N*m/rad"), [1, 2, -2, 0, 0, 0, 0, -1]);
        assert_eq!(d("1/s"), [0, 0, -1, 0, 0, 0, 0, 0]);
        assert_eq!(d("kg/m/s"), [1, -1, -1, 0, 0, 0, 0, 0]);
        assert_eq!(d("m^(-2)"), [0, -2, 0, 0, 0, 0, 0, 0]);
        assert!(parse("ft").unwrap_err().contains("`ft`"));
        assert!(parse("m^x").is_err());
    }

    #[test]
    fn time_derivatives() {
        assert_eq!(per_second("m"), "m/s");
        assert_eq!(per_second("m/s"), "m/s^2");
        assert_eq!(per_second("rad/s^2"), "rad/s^3");
        assert_eq!(per_second("-"), "1/s");
        for u in ["m", "m/s", "rad/s^2", "-", "kg/m^3"] {
            let d = parse(&per_second(u)).unwrap();
            let base = if is_dimensionless(u) {
                Dimension::default()
            } else {
                parse(u).unwrap()
            };
            assert_eq!(d.0[2], base.0[2] - 1, "{u}");
        }
    }
}
