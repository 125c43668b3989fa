//! Which series go into which panel: one panel per unit, in the order the units first appear
//! among the plotted columns, each panel with at most [`MAX_SERIES`] series (a unit with more
//! gets as many panels as it needs), at most [`MAX_PANELS`] panels.
//!
//! Stacked panels over one time axis rather than a second y axis: an engineer reads forces,
//! travel and accelerations of one event one above the other, each on its own scale, and a
//! plot with three or four y axes is read wrongly more often than right.

use super::units::Unit;
use crate::plot::MAX_SERIES;

/// Panels a figure holds at most (64 series).
pub const MAX_PANELS: usize = 8;

/// One panel to be: its unit and the plotted columns (indices into the selection).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub unit: Unit,
    pub members: Vec<usize>,
}

/// Groups `units` (one per selected column, in order) into panels.
pub fn group(units: &[Unit]) -> Vec<Group> {
    let mut by_unit: Vec<(Unit, Vec<usize>)> = Vec::new();
    for (index, unit) in units.iter().enumerate() {
        match by_unit.iter_mut().find(|(u, _)| u == unit) {
            Some((_, members)) => members.push(index),
            None => by_unit.push((unit.clone(), vec![index])),
        }
    }
    by_unit
        .into_iter()
        .flat_map(|(unit, members)| {
            members
                .chunks(MAX_SERIES)
                .map(|chunk| Group {
                    unit: unit.clone(),
                    members: chunk.to_vec(),
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The y axis label of a panel: the quantity the unit measures and the unit, "force (N)".
pub fn axis_label(unit: &Unit) -> String {
    match unit {
        Unit::Declared(unit) => format!("{} ({unit})", quantity(unit)),
        Unit::None => "value (no unit)".to_owned(),
        Unit::Unknown => "value (unit not known)".to_owned(),
    }
}

/// What a unit measures, for the common SI units of vehicle dynamics; "value" otherwise.
fn quantity(unit: &str) -> &'static str {
    match unit.replace(' ', "").as_str() {
        "m" | "mm" | "cm" | "km" => "displacement",
        "m/s" | "km/h" | "mm/s" => "velocity",
        "m/s2" | "m/s^2" | "m/s²" | "mm/s2" => "acceleration",
        "m/s3" | "m/s^3" | "m/s³" => "jerk",
        "N" | "kN" => "force",
        "N.m" | "Nm" | "N*m" | "N·m" => "torque",
        "s" | "ms" => "duration",
        "rad" | "deg" => "angle",
        "rad/s" | "deg/s" | "rpm" => "angular velocity",
        "rad/s2" | "rad/s^2" => "angular acceleration",
        "kg" => "mass",
        "N/m" => "stiffness",
        "N.s/m" | "Ns/m" | "N*s/m" | "N·s/m" => "damping",
        "Pa" | "kPa" | "MPa" | "bar" => "pressure",
        "W" | "kW" => "power",
        "J" | "kJ" => "energy",
        "V" => "voltage",
        "A" => "current",
        "K" | "degC" => "temperature",
        "Hz" => "frequency",
        "m3/s" => "flow",
        _ => "value",
    }
}

#[cfg(test)]
mod tests {
    use super::{Group, axis_label, group};
    use crate::cli::plot::units::Unit;

    fn declared(u: &str) -> Unit {
        Unit::Declared(u.to_owned())
    }

    #[test]
    fn one_panel_per_unit_in_order_of_first_appearance() {
        let units = [declared("m"), declared("N"), declared("m"), Unit::None];
        assert_eq!(
            group(&units),
            [
                Group {
                    unit: declared("m"),
                    members: vec![0, 2]
                },
                Group {
                    unit: declared("N"),
                    members: vec![1]
                },
                Group {
                    unit: Unit::None,
                    members: vec![3]
                },
            ]
        );
    }

    #[test]
    fn more_than_eight_of_a_unit_fill_several_panels() {
        let units = vec![declared("N"); 11];
        let groups = group(&units);
        assert_eq!(groups.len(), 2);
        assert_eq!(groups[0].members, (0..8).collect::<Vec<_>>());
        assert_eq!(groups[1].members, [8, 9, 10]);
    }

    #[test]
    fn labels_name_the_quantity_and_the_unit() {
        assert_eq!(axis_label(&declared("N")), "force (N)");
        assert_eq!(axis_label(&declared("m/s2")), "acceleration (m/s2)");
        assert_eq!(axis_label(&declared("furlong")), "value (furlong)");
        assert_eq!(axis_label(&Unit::Unknown), "value (unit not known)");
    }
}
