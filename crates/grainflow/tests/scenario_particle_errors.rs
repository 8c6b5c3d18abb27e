//! Errors in the second and third `[[particles]]` sets name that set (`particles[1]`,
//! `particles[2]`) and the exact key inside it, for every key of every kind of set
//! (issue 10: "errors in `[[particles]]` stop at `particles[0]`", and type errors inside a
//! set named only the set).

use grainflow::scenario::Scenario;

const BASE: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 10
[domain]
lo = [0.0, 0.0, 0.0]
hi = [20.0, 20.0, 20.0]
periodic = [false, false, false]
wall_material = "g"
[[materials]]
name = "g"
density = 1.9
youngs_modulus = 1e5
poisson_ratio = 0.3
[[interactions]]
materials = ["g", "g"]
normal = { model = "hertz", restitution = 0.7 }
tangential = { model = "none" }
[[particles]]
kind = "list"
material = "g"
spheres = [ { pos = [2.0, 2.0, 2.0], diameter = 1.0 } ]
"#;

const REGION: &str = "{ lo = [5.0, 5.0, 5.0], hi = [10.0, 10.0, 10.0] }";
const VELOCITY: &str = r#"{ distribution = "gaussian", std = 0.1 }"#;

/// A good set of `kind` as (key, value) lines.
fn good(kind: &str) -> Vec<(&'static str, String)> {
    let v = |s: &str| s.to_string();
    match kind {
        "lattice" => vec![
            ("kind", v(r#""lattice""#)),
            ("lattice", v(r#""sc""#)),
            ("region", v(REGION)),
            ("spacing", v("2.0")),
            ("diameter", v("1.0")),
            ("material", v(r#""g""#)),
            ("velocity", v(VELOCITY)),
            ("fixed", v("false")),
        ],
        "random" => vec![
            ("kind", v(r#""random""#)),
            ("count", v("5")),
            ("region", v(REGION)),
            ("diameter", v("1.0")),
            ("material", v(r#""g""#)),
            ("velocity", v(VELOCITY)),
            ("fixed", v("false")),
        ],
        "list" => vec![
            ("kind", v(r#""list""#)),
            ("material", v(r#""g""#)),
            (
                "spheres",
                v("[ { pos = [10.0, 10.0, 10.0], diameter = 1.0, vel = [0.0, 0.0, 0.0] } ]"),
            ),
            ("fixed", v("false")),
        ],
        "lammps_data" => vec![
            ("kind", v(r#""lammps_data""#)),
            ("file", v(r#""good.data""#)),
            ("types", v(r#"["g"]"#)),
            ("fixed", v("false")),
            ("allow_overlaps", v("false")),
        ],
        "lammps_dump" => vec![
            ("kind", v(r#""lammps_dump""#)),
            ("file", v(r#""good.dump""#)),
            ("types", v(r#"["g"]"#)),
            ("timestep", v("0")),
            ("fixed", v("false")),
            ("allow_overlaps", v("false")),
        ],
        "csv" => vec![
            ("kind", v(r#""csv""#)),
            ("file", v(r#""good.csv""#)),
            ("material", v(r#""g""#)),
            ("fixed", v("false")),
            ("allow_overlaps", v("false")),
        ],
        _ => unreachable!(),
    }
}

/// The set of `kind` with `key` replaced by `value` (removed when `None`).
fn set(kind: &str, key: &str, value: Option<&str>) -> String {
    let mut lines = good(kind);
    match value {
        Some(value) => match lines.iter_mut().find(|(k, _)| *k == key) {
            Some(line) => line.1 = value.to_string(),
            None => lines.push((
                Box::leak(key.to_string().into_boxed_str()),
                value.to_string(),
            )),
        },
        None => lines.retain(|(k, _)| *k != key),
    }
    let body: Vec<String> = lines.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    format!("[[particles]]\n{}\n", body.join("\n"))
}

/// The files the good file sets read: one sphere at (10, 10, 10) in each.
fn write_good_files(dir: &std::path::Path) {
    let files = [
        (
            "good.data",
            "LAMMPS data\n\n1 atoms\n1 atom types\n\n0 20 xlo xhi\n0 20 ylo yhi\n0 20 zlo zhi\n\n\
             Atoms # sphere\n\n1 1 1.0 1.9 10 10 10\n",
        ),
        ("good.csv", "x,y,z,diameter\n10,10,10,1.0\n"),
        (
            "good.dump",
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n\
             0 20\n0 20\n0 20\nITEM: ATOMS id type x y z radius\n1 1 10 10 10 0.5\n",
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
}

/// The error of the scenario BASE + `sets`, read from a directory holding the data files.
fn error(sets: &[String]) -> String {
    let dir = tempfile::tempdir().unwrap();
    write_good_files(dir.path());
    let text = format!("{BASE}{}", sets.concat());
    let path = dir.path().join("case.toml");
    match Scenario::parse(&text, &path).and_then(|s| s.build()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// A good list set at the far corner, after the set under test.
fn last() -> String {
    "[[particles]]\nkind = \"list\"\nmaterial = \"g\"\nspheres = [ { pos = [18.0, 18.0, 18.0], diameter = 1.0 } ]\n".into()
}

/// Every (key, bad value, expected key path inside the set, expected words) of `kind`.
fn check(kind: &str, cases: &[(&str, Option<&str>, &str, &str)]) {
    for &(key, value, path, words) in cases {
        let e = error(&[set(kind, key, value), last()]);
        let want = format!("`particles[1]{path}`");
        assert!(
            e.contains(&want),
            "{kind}.{key} = {value:?}: wanted {want} in\n{e}"
        );
        assert!(
            e.contains(words),
            "{kind}.{key} = {value:?}: wanted {words:?} in\n{e}"
        );
        // The same set third, after a good one: `particles[2]`.
        let e = error(&[last(), set(kind, key, value)]);
        assert!(
            e.contains(&format!("`particles[2]{path}`")),
            "{kind}.{key} third: {e}"
        );
    }
}

#[test]
fn good_sets_of_every_kind_are_accepted() {
    for kind in [
        "lattice",
        "random",
        "list",
        "lammps_data",
        "lammps_dump",
        "csv",
    ] {
        let dir = tempfile::tempdir().unwrap();
        write_good_files(dir.path());
        let text = format!(
            "{BASE}{}{}",
            set(kind, "kind", None).replace(
                "[[particles]]\n",
                &format!("[[particles]]\nkind = \"{kind}\"\n")
            ),
            last()
        );
        let path = dir.path().join("case.toml");
        Scenario::parse(&text, &path)
            .and_then(|s| s.build())
            .unwrap_or_else(|e| panic!("{kind}: {e}"));
    }
}

#[test]
fn lattice_set_errors_name_the_set_and_key() {
    check(
        "lattice",
        &[
            ("lattice", Some(r#""bogus""#), ".lattice", "unknown variant"),
            (
                "region",
                Some("{ lo = [5.0, 5.0, 5.0], hi = [1.0, 10.0, 10.0] }"),
                ".region",
                "hi above lo",
            ),
            (
                "region",
                Some("{ lo = [5.0, 5.0], hi = [10.0, 10.0, 10.0] }"),
                ".region.lo",
                "invalid length 2",
            ),
            ("spacing", Some("-2.0"), ".spacing", "> 0"),
            ("spacing", Some(r#""x""#), ".spacing", "invalid type"),
            ("diameter", Some("-1.0"), ".diameter", "> 0"),
            ("diameter", Some("5.0"), ".spacing", "overlap"),
            (
                "material",
                Some(r#""nope""#),
                ".material",
                "unknown material",
            ),
            (
                "velocity",
                Some(r#"{ distribution = "gaussian", std = -0.1 }"#),
                ".velocity.std",
                "≥ 0",
            ),
            (
                "velocity",
                Some(r#"{ distribution = "bogus" }"#),
                ".velocity.distribution",
                "unknown variant",
            ),
            ("fixed", Some(r#""yes""#), ".fixed", "expected a boolean"),
            ("extra", Some("1"), ".extra", "unknown field `extra`"),
            ("diameter", None, "", "missing field `diameter`"),
        ],
    );
}

#[test]
fn random_set_errors_name_the_set_and_key() {
    check(
        "random",
        &[
            ("count", Some("0"), ".count", "≥ 1"),
            ("count", Some("-3"), ".count", "u64"),
            (
                "region",
                Some("{ lo = [5.0, 5.0, 5.0], hi = [30.0, 10.0, 10.0] }"),
                ".region",
                "inside the box",
            ),
            ("diameter", Some("-1.0"), ".diameter", "> 0"),
            (
                "diameter",
                Some(r#"{ distribution = "uniform", min = 2.0, max = 1.0 }"#),
                ".diameter.max",
                "≥ `min`",
            ),
            (
                "material",
                Some(r#""nope""#),
                ".material",
                "unknown material",
            ),
            (
                "velocity",
                Some(r#"{ distribution = "gaussian", std = -0.1 }"#),
                ".velocity.std",
                "≥ 0",
            ),
            ("fixed", Some("1"), ".fixed", "expected a boolean"),
            ("extra", Some("1"), ".extra", "unknown field `extra`"),
            ("count", None, "", "missing field `count`"),
        ],
    );
}

#[test]
fn list_set_errors_name_the_set_sphere_and_key() {
    check(
        "list",
        &[
            ("material", Some(r#""nope""#), ".material", "unknown material"),
            ("spheres", Some("[ { pos = [10.0, 10.0, 10.0], diameter = 1.0 }, { pos = [10.0, 10.0], diameter = 1.0 } ]"), ".spheres[1].pos", "invalid length 2"),
            ("spheres", Some("[ { pos = [10.0, 10.0, 10.0], diameter = -1.0 } ]"), ".spheres[0].diameter", "> 0"),
            ("spheres", Some(r#"[ { pos = [10.0, 10.0, 10.0], diameter = 1.0, vel = "x" } ]"#), ".spheres[0].vel", "invalid type"),
            ("spheres", Some("[ { pos = [10.0, 10.0, 10.0], diameter = 1.0 }, { pos = [10.0, 10.0, 10.2], diameter = 1.0 } ]"), ".spheres[1].pos", "overlaps"),
            ("spheres", Some("[ { pos = [10.0, 10.0, 10.0], diameter = 1.0, extra = 1 } ]"), ".spheres[0].extra", "unknown field `extra`"),
            ("fixed", Some(r#""no""#), ".fixed", "expected a boolean"),
            ("spheres", None, "", "missing field `spheres`"),
        ],
    );
}

#[test]
fn file_set_errors_name_the_set_and_key() {
    check(
        "lammps_data",
        &[
            ("file", Some(r#""missing.data""#), ".file", "cannot be read"),
            (
                "types",
                Some(r#"["nope"]"#),
                ".types[0]",
                "unknown material",
            ),
            ("types", Some("[]"), ".types", "name the material"),
            ("fixed", Some("2"), ".fixed", "expected a boolean"),
            (
                "allow_overlaps",
                Some(r#""x""#),
                ".allow_overlaps",
                "expected a boolean",
            ),
            ("extra", Some("1"), ".extra", "unknown field `extra`"),
            ("file", None, "", "missing field `file`"),
        ],
    );
    check(
        "lammps_dump",
        &[
            ("file", Some(r#""missing.dump""#), ".file", "cannot be read"),
            (
                "types",
                Some(r#"["nope"]"#),
                ".types[0]",
                "unknown material",
            ),
            ("types", Some("[]"), ".types", "name the material"),
            ("timestep", Some("5"), ".file", "no frame of time step 5"),
            ("timestep", Some("-1"), ".timestep", "invalid value"),
            ("extra", Some("1"), ".extra", "unknown field `extra`"),
        ],
    );
    check(
        "csv",
        &[
            ("file", Some(r#""missing.csv""#), ".file", "cannot be read"),
            (
                "material",
                Some(r#""nope""#),
                ".material",
                "unknown material",
            ),
            ("fixed", Some("2"), ".fixed", "expected a boolean"),
            (
                "allow_overlaps",
                Some(r#""x""#),
                ".allow_overlaps",
                "expected a boolean",
            ),
            ("extra", Some("1"), ".extra", "unknown field `extra`"),
            ("kind", Some(r#""nope""#), ".kind", "unknown variant `nope`"),
        ],
    );
}

#[test]
fn several_bad_sets_report_the_first_and_then_the_next() {
    let bad1 = set("lattice", "fixed", Some(r#""yes""#));
    let bad2 = set("random", "count", Some("0"));
    let e = error(&[bad1.clone(), bad2.clone()]);
    assert!(e.contains("`particles[1].fixed`"), "{e}");
    let e = error(&[set("lattice", "fixed", None), bad2]);
    assert!(e.contains("`particles[2].count`"), "{e}");
}

#[test]
fn a_type_error_inside_a_set_points_at_its_line() {
    let text_line = |e: &str| -> usize {
        let at = e.find("line ").expect("a line number") + 5;
        e[at..].split(',').next().unwrap().parse().unwrap()
    };
    let e = error(&[last(), set("list", "fixed", Some(r#""no""#))]);
    let text = format!("{BASE}{}{}", last(), set("list", "fixed", Some(r#""no""#)));
    let want = text
        .lines()
        .position(|l| l.starts_with("fixed = \"no\""))
        .unwrap()
        + 1;
    assert_eq!(text_line(&e), want, "{e}");
}
