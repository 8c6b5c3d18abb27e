//! The one TOML loader behind scenario, sweep-study and collide-study files: a bad key names
//! its line, column and key path in every kind of file, and a huge line in a bad file is not
//! echoed back.

use grainflow::lab::Study as CollideStudy;
use grainflow::scenario::{Scenario, DEFAULT_SCENARIO};
use grainflow::sweep::Study as SweepStudy;
use grainflow::Error;
use std::path::Path;

const COLLIDE: &str = include_str!("../../../examples/collide/fig25-3_restitution.toml");
const SWEEP: &str = include_str!("../../../examples/studies/restitution.toml");

/// `examples/studies/restitution.toml` with `from` replaced by `to` (once).
fn sweep_with(from: &str, to: &str) -> String {
    assert!(SWEEP.contains(from), "{from}");
    SWEEP.replacen(from, to, 1)
}

/// The 1-based line of the first `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    1 + text[..text.find(needle).unwrap()].matches('\n').count()
}

/// The message of a parse error, after checking that it is one.
fn parse_message(result: grainflow::Result<impl std::fmt::Debug>) -> String {
    match result.expect_err("a bad file") {
        Error::Parse { message, .. } => message,
        other => panic!("expected Error::Parse, got {other}"),
    }
}

/// Parses `text` as a sweep study in `examples/studies/`, beside its base scenario.
fn sweep(text: &str) -> grainflow::Result<SweepStudy> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/studies");
    SweepStudy::parse(text, &dir.join("study.toml"))
}

#[test]
fn a_bad_key_in_a_collide_file_names_its_key_path_line_and_column() {
    let text = COLLIDE.replace("unloading_slope = 2.88e5", "unloading_slop = 2.88e5");
    let line = 1 + text[..text.find("unloading_slop").unwrap()]
        .matches('\n')
        .count();
    let message = parse_message(CollideStudy::parse(&text, Path::new("collide.toml")));
    assert!(
        message.starts_with(&format!("line {line}, column ")),
        "{message}"
    );
    assert!(message.contains("in `series[0].normal`"), "{message}");
    assert!(
        message.contains("unknown field `unloading_slop`"),
        "{message}"
    );
}

#[test]
fn a_bad_key_or_type_in_a_sweep_study_names_its_key_path_line_and_column() {
    let cases = [
        (
            "seires = 1",
            "column 1,",
            "in `plots[0].seires`: unknown field `seires`",
        ),
        (
            "series = 3",
            "column 10,",
            "in `plots[0].series`: a name or a list of names",
        ),
    ];
    for (bad, column, what) in cases {
        let text = sweep_with("y = [", &format!("{bad}\ny = ["));
        let line = line_of(&text, bad);
        let message = parse_message(sweep(&text));
        assert!(
            message.starts_with(&format!("line {line}, {column} {what}")),
            "{message}"
        );
    }
}

#[test]
fn a_megabyte_line_in_a_bad_file_gives_a_short_message() {
    let huge = "x".repeat(1 << 20);
    let collide = COLLIDE.replace(
        "title = \"Fig. 25-3",
        &format!("title = 3{huge}\"Fig. 25-3"),
    );
    let texts = [
        // A syntax error on the long line.
        (
            "collide",
            parse_message(CollideStudy::parse(&collide, Path::new("c.toml"))),
        ),
        // A mistyped value a megabyte long.
        (
            "collide",
            parse_message(CollideStudy::parse(
                &COLLIDE.replace("radius = 0.005", &format!("radius = \"{huge}\"")),
                Path::new("c.toml"),
            )),
        ),
        // An unknown key a megabyte long.
        (
            "sweep",
            parse_message(sweep(&sweep_with("y = [", &format!("{huge} = 1\ny = [")))),
        ),
        (
            "scenario",
            parse_message(Scenario::parse(
                &DEFAULT_SCENARIO.replacen("[run]", &format!("[run]\n{huge} = 1"), 1),
                Path::new("s.toml"),
            )),
        ),
    ];
    for (kind, message) in texts {
        let chars = message.chars().count();
        assert!(chars < 300, "{kind}: {chars} characters: {message:.400}");
        assert!(message.starts_with("line "), "{kind}: {message}");
    }
}
