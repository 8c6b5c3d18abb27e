//! `[[interactions]]` → the contact law of every pair of materials.
//!
//! An entry with `materials = [a, b]` sets the law of that pair; at most one entry without
//! `materials` is the default of every pair not listed. Every pair of declared materials
//! must end up with a law.

use super::schema::InteractionSpec;
use crate::contact::{ContactLaw, PairTable};
use crate::error::InvalidParameter;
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

/// Builds the pair table; error keys are full paths (`interactions[i]…`).
pub fn pair_table(
    materials: &[Material],
    interactions: &[InteractionSpec],
) -> Result<PairTable, InvalidParameter> {
    let n = materials.len();
    let mut laws: Vec<Option<ContactLaw>> = vec![None; n * n];
    let mut default: Option<(usize, &InteractionSpec)> = None;
    for (i, entry) in interactions.iter().enumerate() {
        let key = format!("interactions[{i}]");
        let Some([a, b]) = &entry.materials else {
            if let Some((first, _)) = default {
                return Err(InvalidParameter::new(
                    format!("{key}.materials"),
                    "(missing)",
                    format!("only one default interaction is allowed; interactions[{first}] is one already"),
                ));
            }
            default = Some((i, entry));
            continue;
        };
        let ia = material_index(materials, &format!("{key}.materials[0]"), a)? as usize;
        let ib = material_index(materials, &format!("{key}.materials[1]"), b)? as usize;
        if laws[ia * n + ib].is_some() {
            return Err(InvalidParameter::new(
                format!("{key}.materials"),
                format!("[\"{a}\", \"{b}\"]"),
                "this pair already has a law in an earlier entry",
            ));
        }
        let law = entry
            .contact()
            .build(&materials[ia], &materials[ib])
            .map_err(|e| e.within(&key))?;
        laws[ia * n + ib] = Some(law);
        laws[ib * n + ia] = Some(law);
    }
    let mut table: Option<PairTable> = None;
    for a in 0..n {
        for b in a..n {
            let law = match (laws[a * n + b], default) {
                (Some(law), _) => law,
                (None, Some((i, entry))) => entry
                    .contact()
                    .build(&materials[a], &materials[b])
                    .map_err(|e| e.within(&format!("interactions[{i}]")))?,
                (None, None) => {
                    return Err(InvalidParameter::new(
                        "interactions",
                        format!("(none for [\"{}\", \"{}\"])", materials[a].name, materials[b].name),
                        "every pair of materials needs a law: list the pair or add an entry without `materials` as the default",
                    ))
                }
            };
            table
                .get_or_insert_with(|| PairTable::uniform(n, law))
                .set(a as u16, b as u16, law);
        }
    }
    table.ok_or_else(|| InvalidParameter::new("materials", "[]", "at least one material is needed"))
}
