//! The SI units our models use, as FMI UnitDefinitions (exponents of kg, m, s) with the display
//! units an engineer reads plots in.

use modeldesc::{BaseUnit, DisplayUnit, Unit};

/// Display units as `(name, factor)`: value_in_display = factor * value.
type Displays = &'static [(&'static str, f64)];

/// `(name, kg, m, s, display units)`.
const KNOWN: &[(&str, i32, i32, i32, Displays)] = &[
    ("kg", 1, 0, 0, &[]),
    ("m", 0, 1, 0, &[("mm", 1000.0)]),
    ("s", 0, 0, 1, &[("ms", 1000.0)]),
    ("m/s", 0, 1, -1, &[("mm/s", 1000.0)]),
    ("m/s2", 0, 1, -2, &[("g0", 1.0 / 9.80665)]),
    ("N", 1, 1, -2, &[("kN", 0.001)]),
    ("N/m", 1, 0, -2, &[("kN/m", 0.001)]),
    ("N.s/m", 1, 0, -1, &[("kN.s/m", 0.001)]),
    ("N/s", 1, 1, -3, &[("kN/s", 0.001)]),
    ("N2", 2, 2, -4, &[]),
    ("1/N2", -2, -2, 4, &[]),
    ("s4/m2", 0, -2, 4, &[]),
    ("1/m2", 0, -2, 0, &[]),
    ("m2", 0, 2, 0, &[("cm2", 1e4)]),
    (
        "Pa",
        1,
        -1,
        -2,
        &[("MPa", 1e-6), ("psi", 1.0 / 6_894.757_293_168)],
    ),
    ("1/s", 0, 0, -1, &[("Hz", 1.0)]),
    ("1/m", 0, -1, 0, &[]),
];

/// The UnitDefinitions entry of `name`, or `None` for a unit this table does not know.
pub fn definition(name: &str) -> Option<Unit> {
    let (_, kg, m, s, displays) = KNOWN.iter().find(|(known, ..)| *known == name)?;
    Some(Unit {
        name: name.to_owned(),
        base_unit: Some(BaseUnit {
            kg: *kg,
            m: *m,
            s: *s,
            ..BaseUnit::default()
        }),
        display_units: displays
            .iter()
            .map(|(display, factor)| DisplayUnit {
                name: (*display).to_owned(),
                factor: *factor,
                offset: 0.0,
            })
            .collect(),
    })
}
