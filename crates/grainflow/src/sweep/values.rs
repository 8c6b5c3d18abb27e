//! TOML value helpers: replacing a dotted key in the base scenario, numbers of varied values.

/// Replaces the value at dotted `key` in `table`; on a missing step, the path up to it.
pub(super) fn set(
    table: &mut toml::Table,
    key: &str,
    value: toml::Value,
) -> std::result::Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let missing = |k: usize| parts[..=k].join(".");
    let mut here = table.get_mut(parts[0]).ok_or_else(|| missing(0))?;
    for (k, part) in parts.iter().enumerate().skip(1) {
        let next = match here {
            toml::Value::Table(t) => t.get_mut(*part),
            toml::Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        };
        here = next.ok_or_else(|| missing(k))?;
    }
    *here = coerce(here, value);
    Ok(())
}

/// `value` in the base's type where that is a number of the other kind (1 → 1.0, 2.0 → 2).
fn coerce(old: &toml::Value, value: toml::Value) -> toml::Value {
    match (old, &value) {
        (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
        (toml::Value::Integer(_), toml::Value::Float(f)) if f.fract() == 0.0 => {
            toml::Value::Integer(*f as i64)
        }
        _ => value,
    }
}

/// A varied value as a number (NaN for text, arrays and tables, which the table writes as
/// they are and plots cannot use as x).
pub(super) fn number(v: &toml::Value) -> f64 {
    match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Boolean(b) => f64::from(u8::from(*b)),
        _ => f64::NAN,
    }
}

pub(super) fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}
