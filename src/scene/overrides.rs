//! `key=value` overrides of scene fields, for `--set` on the command line.
//!
//! A key is a dotted path through the scene (`contact.bond.bond_rate`, `protocol.confining_kpa`,
//! `contact.stiffness.Deformability.emod_kpa` for a field inside an enum variant), or just a
//! field name when only one field of the scene has that name (`bond_rate`, `emod_kpa`). A value
//! is RON: a number, a boolean, a string, or a list of those.

use super::Scene;
use crate::error::{Error, Result};
use serde_json::Value;
use std::path::Path;

/// Applies `key=value` to `scene`; `path` names the scene file in errors.
pub fn apply(scene: &mut Scene, assignment: &str, path: &Path) -> Result<()> {
    let invalid = |field: &str, reason: String| Error::Invalid {
        path: path.to_path_buf(),
        field: field.into(),
        reason,
    };
    let (key, text) = assignment
        .split_once('=')
        .ok_or_else(|| invalid(assignment, "an override is written key=value".into()))?;
    let (key, text) = (key.trim(), text.trim());
    let value = parse_value(text).map_err(|reason| invalid(key, reason))?;
    let mut tree = tree_of(scene, path)?;
    let full = resolve(&tree, key).map_err(|reason| invalid(key, reason))?;
    let slot = full
        .iter()
        .try_fold(&mut tree, |node, part| node.get_mut(part.as_str()))
        .expect("resolve returned an existing path");
    *slot = value;
    *scene = serde_path_to_error::deserialize(tree).map_err(|e| {
        invalid(
            key,
            format!("`{text}` does not fit `{}`: {}", full.join("."), e.inner()),
        )
    })?;
    Ok(())
}

/// Sets the field `key` of `scene` to the number `value`: a whole number without a decimal
/// point, so that integer fields (`seed`) take it too; any other exactly (`{:?}` round-trips).
pub fn set_number(scene: &mut Scene, key: &str, value: f64, path: &Path) -> Result<()> {
    let text = if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{}", value as i64)
    } else {
        format!("{value:?}")
    };
    apply(scene, &format!("{key}={text}"), path)
}

/// The full dotted path that `key` sets in `scene` (itself, or the one field it names).
pub fn resolve_key(scene: &Scene, key: &str, path: &Path) -> Result<String> {
    let tree = tree_of(scene, path)?;
    resolve(&tree, key)
        .map(|parts| parts.join("."))
        .map_err(|reason| Error::Invalid {
            path: path.to_path_buf(),
            field: key.into(),
            reason,
        })
}

/// An override's value: RON, where every number is finite and every word a known one (RON
/// reads a bare word as `()`, and JSON turns that, NaN and infinity all into null).
fn parse_value(text: &str) -> std::result::Result<Value, String> {
    let value: Value = ron::from_str(text)
        .map_err(|e| format!("value `{text}` is not a RON number, string, boolean or list: {e}"))?;
    fn has_null(v: &Value) -> bool {
        match v {
            Value::Null => true,
            Value::Array(items) => items.iter().any(has_null),
            Value::Object(map) => map.values().any(has_null),
            _ => false,
        }
    }
    if has_null(&value) && text != "None" {
        return Err(format!(
            "value `{text}` holds a word or a non-finite number: write finite numbers, \"quoted strings\", true or false, or lists of those"
        ));
    }
    Ok(value)
}

/// The scene as a JSON tree. A NaN or infinity in the file becomes null there and could not be
/// read back, so it is named here, not blamed on the override.
fn tree_of(scene: &Scene, path: &Path) -> Result<Value> {
    let tree = serde_json::to_value(scene).expect("a Scene always serialises");
    let nan = |field: String| Error::Invalid {
        path: path.to_path_buf(),
        field,
        reason: "is not a finite number (NaN or infinity in the file); fix it there first".into(),
    };
    let back: Scene =
        serde_path_to_error::deserialize(tree.clone()).map_err(|e| nan(e.path().to_string()))?;
    // An optional field holding NaN comes back as None.
    if back != *scene {
        return Err(nan("(an optional field)".into()));
    }
    Ok(tree)
}

/// The full path of `key`: itself when it exists, else the one leaf path ending in it.
fn resolve(tree: &Value, key: &str) -> std::result::Result<Vec<String>, String> {
    let parts: Vec<String> = key.split('.').map(String::from).collect();
    if parts
        .iter()
        .try_fold(tree, |node, part| node.get(part.as_str()))
        .is_some()
    {
        return Ok(parts);
    }
    let mut found = Vec::new();
    collect_suffix(tree, &mut Vec::new(), &parts, &mut found);
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err("no such field in the scene (see docs/scene.md)".into()),
        _ => Err(format!(
            "ambiguous: {}; give the dotted path",
            found
                .iter()
                .map(|p| p.join("."))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

fn collect_suffix(
    node: &Value,
    at: &mut Vec<String>,
    suffix: &[String],
    found: &mut Vec<Vec<String>>,
) {
    if let Value::Object(map) = node {
        for (k, child) in map {
            at.push(k.clone());
            if at.ends_with(suffix) {
                found.push(at.clone());
            }
            collect_suffix(child, at, suffix, found);
            at.pop();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Stiffness;

    fn set(scene: &mut Scene, a: &str) -> Result<()> {
        apply(scene, a, Path::new("s.ron"))
    }

    #[test]
    fn dotted_paths_short_names_and_lists() {
        let mut s = Scene::default();
        set(&mut s, "contact.bond.bond_rate=0.4").unwrap();
        assert_eq!(s.contact.bond.bond_rate, 0.4);
        set(&mut s, "emod_kpa=3e5").unwrap();
        assert!(
            matches!(s.contact.stiffness, Stiffness::Deformability { emod_kpa, .. } if emod_kpa == 3e5)
        );
        set(&mut s, "confining_kpa=[50, 150]").unwrap();
        assert_eq!(s.protocol.confining_kpa, vec![50.0, 150.0]);
        set(&mut s, "seed=7").unwrap();
        assert_eq!(s.seed, 7);
    }

    #[test]
    fn unknown_and_mistyped_keys_are_named() {
        let mut s = Scene::default();
        let e = set(&mut s, "bond_rat=0.4").unwrap_err().to_string();
        assert!(e.contains("bond_rat") && e.contains("no such field"), "{e}");
        let e = set(&mut s, "seed=\"x\"").unwrap_err().to_string();
        assert!(e.contains("seed"), "{e}");
        let e = set(&mut s, "seed").unwrap_err().to_string();
        assert!(e.contains("key=value"), "{e}");
    }
}
