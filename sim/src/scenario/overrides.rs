//! `--set path.to.field=value` overrides applied to the TOML tree before deserialization, so an
//! override is type-checked and validated exactly like the file itself.

use super::{LoadedScene, SceneError};
use std::path::Path;

/// One override: a dotted path (with `[i]` for array elements) and a TOML value.
#[derive(Debug, Clone, PartialEq)]
pub struct SetOverride {
    pub path: String,
    pub value: toml::Value,
}

/// Parse `path=value`. The value is read as TOML (`25`, `0.8`, `true`, `"text"`, `[1, 2]`);
/// anything that is not valid TOML is taken as a bare string.
pub fn parse_set(expr: &str) -> Result<SetOverride, String> {
    let (path, raw) = expr
        .split_once('=')
        .ok_or_else(|| format!("`--set {expr}`: expected path.to.field=value"))?;
    let path = path.trim();
    if path.is_empty() {
        return Err(format!("`--set {expr}`: empty field path"));
    }
    let raw = raw.trim();
    let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(raw.to_owned())),
        Err(_) => toml::Value::String(raw.to_owned()),
    };
    Ok(SetOverride {
        path: path.to_owned(),
        value,
    })
}

enum Step {
    Key(String),
    Index(usize),
}

fn parse_path(path: &str) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() && steps.is_empty() {
            return Err(format!("`{path}`: a path starts with a field name"));
        }
        if !key.is_empty() {
            steps.push(Step::Key(key.to_owned()));
        }
        while let Some(stripped) = rest.strip_prefix('[') {
            let end = stripped
                .find(']')
                .ok_or_else(|| format!("`{path}`: missing `]`"))?;
            let idx: usize = stripped[..end]
                .parse()
                .map_err(|_| format!("`{path}`: bad index `{}`", &stripped[..end]))?;
            steps.push(Step::Index(idx));
            rest = &stripped[end + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("`{path}`: unexpected `{rest}`"));
        }
    }
    Ok(steps)
}

/// Apply overrides to a parsed document tree. Missing tables on the way are created (the field
/// may be optional and absent from the file); whether the field exists at all is decided by the
/// schema when the tree is deserialized (unknown fields are rejected there).
pub fn set_in_tree(root: &mut toml::Value, ov: &SetOverride) -> Result<(), String> {
    let steps = parse_path(&ov.path)?;
    let mut cur = root;
    for (i, step) in steps.iter().enumerate() {
        let last = i + 1 == steps.len();
        match step {
            Step::Key(k) => {
                let table = cur.as_table_mut().ok_or_else(|| {
                    format!("`{}`: `{k}` is inside a value that is not a table", ov.path)
                })?;
                if last {
                    table.insert(k.clone(), ov.value.clone());
                    return Ok(());
                }
                cur = table
                    .entry(k.clone())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            }
            Step::Index(idx) => {
                let arr = cur.as_array_mut().ok_or_else(|| {
                    format!("`{}`: index [{idx}] on a value that is not a list", ov.path)
                })?;
                let len = arr.len();
                let slot = arr.get_mut(*idx).ok_or_else(|| {
                    format!(
                        "`{}`: index [{idx}] out of range (the list has {len} entries)",
                        ov.path
                    )
                })?;
                if last {
                    *slot = ov.value.clone();
                    return Ok(());
                }
                cur = slot;
            }
        }
    }
    Ok(())
}

/// Re-read a scene file with overrides applied. Errors name the file and the overridden field.
pub fn apply_overrides(path: &Path, overrides: &[SetOverride]) -> Result<LoadedScene, SceneError> {
    if overrides.is_empty() {
        return super::load_scene(path);
    }
    let text = crate::input_file::read_text(path).map_err(|source| SceneError::Io {
        file: path.display().to_string(),
        source,
    })?;
    // Parse once with full positions so syntax and type errors in the file keep line and column
    // (range validation waits: an override may be what fixes it).
    super::load::parse_unvalidated(&text, path)?;
    let mut tree: toml::Value = toml::from_str(&text).map_err(|e| SceneError::Parse {
        file: path.display().to_string(),
        line: 1,
        column: 1,
        field: String::new(),
        message: e.to_string(),
    })?;
    for ov in overrides {
        set_in_tree(&mut tree, ov).map_err(|m| SceneError::invalid(path, ov.path.clone(), m))?;
    }
    super::parse_scene_value(tree, path).map_err(|e| match e {
        SceneError::Invalid {
            file,
            field,
            message,
        } => SceneError::Invalid {
            file: format!("{file} (with --set overrides)"),
            field,
            message,
        },
        other => other,
    })
}
