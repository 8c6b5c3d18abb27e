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
pub fn parse<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    let deserializer = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(deserializer).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: message(text, &e),
    })
}

/// "line L, column C, in `key.path`: message" from a toml error and the path to it.
fn message(text: &str, e: &serde_path_to_error::Error<toml::de::Error>) -> String {
    let key = e.path().to_string();
    let message = e.inner().message().trim_end();
    let mut out = String::new();
    if let Some(span) = e.inner().span() {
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
    let Some(field) = message
        .strip_prefix("unknown field `")
        .and_then(|m| m.split('`').next())
    else {
        return element;
    };
    lines[h + 1..]
        .iter()
        .take_while(|(_, line)| !line.trim_start().starts_with('['))
        .find_map(|(at, line)| key_column(line, field).map(|c| at + c))
        .unwrap_or(element)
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
