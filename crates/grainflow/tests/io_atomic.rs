//! Atomic file replacement.

use grainflow::io::{write_atomic, write_atomic_with};
use grainflow::Error;

mod common;
use common::names_in;

#[test]
fn replaces_content_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.txt");
    write_atomic(&path, b"first version, longer").unwrap();
    write_atomic(&path, b"second").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"second");
    assert_eq!(names_in(dir.path()), vec!["out.txt".to_string()]);
}

#[test]
fn streaming_writer_produces_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stream.txt");
    write_atomic_with(&path, |w| {
        for i in 0..1000 {
            writeln!(w, "{i}")?;
        }
        Ok(())
    })
    .unwrap();
    let expected: String = (0..1000).map(|i| format!("{i}\n")).collect();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), expected);
    assert_eq!(names_in(dir.path()), vec!["stream.txt".to_string()]);
}

#[test]
fn missing_directory_is_an_io_error_naming_the_target() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no-such-dir").join("out.txt");
    match write_atomic(&path, b"x") {
        Err(Error::Io { path: p, .. }) => assert_eq!(p, path),
        other => panic!("expected Error::Io, got {other:?}"),
    }
    let message = write_atomic(&path, b"x").unwrap_err().to_string();
    assert!(message.contains("out.txt"), "{message}");
}

#[test]
fn failing_writer_keeps_the_old_file_and_removes_the_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("keep.txt");
    write_atomic(&path, b"old").unwrap();
    let result = write_atomic_with(&path, |w| {
        w.write_all(b"partial new content")?;
        Err(std::io::Error::other("disk on fire"))
    });
    match result {
        Err(Error::Io { path: p, source }) => {
            assert_eq!(p, path);
            assert!(source.to_string().contains("disk on fire"));
        }
        other => panic!("expected Error::Io, got {other:?}"),
    }
    assert_eq!(std::fs::read(&path).unwrap(), b"old");
    assert_eq!(names_in(dir.path()), vec!["keep.txt".to_string()]);
}
