//! The document being edited (a scene, where it lives on disk) and its undo history.
//!
//! Every change goes through [`Document::apply`] with a [`Command`]: the command is applied to
//! a copy of the scene, and only if it succeeds does the copy replace the scene while the old
//! one goes on the undo stack. Consecutive commands with the same merge key (one drag, typing in
//! one field) become one undo step.

use crate::commands::{Command, MergeKey};
use std::path::PathBuf;
use voltwake_sim::scenario::{LoadedScene, Scene};

/// What is selected in the map and the lists (UI state, not part of the document).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Selection {
    #[default]
    None,
    Segment(usize),
    Waypoint(String),
    Airport(String),
    Building(usize),
}

/// How many undo steps are kept.
const UNDO_LIMIT: usize = 500;

#[derive(Debug, Clone)]
struct Snapshot {
    scene: Scene,
    /// Identity of this version of the scene (dirty tracking survives undo).
    version: u64,
    /// What the change *from* this snapshot did ("move waypoint WP2").
    label: String,
}

/// A scene document with undo/redo and a saved/unsaved flag.
#[derive(Debug, Clone)]
pub struct Document {
    pub scene: Scene,
    /// The file it was opened from or last saved to (`None`: never saved).
    pub path: Option<PathBuf>,
    version: u64,
    next_version: u64,
    saved_version: Option<u64>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// Merge key of the last applied command (cleared by [`Document::end_gesture`]).
    last_merge: Option<MergeKey>,
}

impl Document {
    /// A document holding `scene`, saved at `path` (not dirty).
    pub fn new(scene: Scene, path: Option<PathBuf>) -> Self {
        let saved = path.as_ref().map(|_| 0);
        Self {
            scene,
            path,
            version: 0,
            next_version: 1,
            saved_version: saved,
            undo: Vec::new(),
            redo: Vec::new(),
            last_merge: None,
        }
    }

    pub fn from_loaded(loaded: LoadedScene) -> Self {
        Self::new(loaded.scene, Some(loaded.path))
    }

    /// Unsaved changes?
    pub fn is_dirty(&self) -> bool {
        self.saved_version != Some(self.version)
    }

    /// Force the dirty flag (a document recovered from an autosave is unsaved work).
    pub fn mark_dirty(&mut self) {
        self.saved_version = None;
    }

    pub fn mark_saved(&mut self, path: PathBuf) {
        self.path = Some(path);
        self.saved_version = Some(self.version);
        self.last_merge = None;
    }

    /// Identity of the present version (changes on every edit, undo and redo).
    pub fn version(&self) -> u64 {
        self.version
    }

    /// The path used to resolve relative asset paths (a scene never saved resolves against the
    /// working directory).
    pub fn anchor_path(&self) -> PathBuf {
        self.path
            .clone()
            .unwrap_or_else(|| PathBuf::from("untitled.toml"))
    }

    /// Apply a command. On error the scene is unchanged and the error says why.
    pub fn apply(&mut self, cmd: Command) -> Result<(), String> {
        let mut next = self.scene.clone();
        cmd.apply(&mut next)?;
        if next == self.scene {
            return Ok(());
        }
        let merge = cmd.merge_key();
        let merged = merge.is_some() && merge == self.last_merge && !self.undo.is_empty();
        if !merged {
            self.undo.push(Snapshot {
                scene: std::mem::replace(&mut self.scene, next),
                version: self.version,
                label: cmd.label(),
            });
            if self.undo.len() > UNDO_LIMIT {
                self.undo.remove(0);
            }
        } else {
            self.scene = next;
        }
        self.redo.clear();
        self.version = self.next_version;
        self.next_version += 1;
        self.last_merge = merge;
        Ok(())
    }

    /// End the present gesture: the next command starts a new undo step even if it has the
    /// same merge key (called when a drag ends or a field loses focus).
    pub fn end_gesture(&mut self) {
        self.last_merge = None;
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|s| s.label.as_str())
    }
    pub fn redo_label(&self) -> Option<&str> {
        self.redo.last().map(|s| s.label.as_str())
    }

    pub fn undo(&mut self) -> bool {
        let Some(prev) = self.undo.pop() else {
            return false;
        };
        self.redo.push(Snapshot {
            scene: std::mem::replace(&mut self.scene, prev.scene),
            version: self.version,
            label: prev.label,
        });
        self.version = prev.version;
        self.last_merge = None;
        true
    }

    pub fn redo(&mut self) -> bool {
        let Some(next) = self.redo.pop() else {
            return false;
        };
        self.undo.push(Snapshot {
            scene: std::mem::replace(&mut self.scene, next.scene),
            version: self.version,
            label: next.label,
        });
        self.version = next.version;
        self.last_merge = None;
        true
    }

    /// The scene as TOML text (what Save writes).
    pub fn to_toml(&self) -> Result<String, String> {
        scene_to_toml(&self.scene)
    }
}

/// Serialize a scene to TOML (schema v1).
pub fn scene_to_toml(scene: &Scene) -> Result<String, String> {
    scene.to_toml()
}

/// Validate a scene with the simulator's own checks (parse + range/consistency validation), as
/// if it were saved at `anchor`. Returns the first problem (file, field and message).
pub fn validate_scene(
    scene: &Scene,
    anchor: &std::path::Path,
) -> Result<LoadedScene, voltwake_sim::scenario::SceneError> {
    let value = toml::Value::try_from(scene).map_err(|e| {
        voltwake_sim::scenario::SceneError::invalid(anchor, "", format!("cannot serialize: {e}"))
    })?;
    voltwake_sim::scenario::parse_scene_value(value, anchor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::Command;

    fn doc() -> Document {
        Document::new(crate::default_scene::empty_scene(), Some("a.toml".into()))
    }

    #[test]
    fn undo_redo_and_dirty_flag() {
        let mut d = doc();
        assert!(!d.is_dirty());
        d.apply(Command::SetName("one".into())).unwrap();
        d.end_gesture();
        d.apply(Command::SetName("two".into())).unwrap();
        assert!(d.is_dirty());
        assert!(d.undo());
        assert_eq!(d.scene.name, "one");
        assert!(d.undo());
        assert!(!d.is_dirty(), "back at the saved version");
        assert!(d.redo());
        assert_eq!(d.scene.name, "one");
        assert!(d.is_dirty());
    }

    #[test]
    fn merged_commands_are_one_step() {
        let mut d = doc();
        let before = d.scene.name.clone();
        for n in ["a", "ab", "abc"] {
            d.apply(Command::SetName(n.into())).unwrap();
        }
        assert_eq!(d.scene.name, "abc");
        assert!(d.undo());
        assert_eq!(d.scene.name, before);
        assert!(!d.can_undo());
    }

    #[test]
    fn failed_command_changes_nothing() {
        let mut d = doc();
        let err = d.apply(Command::DeleteWaypoint {
            name: "nope".into(),
        });
        assert!(err.is_err());
        assert!(!d.is_dirty());
        assert!(!d.can_undo());
    }
}
