//! The law of every pair of materials, per engine: `[[interactions]]` → the soft engine's
//! contact laws, `[hard]` + `[[hard.pairs]]` → the hard engine's collision operators.
//!
//! An entry naming a pair (`materials = [a, b]`) sets that pair's law, and a pair may be
//! named once. The default of every pair not named is the entry without `materials` (at
//! most one; the soft engine needs one unless every pair is named) or the `[hard]` operator
//! keys.

use super::schema::InteractionSpec;
use crate::contact::{ContactLaw, PairTable};
use crate::error::InvalidParameter;
use crate::hard::config::HardConfig;
use crate::hard::operator::Operator;
use crate::material::Material;

/// Index of the material called `name`, or an error naming `key`.
pub fn material_index(
    materials: &[Material],
    key: &str,
    name: &str,
) -> Result<u16, InvalidParameter> {
    materials
        .iter()
        .position(|m| m.name == name)
        .map(|i| i as u16)
        .ok_or_else(|| {
            let known: Vec<String> = materials.iter().map(|m| format!("`{}`", m.name)).collect();
            InvalidParameter::new(
                key,
                format!("\"{name}\""),
                format!(
                    "unknown material; the [[materials]] are {}",
                    known.join(", ")
                ),
            )
        })
}

/// The table of every pair of materials: `own(i, a, b)` for the pairs named by entry
/// `{key}[i]` (`materials` given, listed with its index), `default(a, b)` for the rest.
/// Error keys are full paths under `key`.
fn table<'a, L: Clone>(
    materials: &[Material],
    key: &str,
    named: impl IntoIterator<Item = (usize, &'a [String; 2])>,
    mut own: impl FnMut(usize, usize, usize) -> Result<L, InvalidParameter>,
    mut default: impl FnMut(usize, usize) -> Result<L, InvalidParameter>,
) -> Result<PairTable<L>, InvalidParameter> {
    let n = materials.len();
    let mut laws: Vec<Option<L>> = vec![None; n * n];
    for (i, [a, b]) in named {
        let key = format!("{key}[{i}]");
        let ia = material_index(materials, &format!("{key}.materials[0]"), a)? as usize;
        let ib = material_index(materials, &format!("{key}.materials[1]"), b)? as usize;
        if laws[ia * n + ib].is_some() {
            return Err(InvalidParameter::new(
                format!("{key}.materials"),
                format!("[\"{a}\", \"{b}\"]"),
                "this pair already has a law in an earlier entry",
            ));
        }
        let law = own(i, ia, ib)?;
        laws[ib * n + ia] = Some(law.clone());
        laws[ia * n + ib] = Some(law);
    }
    let mut table: Option<PairTable<L>> = None;
    for a in 0..n {
        for b in a..n {
            let law = match laws[a * n + b].take() {
                Some(law) => law,
                None => default(a, b)?,
            };
            table
                .get_or_insert_with(|| PairTable::uniform(n, law.clone()))
                .set(a as u16, b as u16, law);
        }
    }
    table.ok_or_else(|| InvalidParameter::new("materials", "[]", "at least one material is needed"))
}

/// The soft engine's contact laws from `[[interactions]]`; error keys are full paths
/// (`interactions[i]…`).
pub fn pair_table(
    materials: &[Material],
    interactions: &[InteractionSpec],
) -> Result<PairTable, InvalidParameter> {
    let mut defaults = interactions
        .iter()
        .enumerate()
        .filter(|(_, entry)| entry.materials.is_none());
    let default = defaults.next();
    if let (Some((first, _)), Some((i, _))) = (default, defaults.next()) {
        return Err(InvalidParameter::new(
            format!("interactions[{i}].materials"),
            "(missing)",
            format!(
                "only one default interaction is allowed; interactions[{first}] is one already"
            ),
        ));
    }
    let build = |i: usize, a: usize, b: usize| -> Result<ContactLaw, InvalidParameter> {
        interactions[i]
            .contact()
            .build(&materials[a], &materials[b])
            .map_err(|e| e.within(&format!("interactions[{i}]")))
    };
    let named = interactions
        .iter()
        .enumerate()
        .filter_map(|(i, entry)| entry.materials.as_ref().map(|m| (i, m)));
    table(materials, "interactions", named, build, |a, b| {
        match default {
        Some((i, _)) => build(i, a, b),
        None => Err(InvalidParameter::new(
            "interactions",
            format!("(none for [\"{}\", \"{}\"])", materials[a].name, materials[b].name),
            "every pair of materials needs a law: list the pair or add an entry without `materials` as the default",
        )),
    }
    })
}

/// The hard engine's collision operators: `[[hard.pairs]]` entries for their pairs, the
/// `[hard]` operator keys for the rest (ranges checked by [`HardConfig::validate`]); error
/// keys relative to `[hard]`.
pub fn operator_table(
    materials: &[Material],
    hard: &HardConfig,
) -> Result<PairTable<Operator>, InvalidParameter> {
    let named = hard.pairs.iter().map(|p| &p.materials).enumerate();
    table(
        materials,
        "pairs",
        named,
        |i, _, _| Ok(hard.pairs[i].over(hard).operator()),
        |_, _| Ok(hard.operator()),
    )
}
