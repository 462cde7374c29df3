//! Loading scene files with precise errors: file, line, column and field path.

use super::{SCHEMA_VERSION, Scene};
use std::path::{Path, PathBuf};

/// A parsed, validated scene and the file it came from (asset paths resolve against it).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedScene {
    pub scene: Scene,
    pub path: PathBuf,
}

impl LoadedScene {
    /// Resolve a path written in the scene relative to the scene file.
    pub fn resolve(&self, rel: &Path) -> PathBuf {
        crate::assets::resolve_relative(&self.path, rel)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    #[error("{file}:{line}:{column}: {field_msg}{message}", field_msg = field_prefix(field))]
    Parse {
        file: String,
        line: usize,
        column: usize,
        field: String,
        message: String,
    },
    #[error("{file}: field `{field}`: {message}")]
    Invalid {
        file: String,
        field: String,
        message: String,
    },
}

fn field_prefix(field: &str) -> String {
    if field.is_empty() || field == "." {
        String::new()
    } else {
        format!("field `{field}`: ")
    }
}

impl SceneError {
    pub fn invalid(file: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError::Invalid {
            file: file.display().to_string(),
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Line and column (1-based) of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map(|i| before[i + 1..].chars().count())
        .unwrap_or(before.chars().count())
        + 1;
    (line, col)
}

/// Load, parse and validate a scene file.
pub fn load_scene(path: &Path) -> Result<LoadedScene, SceneError> {
    let text = crate::input_file::read_text(path).map_err(|source| SceneError::Io {
        file: path.display().to_string(),
        source,
    })?;
    load_scene_str(&text, path)
}

/// Parse and validate scene text; `path` names the file in errors and anchors relative paths.
pub fn load_scene_str(text: &str, path: &Path) -> Result<LoadedScene, SceneError> {
    let scene = parse_unvalidated(text, path)?;
    let loaded = LoadedScene {
        scene,
        path: path.to_path_buf(),
    };
    super::types::validate(&loaded)?;
    Ok(loaded)
}

/// Parse scene text into the schema types (syntax, unknown fields, types) without range checks.
pub(crate) fn parse_unvalidated(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
        SceneError::Parse {
            file: file.clone(),
            line,
            column,
            field: String::new(),
            message: e.message().trim().to_owned(),
        }
    })?;
    let scene: Scene = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let (line, column) = inner
            .span()
            .map(|s| line_col(text, s.start))
            .unwrap_or((1, 1));
        SceneError::Parse {
            file: file.clone(),
            line,
            column,
            field,
            message: inner.message().trim().to_owned(),
        }
    })?;
    Ok(scene)
}

/// Deserialize a scene from a TOML value tree (after `--set` overrides); errors name the field.
pub fn parse_scene_value(value: toml::Value, path: &Path) -> Result<LoadedScene, SceneError> {
    let file = path.display().to_string();
    let scene: Scene = serde_path_to_error::deserialize(value).map_err(|e| {
        let field = e.path().to_string();
        SceneError::Invalid {
            file: file.clone(),
            field,
            message: e.into_inner().to_string().trim().to_owned(),
        }
    })?;
    let loaded = LoadedScene {
        scene,
        path: path.to_path_buf(),
    };
    super::types::validate(&loaded)?;
    Ok(loaded)
}

pub(crate) fn check_version(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    if scene.schema_version != SCHEMA_VERSION {
        return Err(SceneError::invalid(
            path,
            "schema_version",
            format!(
                "this build reads schema version {SCHEMA_VERSION}, the file has {}",
                scene.schema_version
            ),
        ));
    }
    Ok(())
}
