//! The dimension of every reported quantity: thermo columns (`thermo.columns.csv`) and
//! summary keys (`summary.json`'s `units`).
//!
//! grainflow has no unit system of its own (docs/conventions.md §1): any consistent set
//! of mass M, length L and time T works, and a reported number is in the units the
//! scenario's numbers imply. A dimension is written as a product of powers, `M L^-1 T^-2`
//! for a pressure, `1` for a pure number or a count; wall-clock quantities are in seconds
//! of the machine, whatever the scenario's units, and say so.
//!
//! Both tables below are the one place a new column or key is described; the tests run
//! every engine and fail when a thermo column or a numeric summary key has no entry.

use serde_json::{Map, Value};

/// A reported quantity: its dimension and what it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quantity {
    /// Dimension in M, L, T (`1` when it has none).
    pub dimension: &'static str,
    /// What the quantity is, in a few words.
    pub description: &'static str,
}

const fn q(dimension: &'static str, description: &'static str) -> Quantity {
    Quantity {
        dimension,
        description,
    }
}

const ENERGY: &str = "M L^2 T^-2";
const PRESSURE: &str = "M L^-1 T^-2";
const TEMPERATURE: &str = "L^2 T^-2";

/// Thermo columns by name (the engines', the sample's).
const THERMO: &[(&str, Quantity)] = &[
    ("step", q("1", "time steps since the start")),
    ("time", q("T", "simulated time")),
    (
        "kinetic_energy",
        q(
            ENERGY,
            "translational kinetic energy Σ m v²/2 of the free spheres",
        ),
    ),
    (
        "rotational_energy",
        q(
            ENERGY,
            "rotational kinetic energy Σ I ω²/2 of the free spheres",
        ),
    ),
    (
        "elastic_energy",
        q(ENERGY, "elastic energy stored in the contacts"),
    ),
    ("contacts", q("1", "sphere–sphere and sphere–wall contacts")),
    (
        "max_overlap_ratio",
        q("1", "largest overlap over the smaller diameter of its pair"),
    ),
    ("collisions", q("1", "pair collisions since the start")),
    ("events", q("1", "events processed since the start")),
    (
        "guarded_fraction",
        q(
            "1",
            "fraction of collisions (walls included) made elastic by the collapse guard",
        ),
    ),
    (
        "collapse_alarms",
        q(
            "1",
            "sample intervals whose collision rate rose above the alarm ratio",
        ),
    ),
    (
        "p_xx",
        q(
            PRESSURE,
            "pressure tensor P_xx (eq. 25.6), kinetic plus contact part",
        ),
    ),
    (
        "p_yy",
        q(
            PRESSURE,
            "pressure tensor P_yy (eq. 25.6), kinetic plus contact part",
        ),
    ),
    (
        "p_zz",
        q(
            PRESSURE,
            "pressure tensor P_zz (eq. 25.6), kinetic plus contact part",
        ),
    ),
    (
        "p_xy",
        q(
            PRESSURE,
            "pressure tensor P_xy (eq. 25.6), kinetic plus contact part",
        ),
    ),
    (
        "temperature",
        q(
            TEMPERATURE,
            "translational granular temperature ⟨m c²⟩/(3⟨m⟩)",
        ),
    ),
];

/// Suffixes of the wall load columns `NAME_fx` … `NAME_tz`.
const WALL_LOAD: &[(&str, Quantity)] = &[
    (
        "_fx",
        q("M L T^-2", "force of the spheres on the wall, x component"),
    ),
    (
        "_fy",
        q("M L T^-2", "force of the spheres on the wall, y component"),
    ),
    (
        "_fz",
        q("M L T^-2", "force of the spheres on the wall, z component"),
    ),
    (
        "_tx",
        q(
            ENERGY,
            "torque of the spheres on the wall about its pivot, x component",
        ),
    ),
    (
        "_ty",
        q(
            ENERGY,
            "torque of the spheres on the wall about its pivot, y component",
        ),
    ),
    (
        "_tz",
        q(
            ENERGY,
            "torque of the spheres on the wall about its pivot, z component",
        ),
    ),
];

/// Suffixes of the columns of a source (`NAME_inserted`, `NAME_failed`, `NAME_mass`) and
/// of a sink (`NAME_removed`, `NAME_mass`).
const FLOW: &[(&str, Quantity)] = &[
    (
        "_inserted",
        q("1", "spheres the source inserted since the start"),
    ),
    (
        "_failed",
        q(
            "1",
            "spheres the source skipped since the start (no free place found)",
        ),
    ),
    (
        "_removed",
        q("1", "spheres the sink removed since the start"),
    ),
    (
        "_mass",
        q(
            "M",
            "mass the source inserted, or the sink removed, since the start",
        ),
    ),
];

/// The quantity of thermo column `name`, `None` for a column nobody described.
pub fn thermo_column(name: &str) -> Option<Quantity> {
    THERMO
        .iter()
        .find(|(n, _)| *n == name)
        .or_else(|| {
            WALL_LOAD
                .iter()
                .chain(FLOW)
                .find(|(suffix, _)| name.len() > suffix.len() && name.ends_with(suffix))
        })
        .map(|(_, quantity)| *quantity)
}

/// Dimensions of the summary's numeric keys. `steady_state`, `until_steady` and `final`
/// hold quantities of several dimensions and get an object of their own.
const SUMMARY: &[(&str, &str)] = &[
    ("particles", "1"),
    ("simulated_time", "T"),
    ("wall_seconds", "s (wall clock)"),
    ("threads", "1"),
    ("solid_fraction", "1"),
    ("bulk_solid_fraction", "1"),
    ("shear_rate", "T^-1"),
    ("kinetic_energy", ENERGY),
    ("rotational_energy", ENERGY),
    ("seed", "1"),
    ("steps", "1"),
    ("timestep", "T"),
    ("neighbour_rebuilds", "1"),
    ("collisions", "1"),
    ("events", "1"),
    ("guarded_collisions", "1"),
    ("collapse_alarms", "1"),
    ("particle_steps_per_second", "s^-1 (wall clock)"),
    ("collisions_per_second", "s^-1 (wall clock)"),
    ("pressure_tensor", PRESSURE),
    ("temperature", TEMPERATURE),
    ("coordination_number", "1"),
    ("collision_frequency", "T^-1"),
    ("stress_star", "1"),
    ("mass_flow_rate", "M T^-1"),
];

/// Dimensions inside `steady_state` and `until_steady`.
const NESTED: &[(&str, &str)] = &[("from_time", "T"), ("samples", "1"), ("average_time", "T")];

/// Whether `value` holds a number anywhere inside.
fn holds_number(value: &Value) -> bool {
    match value {
        Value::Number(_) => true,
        Value::Array(items) => items.iter().any(holds_number),
        Value::Object(map) => map.values().any(holds_number),
        _ => false,
    }
}

fn lookup(table: &[(&str, &str)], key: &str) -> Option<Value> {
    table
        .iter()
        .find(|(k, _)| *k == key)
        .map(|(_, d)| Value::from(*d))
}

/// The `units` object of a summary serialised as `summary`: the dimension of each of its
/// keys that holds numbers (an object for `steady_state`, `until_steady` and `final`,
/// keyed like them). A key missing from the tables is left out (the tests catch it).
pub fn summary_units(summary: &Value) -> Map<String, Value> {
    let mut units = Map::new();
    let Some(fields) = summary.as_object() else {
        return units;
    };
    for (key, value) in fields.iter().filter(|(_, v)| holds_number(v)) {
        let unit = match (key.as_str(), value.as_object()) {
            ("final", Some(columns)) => Some(Value::Object(
                columns
                    .keys()
                    .filter_map(|c| thermo_column(c).map(|q| (c.clone(), q.dimension.into())))
                    .collect(),
            )),
            ("steady_state" | "until_steady", Some(inner)) => Some(Value::Object(
                inner
                    .iter()
                    .filter(|(_, v)| holds_number(v))
                    .filter_map(|(k, _)| lookup(NESTED, k).map(|d| (k.clone(), d)))
                    .collect(),
            )),
            _ => lookup(SUMMARY, key),
        };
        if let Some(unit) = unit {
            units.insert(key.clone(), unit);
        }
    }
    units
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_columns_take_their_suffix_and_unknown_names_have_none() {
        assert_eq!(thermo_column("floor_fz").unwrap().dimension, "M L T^-2");
        assert_eq!(thermo_column("wall0_ty").unwrap().dimension, ENERGY);
        assert_eq!(thermo_column("p_xy").unwrap().dimension, PRESSURE);
        assert_eq!(thermo_column("outlet_mass").unwrap().dimension, "M");
        assert_eq!(thermo_column("fill_inserted").unwrap().dimension, "1");
        assert!(thermo_column("_fx").is_none());
        assert!(thermo_column("no_such_column").is_none());
    }
}
