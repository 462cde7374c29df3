//! Locating scenes: the embedded default scene and scene folders.

use std::path::{Path, PathBuf};

/// The repository's `scenes/` folder as seen at build time.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

/// Path of the default scene (`scenes/kvny_ktoa.toml`): the Velis-class trainer's Van Nuys →
/// Zamperini commute over the Los Angeles terrain.
pub fn default_scene() -> PathBuf {
    scenes_dir().join("kvny_ktoa.toml")
}

/// Every `*.toml` scene in a folder, sorted by name.
pub fn scenes_in(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    Ok(v)
}

/// Expand arguments that may be files or folders into scene files.
pub fn expand(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let found = scenes_in(p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            if found.is_empty() {
                anyhow::bail!(
                    "{}: a folder with no scene files (*.toml) in it",
                    p.display()
                );
            }
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}
