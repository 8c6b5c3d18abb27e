//! The one TOML loader of scenario files, sweep studies and laboratory (collide) studies.
//!
//! [`parse`] deserializes a file into its typed spec and reports an unknown key, a wrong
//! type or a syntax error as [`Error::Parse`] with the line, column and key path, e.g.
//! "line 12, column 54, in `interactions[0].tangential`: unknown field `frction`, …".
//! A message never repeats more than [`EXCERPT_CHARS`] characters of the input: a key path
//! and every quoted excerpt of the file (an unknown name, a mistyped value) is cut short.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use std::path::Path;

/// The longest piece of the input (a key path, a quoted value) an error message repeats.
pub const EXCERPT_CHARS: usize = 64;

/// Reads the file at `path` as text.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// Reads and parses the file at `path` (see [`parse`]).
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T> {
    parse(&read_text(path)?, path)
}

/// Parses `text` into `T`, reporting errors against `path` as [`Error::Parse`] with the
/// line, column and key path where the parser knows them.
///
/// A file that parses is then checked as a whole (see [`check_values`]): no non-finite
/// number (except where infinity is a documented setting, [`INFINITY_ALLOWED`]) and no
/// fixed-length array with extra elements ([`FIXED_LENGTHS`]).
pub fn parse<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    let deserializer = toml::Deserializer::new(text);
    let typed = serde_path_to_error::deserialize(deserializer).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: message(text, &e),
    })?;
    if let Ok(table) = text.parse::<toml::Table>() {
        check_values(&table, "").map_err(|message| Error::Parse {
            path: path.to_path_buf(),
            message,
        })?;
    }
    Ok(typed)
}

/// Keys whose array has a fixed length (vectors, material pairs, the `[angle, beta0]`
/// points of a table, named `key[]`): the typed parser would ignore extra elements.
pub const FIXED_LENGTHS: [(&str, usize); 9] = [
    ("lo", 3),
    ("hi", 3),
    ("periodic", 3),
    ("gravity", 3),
    ("pos", 3),
    ("vel", 3),
    ("omega", 3),
    ("materials", 2),
    ("beta0_table[]", 2),
];

/// Keys where infinity is a documented value (`hard.alarm_ratio = inf` switches the alarm off).
pub const INFINITY_ALLOWED: [&str; 1] = ["alarm_ratio"];

/// Checks every value of `table` (at key path `prefix`): numbers finite, fixed-length arrays
/// ([`FIXED_LENGTHS`]) as long as they must be. The message names the key path.
pub fn check_values(table: &toml::Table, prefix: &str) -> std::result::Result<(), String> {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        check_value(value, key, &path)?;
    }
    Ok(())
}

fn check_value(value: &toml::Value, key: &str, path: &str) -> std::result::Result<(), String> {
    use toml::Value;
    match value {
        Value::Float(x) if !(x.is_finite() || INFINITY_ALLOWED.contains(&key) && *x > 0.0) => {
            Err(format!(
                "in `{}`: {x} is not a finite number; every number must be finite",
                excerpt(path)
            ))
        }
        Value::Table(t) => check_values(t, path),
        Value::Array(items) => {
            // An array of tables (`[[materials]]`) is a list, whatever its key.
            let tables = items.iter().any(toml::Value::is_table);
            let fixed = FIXED_LENGTHS.iter().find(|(k, _)| *k == key && !tables);
            if let Some((_, n)) = fixed.filter(|(_, n)| items.len() != *n) {
                return Err(format!(
                    "in `{}`: {} elements, where exactly {n} are needed",
                    excerpt(path),
                    items.len()
                ));
            }
            let inner = format!("{key}[]");
            for (k, item) in items.iter().enumerate() {
                check_value(item, &inner, &format!("{path}[{k}]"))?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// "line L, column C, in `key.path`: message" from a toml error and the path to it.
fn message(text: &str, e: &serde_path_to_error::Error<toml::de::Error>) -> String {
    let mut key = e.path().to_string();
    let mut message = e.inner().message().trim_end();
    if message.is_empty() {
        message = "a value is missing here (is the file cut short?)";
    }
    // A table read in two passes (a `[[particles]]` set) reports the path inside it as
    // "in `sub.path`: …": append it to the table's own path.
    if let Some((sub, rest)) = message
        .strip_prefix("in `")
        .and_then(|m| m.split_once("`: "))
    {
        key = format!("{key}.{sub}");
        message = rest;
    }
    let mut out = String::new();
    if let Some(span) = e.inner().span() {
        if key == "." {
            // The lexer (an integer too large, a bad number) knows no key: name the one
            // written on the line, under the nearest table header.
            if let Some(written) = key_at(text, span.start.min(text.len())) {
                key = written;
            }
        }
        let start = refine_start(text, span.start.min(text.len()), &key, message);
        let before = &text[..start];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        out.push_str(&format!("line {line}, column {column}"));
    }
    if key != "." {
        if !out.is_empty() {
            out.push_str(", ");
        }
        out.push_str(&format!("in `{}`", excerpt(&key)));
    }
    if !out.is_empty() {
        out.push_str(": ");
    }
    out.push_str(&shorten_quoted(message));
    out
}

/// A better place for an error inside an array of tables whose parts serde buffered
/// (tagged enums such as `[[particles]]`): toml then points at the first `[[name]]` header;
/// move to the header of element k, and to the unknown key itself when the message names it.
fn refine_start(text: &str, start: usize, key: &str, message: &str) -> usize {
    let Some((name, rest)) = key.split_once('[') else {
        return start;
    };
    let Some(k) = rest.split(']').next().and_then(|k| k.parse::<usize>().ok()) else {
        return start;
    };
    if !text[start..].starts_with("[[") {
        return start;
    }
    let mut offset = 0;
    let lines: Vec<(usize, &str)> = text
        .split_inclusive('\n')
        .map(|line| {
            offset += line.len();
            (offset - line.len(), line)
        })
        .collect();
    let header = format!("[[{name}]]");
    let Some(h) = (0..lines.len())
        .filter(|&i| lines[i].1.trim() == header)
        .nth(k)
    else {
        return start;
    };
    let element = lines[h].0;
    // The key to point at: an unknown one the message names, else the first key of the
    // path inside the element (`spheres` of `particles[1].spheres[0].pos`).
    let inside = rest
        .split_once("].")
        .map(|(_, sub)| sub.split(['.', '[']).next().unwrap_or(sub));
    let unknown = message
        .strip_prefix("unknown field `")
        .and_then(|m| m.split('`').next());
    let Some(field) = unknown.or(inside) else {
        return element;
    };
    lines[h + 1..]
        .iter()
        .take_while(|(_, line)| !line.trim_start().starts_with('['))
        .find_map(|(at, line)| {
            let c = key_column(line, field)?;
            // An unknown key is the culprit; otherwise its value is.
            let value = match unknown {
                Some(_) => 0,
                None => {
                    let eq = c + line[c..].find('=')? + 1;
                    eq + line[eq..].len() - line[eq..].trim_start().len() - c
                }
            };
            Some(at + c + value)
        })
        .unwrap_or(element)
}

/// The key path written at byte `at` of `text`: the `key =` of its line, under the
/// nearest `[table]` or `[[array]]` header above (an array element named `name[k]`).
fn key_at(text: &str, at: usize) -> Option<String> {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[line_start..];
    let line = &line[..line.find('\n').unwrap_or(line.len())];
    let (name, _) = line.split_once('=')?;
    let name = name.trim();
    if name.is_empty() || name.starts_with('[') || name.starts_with('#') {
        return None;
    }
    let mut header: Option<String> = None;
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    for l in text[..line_start].lines() {
        let l = l.trim();
        if let Some(h) = l.strip_prefix("[[").and_then(|h| h.split("]]").next()) {
            let h = h.trim().to_string();
            let k = counts.entry(h.clone()).or_insert(0);
            header = Some(format!("{h}[{k}]"));
            *k += 1;
        } else if let Some(h) = l.strip_prefix('[').and_then(|h| h.split(']').next()) {
            header = Some(h.trim().to_string());
        }
    }
    Some(match header {
        Some(h) => format!("{h}.{name}"),
        None => name.to_string(),
    })
}

/// Byte offset in `line` of `field` written as a key (`field =`), if it is.
fn key_column(line: &str, field: &str) -> Option<usize> {
    line.match_indices(field).map(|(i, _)| i).find(|&i| {
        let before = line[..i].chars().next_back();
        let starts_key = !matches!(before, Some(c) if c.is_alphanumeric() || c == '_');
        starts_key && line[i + field.len()..].trim_start().starts_with('=')
    })
}

/// `s` cut to [`EXCERPT_CHARS`] characters, the cut marked with "…".
fn excerpt(s: &str) -> String {
    match s.char_indices().nth(EXCERPT_CHARS) {
        Some((end, _)) => format!("{}…", &s[..end]),
        None => s.to_string(),
    }
}

/// `message` with every excerpt of the input it quotes (between backticks or double quotes)
/// cut to [`EXCERPT_CHARS`] characters; an excerpt left open runs to the end.
fn shorten_quoted(message: &str) -> String {
    let mut out = String::new();
    let mut rest = message;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest[open..].chars().next().expect("found a quote");
        let (before, after) = rest.split_at(open + 1);
        out.push_str(before);
        let close = after.find(quote).unwrap_or(after.len());
        out.push_str(&excerpt(&after[..close]));
        out.push_str(&after[close..(close + 1).min(after.len())]);
        rest = &after[(close + 1).min(after.len())..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_excerpts_are_cut_and_the_rest_kept() {
        let long = "x".repeat(1000);
        let m = shorten_quoted(&format!("invalid type: string \"{long}\", expected f64"));
        assert!(m.starts_with("invalid type: string \"xxx"), "{m}");
        assert!(m.ends_with("x…\", expected f64"), "{m}");
        assert_eq!(
            shorten_quoted("unknown field `a`, expected `b`"),
            "unknown field `a`, expected `b`"
        );
    }
}
