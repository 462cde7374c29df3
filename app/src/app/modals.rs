//! The modal windows: file dialogs, "save changes?" before losing work, errors opening a
//! scene, and recovery of autosaved work after a crash.

use super::*;

impl StudioApp {
    pub(super) fn modals(&mut self, ctx: &egui::Context) {
        if let Some(d) = &mut self.dialog {
            match d.ui(ctx) {
                DialogResult::Open => {}
                DialogResult::Cancel => {
                    self.dialog = None;
                    self.after_save = None;
                }
                DialogResult::Chosen(p) => {
                    let kind = d.kind;
                    self.dialog = None;
                    match kind {
                        DialogKind::Open => self.open_path(&p),
                        DialogKind::SaveAs => match self.save_to(&p) {
                            Ok(()) => {
                                if let Some(a) = self.after_save.take() {
                                    self.perform(a);
                                }
                            }
                            Err(e) => self.error_modal = Some(e),
                        },
                    }
                }
            }
            return;
        }
        if let Some(action) = self.pending.clone() {
            let mut choice = None;
            egui::Modal::new(egui::Id::new("unsaved")).show(ctx, |ui| {
                ui.heading("Unsaved changes");
                let name = self
                    .doc
                    .path
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_else(|| "the untitled scene".into());
                ui.label(format!("Save the changes to {name} first?"));
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        choice = Some(0);
                    }
                    if ui.button("Discard changes").clicked() {
                        choice = Some(1);
                    }
                    if ui.button("Cancel").clicked() {
                        choice = Some(2);
                    }
                });
            });
            match choice {
                Some(0) => {
                    self.pending = None;
                    if self.save() {
                        self.perform(action);
                    } else if self.dialog.is_some() {
                        self.after_save = Some(action);
                    }
                }
                Some(1) => {
                    self.pending = None;
                    self.autosave.clear();
                    self.perform(action);
                }
                Some(2) => self.pending = None,
                _ => {}
            }
            return;
        }
        if let Some(e) = self.error_modal.clone() {
            let r = egui::Modal::new(egui::Id::new("error")).show(ctx, |ui| {
                ui.heading("Error");
                ui.label(RichText::new(&e).monospace());
                ui.button("OK").clicked()
            });
            if r.inner || r.should_close() {
                self.error_modal = None;
            }
            return;
        }
        if let Some(rec) = self.recoveries.first().cloned() {
            let mut choice = None;
            egui::Modal::new(egui::Id::new("recovery")).show(ctx, |ui| {
                ui.heading("Recover unsaved work?");
                let from = rec
                    .original_path
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_else(|| "an untitled scene".into());
                ui.label(format!(
                    "An earlier session ended with unsaved changes to \"{}\" ({from}), autosaved {:.0} min ago.",
                    rec.name,
                    rec.age_s / 60.0
                ));
                ui.horizontal(|ui| {
                    if ui.button("Restore").clicked() {
                        choice = Some(0);
                    }
                    if ui.button("Discard").clicked() {
                        choice = Some(1);
                    }
                    if ui.button("Not now").clicked() {
                        choice = Some(2);
                    }
                });
            });
            match choice {
                Some(0) => {
                    match rec.load() {
                        Ok(scene) => {
                            let mut d = Document::new(scene, rec.original_path.clone());
                            d.mark_dirty();
                            self.replace_document(d);
                            self.status = "Restored unsaved work".into();
                            rec.discard();
                        }
                        Err(e) => self.error_modal = Some(format!("Cannot restore: {e}")),
                    }
                    self.recoveries.remove(0);
                }
                Some(1) => {
                    rec.discard();
                    self.recoveries.remove(0);
                }
                Some(2) => self.recoveries.clear(),
                _ => {}
            }
        }
    }
}
