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
    let mut tree = tree_of(scene, path)?;
    let full = resolve(&tree, key).map_err(|reason| invalid(key, reason))?;
    let slot = full
        .iter()
        .try_fold(&mut tree, |node, part| node.get_mut(part.as_str()))
        .expect("resolve returned an existing path");
    *slot = parse_value(text, slot).map_err(|reason| invalid(key, reason))?;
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

/// An override's value for the slot now holding `current`: RON, where every number is
/// finite and every word a known one (RON reads a bare word as `()`, and JSON turns that, NaN
/// and infinity all into null). An enum's variant is written as in a scene file, `Constant`,
/// `MohrCoulomb(phi_b_deg: 20.0)` or `Membrane((...))`, and goes into the tree as serde
/// writes one there; `None` is an option's, unless the slot holds a unit variant.
fn parse_value(text: &str, current: &Value) -> std::result::Result<Value, String> {
    // A variant's name is capitalised; `NaN` is a number, and refused below.
    if let Some(word) = identifier(text)
        && word.starts_with(|c: char| c.is_ascii_uppercase())
        && ron::from_str::<f64>(word).is_err()
        && (word != "None" || holds_variant(current))
    {
        return Ok(Value::String(word.into()));
    }
    if let Some((name, inner)) = variant(text) {
        // A struct variant's fields are a struct's; a newtype variant holds one value, `()`
        // a struct of defaults.
        let inner_slot = current.get(name).unwrap_or(&Value::Null);
        let value = match inner {
            "()" => serde_json::json!({}),
            _ if starts_with_field(inner) => parse_value(&format!("({inner})"), inner_slot)?,
            _ => parse_value(inner, inner_slot)?,
        };
        return Ok(if name == "Some" {
            value
        } else {
            serde_json::json!({ name: value })
        });
    }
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

/// Whether a slot holds an enum's variant as serde writes one: a unit variant's name, or a
/// one-key map under a capitalised name (an option's struct has lower-case field names).
fn holds_variant(v: &Value) -> bool {
    match v {
        Value::String(_) => true,
        Value::Object(map) => {
            map.len() == 1
                && map
                    .keys()
                    .all(|k| k.starts_with(|c: char| c.is_uppercase()))
        }
        _ => false,
    }
}

/// The word `text` is, if it is one identifier (a unit variant, `None`, a boolean).
fn identifier(text: &str) -> Option<&str> {
    let mut chars = text.chars();
    let first = chars.next()?;
    (first.is_ascii_alphabetic() && chars.all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .then_some(text)
}

/// Whether `text` opens with a field name and a colon, as a struct's fields do.
fn starts_with_field(text: &str) -> bool {
    text.split_once(':')
        .is_some_and(|(name, _)| identifier(name.trim()).is_some())
}

/// `Name(inner)` as its name and what its outer parentheses hold, when `text` is one.
fn variant(text: &str) -> Option<(&str, &str)> {
    let open = text.find('(')?;
    let name = identifier(text[..open].trim())?;
    let inner = text[open..].strip_prefix('(')?.strip_suffix(')')?;
    // The parentheses must be one group: `A(x) + B(y)` is not a variant.
    let mut depth = 0i32;
    for c in inner.chars() {
        depth += match c {
            '(' | '[' => 1,
            ')' | ']' => -1,
            _ => 0,
        };
        if depth < 0 {
            return None;
        }
    }
    (depth == 0).then_some((name, inner.trim()))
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
    fn enum_variants_as_in_a_scene_file() {
        use crate::scene::{Lateral, Rolling, ShearStrength, StrengthScatter};
        let mut s = Scene::default();
        set(&mut s, "rolling=Linear(mu_r: 0.2)").unwrap();
        assert_eq!(
            s.contact.rolling,
            Rolling::Linear {
                mu_r: 0.2,
                kr_ratio: 1.0
            }
        );
        set(&mut s, "mu_r=0.05").unwrap();
        assert!(matches!(s.contact.rolling, Rolling::Linear { mu_r, .. } if mu_r == 0.05));
        set(&mut s, "rolling=None").unwrap();
        assert_eq!(s.contact.rolling, Rolling::None);
        set(&mut s, "shear_strength=MohrCoulomb(phi_b_deg: 20)").unwrap();
        assert_eq!(
            s.contact.bond.shear_strength,
            ShearStrength::MohrCoulomb { phi_b_deg: 20.0 }
        );
        set(&mut s, "strength_scatter=Weibull(m: 4)").unwrap();
        assert_eq!(
            s.contact.bond.strength_scatter,
            StrengthScatter::Weibull { m: 4.0 }
        );
        set(&mut s, "lateral=RigidWalls(friction: 0.1)").unwrap();
        assert_eq!(s.boundary.lateral, Lateral::RigidWalls { friction: 0.1 });
        set(&mut s, "lateral=Membrane((friction: 0.2))").unwrap();
        assert!(matches!(s.boundary.lateral, Lateral::Membrane(ref m) if m.friction == 0.2));
        set(&mut s, "post_peak_stop=Some(0.7)").unwrap();
        assert_eq!(s.protocol.post_peak_stop, Some(0.7));
        set(&mut s, "post_peak_stop=None").unwrap();
        assert_eq!(s.protocol.post_peak_stop, None);
        let e = set(&mut s, "rolling=Linear(mu: 0.2)")
            .unwrap_err()
            .to_string();
        assert!(e.contains("rolling") && e.contains("mu"), "{e}");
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
