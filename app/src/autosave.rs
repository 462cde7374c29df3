//! Autosave and crash recovery. While the document has unsaved changes, it is written (atomically)
//! every few seconds to a recovery file in a per-user state folder; a clean save or exit removes
//! it. At start, recovery files left by a process that is no longer running are offered back.

use crate::state::Document;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use voltwake_sim::scenario::Scene;

/// Seconds between autosaves of a changed document.
pub const AUTOSAVE_INTERVAL_S: f64 = 10.0;

/// The per-user folder for recovery files: `$VOLTWAKE_STATE_DIR`, else
/// `$XDG_STATE_HOME/voltwake`, else `~/.local/state/voltwake`.
pub fn default_state_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("VOLTWAKE_STATE_DIR") {
        return PathBuf::from(d);
    }
    if let Some(d) = std::env::var_os("XDG_STATE_HOME") {
        return PathBuf::from(d).join("voltwake");
    }
    if let Some(h) = std::env::var_os("HOME") {
        return PathBuf::from(h).join(".local/state/voltwake");
    }
    std::env::temp_dir().join("voltwake")
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
struct Meta {
    pid: u32,
    original_path: Option<PathBuf>,
    name: String,
}

/// A recovery file found at start.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovery {
    pub scene_file: PathBuf,
    pub meta_file: PathBuf,
    pub original_path: Option<PathBuf>,
    pub name: String,
    /// Age of the file, seconds.
    pub age_s: f64,
}

impl Recovery {
    /// Parse the recovered scene (syntax and types only: unfinished work may not validate).
    pub fn load(&self) -> Result<Scene, String> {
        let text = voltwake_sim::input_file::read_text(&self.scene_file)
            .map_err(|e| format!("{}: {e}", self.scene_file.display()))?;
        toml::from_str(&text).map_err(|e| format!("{}: {e}", self.scene_file.display()))
    }

    /// Delete the recovery files.
    pub fn discard(&self) {
        let _ = std::fs::remove_file(&self.scene_file);
        let _ = std::fs::remove_file(&self.meta_file);
    }
}

pub struct Autosave {
    pub dir: PathBuf,
    scene_file: PathBuf,
    meta_file: PathBuf,
    written_version: Option<u64>,
    last_write_s: f64,
    pub interval_s: f64,
    pub last_error: Option<String>,
}

impl Autosave {
    pub fn new(dir: PathBuf) -> Self {
        let pid = std::process::id();
        let rec = dir.join("recovery");
        Self {
            scene_file: rec.join(format!("session-{pid}.toml")),
            meta_file: rec.join(format!("session-{pid}.json")),
            dir,
            written_version: None,
            last_write_s: f64::NEG_INFINITY,
            interval_s: AUTOSAVE_INTERVAL_S,
            last_error: None,
        }
    }

    /// Call every frame with the UI clock (seconds).
    pub fn tick(&mut self, now_s: f64, doc: &Document) {
        if !doc.is_dirty() {
            if self.written_version.is_some() {
                self.clear();
            }
            return;
        }
        if self.written_version == Some(doc.version())
            || now_s - self.last_write_s < self.interval_s
        {
            return;
        }
        self.write(doc);
        self.last_write_s = now_s;
    }

    /// Write the recovery file now.
    pub fn write(&mut self, doc: &Document) {
        let r = (|| -> Result<(), String> {
            let text = doc.to_toml()?;
            // the recovery folder is ours (outputs never create folders on their own)
            let rec = self.scene_file.parent().unwrap_or(&self.dir);
            std::fs::create_dir_all(rec).map_err(|e| format!("{}: {e}", rec.display()))?;
            voltwake_sim::assets::write_atomic(&self.scene_file, text.as_bytes())
                .map_err(|e| format!("{}: {e}", self.scene_file.display()))?;
            let meta = Meta {
                pid: std::process::id(),
                original_path: doc.path.clone(),
                name: doc.scene.name.clone(),
            };
            let m = serde_json::to_vec_pretty(&meta).map_err(|e| e.to_string())?;
            voltwake_sim::assets::write_atomic(&self.meta_file, &m)
                .map_err(|e| format!("{}: {e}", self.meta_file.display()))
        })();
        match r {
            Ok(()) => {
                self.written_version = Some(doc.version());
                self.last_error = None;
            }
            Err(e) => self.last_error = Some(format!("autosave failed: {e}")),
        }
    }

    /// Remove this session's recovery files (after a save, or on a clean exit).
    pub fn clear(&mut self) {
        let _ = std::fs::remove_file(&self.scene_file);
        let _ = std::fs::remove_file(&self.meta_file);
        self.written_version = None;
    }

    pub fn scene_file(&self) -> &Path {
        &self.scene_file
    }
}

fn pid_alive(pid: u32) -> bool {
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

/// Recovery files left by sessions that are not running any more, newest first.
pub fn find_recoverable(dir: &Path) -> Vec<Recovery> {
    let rec = dir.join("recovery");
    let Ok(rd) = std::fs::read_dir(&rec) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for e in rd.flatten() {
        let p = e.path();
        if p.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let Ok(text) = voltwake_sim::input_file::read_text(&p) else {
            continue;
        };
        let Ok(meta) = serde_json::from_str::<Meta>(&text) else {
            continue;
        };
        if pid_alive(meta.pid) {
            continue;
        }
        let scene_file = p.with_extension("toml");
        let Ok(md) = std::fs::metadata(&scene_file) else {
            continue;
        };
        let age_s = md
            .modified()
            .ok()
            .and_then(|m| m.elapsed().ok())
            .map(|d| d.as_secs_f64())
            .unwrap_or(0.0);
        out.push(Recovery {
            scene_file,
            meta_file: p,
            original_path: meta.original_path,
            name: meta.name,
            age_s,
        });
    }
    out.sort_by(|a, b| a.age_s.total_cmp(&b.age_s));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::Command;

    #[test]
    fn recovery_file_written_when_dirty_and_found_after_a_crash() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = Autosave::new(dir.path().to_path_buf());
        let mut d = Document::new(crate::default_scene::empty_scene(), None);
        d.apply(Command::SetName("work in progress".into()))
            .unwrap();
        a.tick(100.0, &d);
        assert!(a.scene_file().is_file());
        // Pretend the writer was another, dead process.
        let meta_path = a.scene_file().with_extension("json");
        let text = std::fs::read_to_string(&meta_path).unwrap();
        let pid = std::process::id().to_string();
        std::fs::write(&meta_path, text.replace(&pid, "4000000000")).unwrap();
        let found = find_recoverable(dir.path());
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].load().unwrap().name, "work in progress");
        // A clean document removes the file.
        d.mark_saved(dir.path().join("x.toml"));
        a.tick(200.0, &d);
        assert!(!a.scene_file().is_file());
    }
}
