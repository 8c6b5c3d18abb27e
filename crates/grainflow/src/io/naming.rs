//! Names of numbered snapshot files.

/// `stem.NNNNNNNNN.extension`, the number zero-padded to nine digits so that the files of
/// one run sort in step order by name (ParaView and OVITO group such files into a
/// sequence, e.g. `dump.*.lammpstrj`).
///
/// ```
/// assert_eq!(grainflow::io::numbered_file_name("dump", 100, "lammpstrj"), "dump.000000100.lammpstrj");
/// ```
pub fn numbered_file_name(stem: &str, number: u64, extension: &str) -> String {
    format!("{stem}.{number:09}.{extension}")
}
