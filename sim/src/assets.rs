//! Asset and file helpers: locating assets relative to a scene, atomic writes.

use serde::Deserialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The first lines every aircraft asset file has: what kind of vehicle it describes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct AssetHeader {
    /// `fixed_wing`, `lift_cruise`, `quadrotor` or `hybrid`.
    pub kind: String,
    #[serde(default)]
    pub name: String,
}

#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    #[error("{file}:{line}:{column}: {field_msg}{message}", field_msg = if field.is_empty() { String::new() } else { format!("field `{field}`: ") })]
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

/// Read and deserialize a TOML asset file, with file/line/column/field errors. Extra top-level
/// keys that `T` does not know are rejected only if `T` says so (`deny_unknown_fields`).
pub fn load_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, AssetError> {
    let file = path.display().to_string();
    let text = crate::input_file::read_text(path).map_err(|source| AssetError::Io {
        file: file.clone(),
        source,
    })?;
    parse_toml(&text, path)
}

/// Deserialize TOML text (see [`load_toml`]).
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
) -> Result<T, AssetError> {
    let file = path.display().to_string();
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let (line, column) = e
            .span()
            .map(|s| crate::scenario::line_col(text, s.start))
            .unwrap_or((1, 1));
        AssetError::Parse {
            file: file.clone(),
            line,
            column,
            field: String::new(),
            message: e.message().trim().to_owned(),
        }
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let (line, column) = inner
            .span()
            .map(|s| crate::scenario::line_col(text, s.start))
            .unwrap_or((1, 1));
        AssetError::Parse {
            file,
            line,
            column,
            field,
            message: inner.message().trim().to_owned(),
        }
    })
}

/// Write a file atomically: write a temporary file beside it, flush and fsync, then rename over
/// the target. A crash or an error never leaves a half-written file under `path`, and an error
/// (a full disk) leaves no temporary file either. A target that exists and is not a regular file
/// (a directory, a device such as `/dev/full`, a FIFO, a symbolic link) is refused, never replaced,
/// and a missing parent folder is an error (the caller creates it where the user asked for it).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    // The messages leave the path to the caller's context, which names it.
    if let Ok(m) = std::fs::symlink_metadata(path) {
        let t = m.file_type();
        let what = if t.is_symlink() {
            Some("a symbolic link")
        } else {
            crate::input_file::not_regular(t)
        };
        if let Some(what) = what {
            return Err(std::io::Error::other(format!(
                "it exists and is {what}, not a regular file: refusing to replace it"
            )));
        }
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!(
                "the folder {} does not exist (outputs never create folders silently)",
                dir.display()
            ),
        ));
    }
    let (tmp_path, mut f) = tempfile_in(dir, path)?;
    let written = f.write_all(bytes).and_then(|()| f.sync_all());
    drop(f);
    written
        .and_then(|()| std::fs::rename(&tmp_path, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp_path);
        })
}

fn tempfile_in(dir: &Path, target: &Path) -> std::io::Result<(PathBuf, std::fs::File)> {
    let stem = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    for i in 0..1000u32 {
        let p = dir.join(format!(".{stem}.tmp{}-{i}", std::process::id()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&p)
        {
            Ok(f) => return Ok((p, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("cannot create a temporary file"))
}

/// Remove the temporary files a dead process left beside `target`: `.NAME.partial-PID` (an
/// unfinished recording) and `.NAME.tmpPID-N` ([`write_atomic`]), where NAME is `target`'s file
/// name and no process PID runs any more (Linux: no `/proc/PID`; elsewhere nothing is removed).
/// Files of running processes, this one included, are kept. Returns the files removed.
pub fn remove_stale_temps(target: &Path) -> Vec<PathBuf> {
    let Some(name) = target.file_name().map(|s| s.to_string_lossy().into_owned()) else {
        return Vec::new();
    };
    if !Path::new("/proc/self").exists() {
        return Vec::new();
    }
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let partial = format!(".{name}.partial-");
    let tmp = format!(".{name}.tmp");
    let mut removed = Vec::new();
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let pid = if let Some(rest) = file.strip_prefix(&partial) {
            rest.parse::<u32>().ok()
        } else if let Some(rest) = file.strip_prefix(&tmp) {
            rest.split_once('-')
                .filter(|(_, n)| n.parse::<u32>().is_ok())
                .and_then(|(p, _)| p.parse::<u32>().ok())
        } else {
            None
        };
        let Some(pid) = pid else { continue };
        let alive = pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists();
        let regular = e.file_type().is_ok_and(|t| t.is_file());
        if !alive && regular && std::fs::remove_file(e.path()).is_ok() {
            removed.push(e.path());
        }
    }
    removed.sort();
    removed
}

/// Resolve a path written in a file relative to that file's folder.
pub fn resolve_relative(base_file: &Path, rel: &Path) -> PathBuf {
    if rel.is_absolute() {
        rel.to_path_buf()
    } else {
        base_file.parent().unwrap_or(Path::new(".")).join(rel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 14: temporaries of dead processes beside an output are removed, those of live
    /// processes (this one) and unrelated files are kept.
    #[test]
    fn stale_temporaries_of_dead_processes_are_removed() {
        if !Path::new("/proc/self").exists() {
            return; // not Linux: nothing is removed by design
        }
        let d = tempfile::tempdir().unwrap();
        let target = d.path().join("out.rrd");
        let dead = u32::MAX; // never a running process
        let me = std::process::id();
        let names = [
            format!(".out.rrd.partial-{dead}"),
            format!(".out.rrd.tmp{dead}-3"),
            format!(".out.rrd.partial-{me}"),
            format!(".other.rrd.partial-{dead}"),
            ".out.rrd.partial-notapid".to_owned(),
        ];
        for n in &names {
            std::fs::write(d.path().join(n), b"x").unwrap();
        }
        let removed = remove_stale_temps(&target);
        let removed: Vec<String> = removed
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(removed, vec![names[0].clone(), names[1].clone()]);
        for n in &names[2..] {
            assert!(d.path().join(n).exists(), "{n}");
        }
    }
    /// Issue 14: an output path that exists and is not a regular file is refused and left as it
    /// was (here a directory and a symbolic link; devices and FIFOs take the same branch).
    #[test]
    fn atomic_write_refuses_targets_that_are_not_regular_files() {
        let d = tempfile::tempdir().unwrap();
        let dir_target = d.path().join("out.json");
        std::fs::create_dir(&dir_target).unwrap();
        let e = write_atomic(&dir_target, b"x").unwrap_err().to_string();
        assert!(e.contains("a directory"), "{e}");
        assert!(dir_target.is_dir());
        let real = d.path().join("real.txt");
        std::fs::write(&real, b"keep").unwrap();
        let link = d.path().join("link.txt");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let e = write_atomic(&link, b"new").unwrap_err().to_string();
        assert!(e.contains("a symbolic link"), "{e}");
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"keep");
        // a missing folder is an error, not created
        let e = write_atomic(&d.path().join("no/such/out.json"), b"x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not exist"), "{e}");
        assert!(!d.path().join("no").exists());
        // Nothing was left beside them.
        let names: Vec<String> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
    }

    #[test]
    fn atomic_write_replaces_whole_file() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.txt");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        // no temporary files left behind
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }
}
