//! Every file the project reads (character, gait, scenario), mutated systematically: every
//! number made NaN, infinite or huge, every value given the wrong type, an unknown key added
//! to every table, every key removed, sizes and masses zero or negative; plus huge, endless and
//! non-UTF-8 files. Each gives an error naming the file, the key and the problem (never a
//! panic), and the command line exits 2.

use std::path::{Path, PathBuf};

use scenario::Scenario;
use simbicon::{Character, ControlMode, Controller, Gait, LoadError};
use toml::{Table, Value};

const CHARACTER: &str = include_str!("../../crates/simbicon/data/characters/biped7.toml");
const GAIT: &str = include_str!("../../crates/simbicon/data/gaits/walk.toml");
const STAND: &str = include_str!("../../crates/simbicon/data/gaits/stand.toml");

/// A scenario touching every section: pushes, balls, commands, terrain, step settings.
const SCENARIO: &str = r#"
duration = 2.0
character = "biped7"
gait = "walk"
time_step = 0.004166666666666667
substeps = 2
control = "servo"
initial_speed = 0.3
start_x = 0.0
seed = 3
sample_interval = 0.1

[terrain]
kind = "stairs"
start = 2.0
rise = 0.1
run = 0.3
count = 4
friction = 1.0

[[push]]
time = 0.5
delay = 0.1
state = 0
force = [100.0, 0.0]
duration = 0.1
body = "torso"
point = [0.0, 0.1]

[[ball]]
time = 0.8
radius = 0.1
mass = 2.0
offset = [1.5, 0.3]
velocity = [-8.0, 0.0]

[[command]]
time = 1.0
speed = 0.5
gait = "walk"
"#;

/// Which file kind a mutation is loaded as.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Character,
    Gait,
    /// The standing gait: double support, an approach gait.
    Stand,
    Scenario,
}

const FILE: &str = "hostile.toml";

fn load(kind: Kind, text: &str) -> Result<(), LoadError> {
    match kind {
        Kind::Character => Character::from_toml(FILE, text).map(drop),
        // A gait names the joints it drives by role; they are checked against the character
        // it is bound to, as every use of a gait does.
        Kind::Gait | Kind::Stand => {
            let gait = Gait::from_toml(FILE, text)?;
            let biped = Character::builtin("biped7").expect("biped7");
            Controller::new(&biped, gait, ControlMode::Servo).map(drop)
        }
        Kind::Scenario => Scenario::from_toml(FILE, text, Path::new(".")).map(drop),
    }
}

fn base(kind: Kind) -> Table {
    let text = match kind {
        Kind::Character => CHARACTER,
        Kind::Gait => GAIT,
        Kind::Stand => STAND,
        Kind::Scenario => SCENARIO,
    };
    let table: Table = text.parse().expect("base file is TOML");
    load(kind, text).expect("base file loads");
    table
}

/// Every node of a TOML tree (tables, lists, values) with its key path in the errors' notation
/// (`links[0].mass`; the root's path is empty).
fn nodes(prefix: &str, value: &Value, out: &mut Vec<(String, Value)>) {
    out.push((prefix.to_string(), value.clone()));
    match value {
        Value::Table(t) => {
            for (k, v) in t {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                nodes(&path, v, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                nodes(&format!("{prefix}[{i}]"), v, out);
            }
        }
        _ => {}
    }
}

/// Every leaf (a value that is neither table nor list) with its path.
fn leaves(table: &Table) -> Vec<(String, Value)> {
    let mut all = Vec::new();
    nodes("", &Value::Table(table.clone()), &mut all);
    all.retain(|(_, v)| !matches!(v, Value::Table(_) | Value::Array(_)));
    all
}

/// The path of every table, the root's (empty) first.
fn tables(table: &Table) -> Vec<String> {
    let mut all = Vec::new();
    nodes("", &Value::Table(table.clone()), &mut all);
    all.into_iter()
        .filter(|(_, v)| matches!(v, Value::Table(_)))
        .map(|(p, _)| p)
        .collect()
}

/// Splits `links[0].shape.half_extents[1]` into steps.
fn steps(path: &str) -> Vec<Step> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(open) = rest.find('[') {
            out.push(Step::Key(rest[..open].to_string()));
            rest = &rest[open..];
            while let Some(close) = rest.find(']') {
                out.push(Step::Index(rest[1..close].parse().expect("index")));
                rest = &rest[close + 1..];
            }
        } else {
            out.push(Step::Key(rest.to_string()));
        }
    }
    out
}

enum Step {
    Key(String),
    Index(usize),
}

fn at<'a>(root: &'a mut Value, path: &str) -> &'a mut Value {
    let mut v = root;
    for step in steps(path) {
        v = match step {
            Step::Key(k) => v.get_mut(&k).expect("key exists"),
            Step::Index(i) => v.get_mut(i).expect("index exists"),
        };
    }
    v
}

/// `table` with the value at `path` replaced.
fn with(table: &Table, path: &str, value: Value) -> String {
    let mut root = Value::Table(table.clone());
    *at(&mut root, path) = value;
    toml::to_string(&root).expect("serialises")
}

/// `table` without the key at `path` (a table entry; array elements are left alone).
fn without(table: &Table, path: &str) -> Option<String> {
    let (parent, last) = match path.rsplit_once('.') {
        Some((p, l)) => (p, l),
        None => ("", path),
    };
    if last.ends_with(']') {
        return None;
    }
    let mut root = Value::Table(table.clone());
    let holder = if parent.is_empty() {
        &mut root
    } else {
        at(&mut root, parent)
    };
    holder.as_table_mut()?.remove(last);
    Some(toml::to_string(&root).expect("serialises"))
}

/// Whether the error is about `path` (or a part of it, or something inside it) and names the
/// file.
fn names(e: &LoadError, path: &str) -> bool {
    let shown = e.to_string();
    let related = path.starts_with(&e.key) || e.key.starts_with(path);
    shown.contains(FILE) && !e.key.is_empty() && !e.message.is_empty() && related
}

fn expect_error(kind: Kind, text: &str, path: &str, what: &str) {
    match load(kind, text) {
        Ok(()) => panic!("{kind:?}: {what} at {path} was accepted:\n{text}"),
        Err(e) => assert!(
            names(&e, path),
            "{kind:?}: {what} at {path}: the error does not name file and key: {e}"
        ),
    }
}

const KINDS: [Kind; 4] = [Kind::Character, Kind::Gait, Kind::Stand, Kind::Scenario];

#[test]
fn every_number_nan_infinite_or_huge_is_rejected_by_key() {
    for kind in KINDS {
        let table = base(kind);
        let all = leaves(&table);
        let numbers: Vec<_> = all
            .iter()
            .filter(|(_, v)| matches!(v, Value::Float(_)))
            .collect();
        assert!(numbers.len() >= 8, "{kind:?} has numbers to mutate");
        for (path, _) in numbers {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e12, -1e12] {
                let text = with(&table, path, Value::Float(bad));
                expect_error(kind, &text, path, &format!("the number {bad}"));
            }
        }
    }
}

#[test]
fn every_value_of_the_wrong_type_is_rejected_by_key() {
    for kind in KINDS {
        let table = base(kind);
        for (path, v) in &leaves(&table) {
            let wrong = match v {
                Value::String(_) => Value::Float(1.5),
                _ => Value::String("x".into()),
            };
            let text = with(&table, path, wrong);
            expect_error(kind, &text, path, "a value of the wrong type");
        }
        // A number where a table or list belongs.
        for path in tables(&table).iter().filter(|p| !p.is_empty()) {
            let text = with(&table, path, Value::Integer(7));
            expect_error(kind, &text, path, "a number instead of a table");
        }
    }
}

#[test]
fn an_unknown_key_in_any_table_is_rejected_by_key() {
    for kind in KINDS {
        let table = base(kind);
        for path in tables(&table) {
            let mut root = Value::Table(table.clone());
            let holder = if path.is_empty() {
                &mut root
            } else {
                at(&mut root, &path)
            };
            holder
                .as_table_mut()
                .expect("table")
                .insert("bogus_key".into(), Value::Float(1.0));
            let text = toml::to_string(&root).expect("serialises");
            let key = if path.is_empty() {
                "bogus_key".to_string()
            } else {
                format!("{path}.bogus_key")
            };
            expect_error(kind, &text, &key, "an unknown key");
        }
    }
}

#[test]
fn removing_any_key_gives_a_result_or_an_error_about_it() {
    let required = [
        (Kind::Character, "links[0].mass"),
        (Kind::Character, "feet"),
        (Kind::Character, "root"),
        (Kind::Character, "links[1].joint"),
        (Kind::Gait, "states"),
        (Kind::Scenario, "duration"),
        (Kind::Scenario, "character"),
        (Kind::Scenario, "push[0].force"),
        (Kind::Scenario, "ball[0].radius"),
        (Kind::Scenario, "terrain.rise"),
    ];
    for kind in KINDS {
        let table = base(kind);
        let mut paths: Vec<String> = leaves(&table).into_iter().map(|(p, _)| p).collect();
        paths.extend(tables(&table));
        for path in paths.iter().filter(|p| !p.is_empty()) {
            let Some(text) = without(&table, path) else {
                continue;
            };
            match load(kind, &text) {
                Ok(()) => assert!(
                    !required.iter().any(|(k, p)| p == path && k_eq(*k, kind)),
                    "{kind:?}: {path} is required but its removal was accepted"
                ),
                // A missing key is reported at the key, or at what needs it.
                Err(e) => assert!(
                    e.to_string().contains(FILE) && !e.key.is_empty() && !e.message.is_empty(),
                    "{kind:?}: removing {path}: {e}"
                ),
            }
        }
    }
}

fn k_eq(a: Kind, b: Kind) -> bool {
    std::mem::discriminant(&a) == std::mem::discriminant(&b)
}

#[test]
fn zero_and_negative_sizes_masses_and_durations_are_rejected_by_key() {
    let positive = [
        (Kind::Character, "links[0].mass"),
        (Kind::Character, "links[0].shape.half_extents[0]"),
        (Kind::Character, "links[3].shape.half_extents[1]"),
        (Kind::Character, "links[1].shape.radius"),
        (Kind::Gait, "states[0].duration"),
        (Kind::Scenario, "duration"),
        (Kind::Scenario, "time_step"),
        (Kind::Scenario, "sample_interval"),
        (Kind::Scenario, "push[0].duration"),
        (Kind::Scenario, "ball[0].radius"),
        (Kind::Scenario, "ball[0].mass"),
        (Kind::Scenario, "terrain.run"),
    ];
    for (kind, path) in positive {
        let table = base(kind);
        for bad in [0.0, -1.0] {
            let text = with(&table, path, Value::Float(bad));
            expect_error(kind, &text, path, &format!("the value {bad}"));
        }
    }
    let non_negative = [
        (Kind::Character, "links[1].joint.kp"),
        (Kind::Character, "links[1].joint.max_torque"),
        (Kind::Scenario, "push[0].time"),
        (Kind::Scenario, "terrain.friction"),
    ];
    for (kind, path) in non_negative {
        let text = with(&base(kind), path, Value::Float(-1.0));
        expect_error(kind, &text, path, "a negative value");
    }
    let integers = [
        (Kind::Scenario, "substeps", 0),
        (Kind::Scenario, "substeps", 1_000_000),
        (Kind::Scenario, "seed", -1),
        (Kind::Scenario, "push[0].state", 99),
        (Kind::Scenario, "terrain.count", -3),
        (Kind::Scenario, "terrain.count", i64::MAX),
    ];
    for (kind, path, bad) in integers {
        let text = with(&base(kind), path, Value::Integer(bad));
        expect_error(kind, &text, path, &format!("the integer {bad}"));
    }
}

#[test]
fn a_parent_that_does_not_exist_a_cycle_and_no_feet_are_rejected() {
    let table = base(Kind::Character);
    let text = with(&table, "links[1].parent", Value::String("nobody".into()));
    expect_error(
        Kind::Character,
        &text,
        "links[1].parent",
        "an unknown parent",
    );
    // Make the root's first child the parent of the root's parent chain: pelvis -> thigh ->
    // pelvis.
    let mut root = Value::Table(table.clone());
    let first_child = at(&mut root, "links[1].name")
        .as_str()
        .expect("name")
        .to_string();
    let root_name = at(&mut root, "root").as_str().expect("root").to_string();
    *at(&mut root, "root") = Value::String(first_child.clone());
    let links = at(&mut root, "links").as_array_mut().expect("links");
    for l in links.iter_mut() {
        let t = l.as_table_mut().expect("link");
        if t.get("name").and_then(Value::as_str) == Some(root_name.as_str()) {
            t.insert("parent".into(), Value::String(first_child.clone()));
        }
    }
    let text = toml::to_string(&root).expect("serialises");
    let e = Character::from_toml(FILE, &text).expect_err("a cycle");
    assert!(e.to_string().contains(FILE) && !e.key.is_empty(), "{e}");
    let text = with(&table, "feet", Value::Array(vec![]));
    expect_error(Kind::Character, &text, "feet", "no feet");
}

fn temp_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biped2d-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    dir
}

fn biped2d(args: &[&str]) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_biped2d"))
        .args(args)
        .output()
        .expect("runs biped2d");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_100_mb_file_is_refused_unread() {
    let path = temp_dir().join("huge.toml");
    let file = std::fs::File::create(&path).expect("create");
    file.set_len(100 * 1024 * 1024).expect("sparse 100 MB");
    drop(file);
    for result in [
        Scenario::from_file(&path).map(drop),
        Character::from_file(&path).map(drop),
        Gait::from_file(&path).map(drop),
    ] {
        let e = result.expect_err("refused");
        assert!(e.to_string().contains("huge.toml"), "{e}");
        assert!(e.message.contains("limit"), "{e}");
    }
    let (code, err) = biped2d(&["simulate", path.to_str().expect("path")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("huge.toml") && err.contains("limit"), "{err}");
    std::fs::remove_file(&path).ok();
}

/// Regression: a file reporting no length (a device or a pipe) used to be read to its end,
/// which for /dev/zero never comes.
#[cfg(unix)]
#[test]
fn a_device_file_that_never_ends_is_refused() {
    let e = Scenario::from_file(Path::new("/dev/zero")).expect_err("refused");
    assert!(e.message.contains("limit"), "{e}");
    let (code, err) = biped2d(&["simulate", "/dev/zero"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn non_utf8_and_binary_files_are_errors_and_the_cli_exits_2() {
    let dir = temp_dir();
    let cases: [(&str, &[u8]); 3] = [
        ("latin1.toml", b"duration = 1.0\ncharacter = \"b\xe9ped\"\n"),
        ("binary.toml", &[0u8, 159, 146, 150, 255, 0, 1, 2]),
        ("empty.toml", b""),
    ];
    for (name, bytes) in cases {
        let path = dir.join(name);
        std::fs::write(&path, bytes).expect("write");
        let e = Scenario::from_file(&path).expect_err("refused");
        assert!(e.to_string().contains(name), "{e}");
        let (code, err) = biped2d(&["simulate", path.to_str().expect("path")]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name), "{name}: {err}");
    }
}

#[test]
fn a_scenario_naming_a_malformed_character_or_gait_names_both_files() {
    let dir = temp_dir();
    let character = with(
        &base(Kind::Character),
        "links[0].mass",
        Value::Float(f64::NAN),
    );
    std::fs::write(dir.join("bad_character.toml"), character).expect("write");
    let gait = with(&base(Kind::Gait), "states[0].duration", Value::Float(-1.0));
    std::fs::write(dir.join("bad_gait.toml"), gait).expect("write");
    for (name, text, inner) in [
        (
            "uses_bad_character.toml",
            "duration = 1.0\ncharacter = \"bad_character.toml\"\ngait = \"walk\"\n",
            "links[0].mass",
        ),
        (
            "uses_bad_gait.toml",
            "duration = 1.0\ncharacter = \"biped7\"\ngait = \"bad_gait.toml\"\n",
            "states[0].duration",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).expect("write");
        let (code, err) = biped2d(&["simulate", path.to_str().expect("path")]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(name) && err.contains(inner), "{err}");
    }
}

/// Regression: a TOML syntax error (here a duplicate key) said only "duplicate key", with no
/// key and no place; it now gives the line and column.
#[test]
fn a_syntax_error_says_where_it_is() {
    let text = "duration = 1.0\ncharacter = \"biped7\"\ngait = \"walk\"\nduration = 2.0\n";
    let e = Scenario::from_toml(FILE, text, Path::new(".")).expect_err("duplicate key");
    assert!(e.to_string().contains(FILE), "{e}");
    assert!(e.message.contains("line 4"), "{e}");
}

#[test]
fn a_reader_that_closes_the_output_early_ends_the_command_quietly() {
    // `biped2d simulate --json ... | head -c 100`: the pipe is closed before the report is
    // written; the command must end quietly, not panic.
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/walk_biped7.toml");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_biped2d"))
        .args(["simulate", "--json", scenario])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("runs biped2d");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}
