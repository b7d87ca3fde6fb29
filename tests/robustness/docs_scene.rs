//! docs/scene.md and the parser agree: every default the tables give parses and equals the
//! code's default, every ```ron block parses and validates, and every scene field has a row.

use loess_dem::scene::{Scene, Sweep, validate};
use serde_json::Value;
use std::path::Path;

/// One table row: the section's RON path (outermost first), the field and its default cell.
struct Row {
    section: String,
    field: String,
    default: String,
}

fn docs() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scene.md")).unwrap()
}

/// The section a heading or a "`Membrane((...))` takes:" line opens.
fn section_of(line: &str) -> Option<String> {
    if let Some(h) = line.strip_prefix("## `") {
        return Some(h.trim_end_matches('`').to_string());
    }
    line.starts_with("`Membrane((...))` takes")
        .then(|| "boundary.lateral.Membrane".to_string())
}

fn rows(text: &str) -> Vec<Row> {
    let mut section = String::new();
    let mut rows = Vec::new();
    for line in text.lines() {
        if let Some(s) = section_of(line) {
            section = s;
            continue;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // | `field` | `default` | meaning |
        if cells.len() < 4 || !cells[1].starts_with('`') || section.is_empty() {
            continue;
        }
        rows.push(Row {
            section: section.clone(),
            field: cells[1].trim_matches('`').to_string(),
            default: cells[2].to_string(),
        });
    }
    rows
}

impl Row {
    /// The row's full path through the scene: its section's, then its field's.
    fn path(&self) -> Vec<String> {
        let section = (self.section != "Scene").then_some(self.section.as_str());
        section
            .into_iter()
            .flat_map(|s| s.split('.'))
            .chain(self.field.split('.'))
            .map(String::from)
            .collect()
    }
}

/// `a: (b: (field: value))` for the path `a.b.field`; a variant is its enum field's value.
fn nest(path: &[String], value: &str) -> String {
    match path {
        [] => unreachable!("a row names a field"),
        [last] => format!("{last}: {value}"),
        [first, rest @ ..] if first == "sweep" => format!("sweep: Some(({}))", nest(rest, value)),
        [first, variant, rest @ ..] if variant == "Membrane" => {
            format!("{first}: Membrane(({}))", nest(rest, value))
        }
        [first, rest @ ..] => format!("{first}: ({})", nest(rest, value)),
    }
}

#[test]
fn every_default_in_the_tables_parses_to_the_code_default() {
    let text = docs();
    let rows = rows(&text);
    assert!(rows.len() > 50, "{} rows found", rows.len());
    let (mut failures, mut checked) = (Vec::new(), 0);
    for row in &rows {
        // Only a single literal is a default to parse ("see below" is not).
        let d = &row.default;
        if !(d.starts_with('`') && d.ends_with('`') && d.matches('`').count() == 2) {
            continue;
        }
        let src = format!("Scene({})", nest(&row.path(), d.trim_matches('`')));
        checked += 1;
        let path = Path::new("docs/scene.md");
        match Scene::parse(&src, path) {
            Err(e) => failures.push(format!("{src}: {e}")),
            Ok(mut s) => {
                if row.section == "sweep" {
                    // The sweep's defaults are those of an empty `Some(())`.
                    if s.sweep.as_ref() != Some(&Sweep::default()) {
                        failures.push(format!("{src}: not the default sweep"));
                    }
                    s.sweep = None;
                }
                if s != Scene::default() {
                    failures.push(format!("{src}: parses, but not to the code's default"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked > 45, "only {checked} defaults checked");
}

#[test]
fn every_ron_block_parses_and_validates() {
    let text = docs();
    let mut blocks = 0;
    for block in text.split("```ron").skip(1) {
        let body = block.split("```").next().unwrap();
        let path = Path::new("docs/scene.md");
        let scene = Scene::parse(body, path).unwrap_or_else(|e| panic!("{e}\n{body}"));
        validate::validate(&scene, path).unwrap_or_else(|e| panic!("{e}\n{body}"));
        blocks += 1;
    }
    assert!(blocks >= 1, "docs/scene.md has no ```ron example");
}

#[test]
fn every_scene_field_has_a_row() {
    let rows = rows(&docs());
    // "see below" rows name a section, they do not document its fields.
    let paths: Vec<Vec<String>> = rows
        .iter()
        .filter(|r| r.default != "see below")
        .map(Row::path)
        .collect();
    let sections: Vec<&str> = rows.iter().map(|r| r.section.as_str()).collect();
    // A field's own row, or the row of an enum field whose variant has no table of its own
    // (the row's text gives the variant's fields).
    let documented = |path: &[String]| {
        paths.iter().any(|row| {
            row.as_slice() == path
                || path.starts_with(row)
                    && path.len() > row.len()
                    && path[row.len()].starts_with(char::is_uppercase)
                    && !sections.contains(&path[..=row.len()].join(".").as_str())
        })
    };
    let scene = Scene {
        sweep: Some(Sweep::default()),
        ..Scene::default()
    };
    let tree = serde_json::to_value(&scene).unwrap();
    let mut missing = Vec::new();
    walk(&tree, &mut Vec::new(), &mut |path| {
        if !documented(path) {
            missing.push(path.join("."));
        }
    });
    assert!(missing.is_empty(), "undocumented scene fields: {missing:?}");
}

fn walk(node: &Value, at: &mut Vec<String>, leaf: &mut impl FnMut(&[String])) {
    match node {
        Value::Object(map) if !map.is_empty() => {
            for (k, child) in map {
                at.push(k.clone());
                walk(child, at, leaf);
                at.pop();
            }
        }
        _ => leaf(at),
    }
}
