//! The window's chrome: keyboard shortcuts, the menu bar (each item with its shortcut), the
//! tool bar and the status bar.

use super::*;

impl StudioApp {
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        let typing = ctx.egui_wants_keyboard_input();
        let modal = self.dialog.is_some() || self.pending.is_some() || self.error_modal.is_some();
        if modal {
            return;
        }
        let take = |s: &egui::KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(s));
        if take(&sc::SAVE_AS) {
            self.dialog = Some(FileDialog::new(
                DialogKind::SaveAs,
                self.doc.path.as_deref(),
            ));
        } else if take(&sc::SAVE) {
            self.save();
        }
        if take(&sc::NEW) {
            self.request(Pending::New);
        }
        if take(&sc::OPEN) {
            self.request(Pending::OpenDialog);
        }
        if take(&sc::QUIT) {
            self.request(Pending::Quit);
        }
        if take(&sc::RUN) {
            self.start_run(ctx);
        }
        if take(&sc::CANCEL_RUN) {
            self.run.cancel();
        }
        if take(&sc::FIT) {
            self.map.fit_pending = true;
        }
        if !typing {
            if take(&sc::REDO) || take(&sc::REDO_ALT) {
                self.redo();
            }
            if take(&sc::UNDO) {
                self.undo();
            }
            if take(&sc::DELETE) {
                self.delete_selection();
            }
        }
    }

    pub(super) fn menu_bar(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        let f = |s: &egui::KeyboardShortcut| ctx.format_shortcut(s);
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .add(egui::Button::new("New").shortcut_text(f(&sc::NEW)))
                    .clicked()
                {
                    self.request(Pending::New);
                }
                if ui
                    .add(egui::Button::new("Open…").shortcut_text(f(&sc::OPEN)))
                    .clicked()
                {
                    self.request(Pending::OpenDialog);
                }
                if ui
                    .add(egui::Button::new("Save").shortcut_text(f(&sc::SAVE)))
                    .clicked()
                {
                    self.save();
                }
                if ui
                    .add(egui::Button::new("Save As…").shortcut_text(f(&sc::SAVE_AS)))
                    .clicked()
                {
                    self.dialog = Some(FileDialog::new(
                        DialogKind::SaveAs,
                        self.doc.path.as_deref(),
                    ));
                }
                ui.separator();
                if ui
                    .add(egui::Button::new("Quit").shortcut_text(f(&sc::QUIT)))
                    .clicked()
                {
                    self.request(Pending::Quit);
                }
            });
            ui.menu_button("Edit", |ui| {
                let ul = self
                    .doc
                    .undo_label()
                    .map(|l| format!("Undo {l}"))
                    .unwrap_or("Undo".into());
                if ui
                    .add_enabled(
                        self.doc.can_undo(),
                        egui::Button::new(ul).shortcut_text(f(&sc::UNDO)),
                    )
                    .clicked()
                {
                    self.undo();
                }
                let rl = self
                    .doc
                    .redo_label()
                    .map(|l| format!("Redo {l}"))
                    .unwrap_or("Redo".into());
                if ui
                    .add_enabled(
                        self.doc.can_redo(),
                        egui::Button::new(rl).shortcut_text(f(&sc::REDO)),
                    )
                    .clicked()
                {
                    self.redo();
                }
                ui.separator();
                if ui
                    .add_enabled(
                        !matches!(self.selection, Selection::None | Selection::Airport(_)),
                        egui::Button::new("Delete selected").shortcut_text(f(&sc::DELETE)),
                    )
                    .clicked()
                {
                    self.delete_selection();
                }
            });
            ui.menu_button("View", |ui| {
                if ui
                    .add(egui::Button::new("Fit map to scene").shortcut_text(f(&sc::FIT)))
                    .clicked()
                {
                    self.map.fit_pending = true;
                }
                for (t, n) in [
                    (BottomTab::Profile, "Profile"),
                    (BottomTab::Run, "Run"),
                    (BottomTab::Results, "Results"),
                    (BottomTab::Sweep, "Sweep"),
                ] {
                    if ui.button(format!("Show {n}")).clicked() {
                        self.bottom_tab = t;
                    }
                }
            });
            ui.menu_button("Run", |ui| {
                if ui
                    .add_enabled(
                        !self.run.is_running(),
                        egui::Button::new("Run scene").shortcut_text(f(&sc::RUN)),
                    )
                    .clicked()
                {
                    let c = ui.ctx().clone();
                    self.start_run(&c);
                }
                if ui
                    .add_enabled(
                        self.run.is_running(),
                        egui::Button::new("Cancel run").shortcut_text(f(&sc::CANCEL_RUN)),
                    )
                    .clicked()
                {
                    self.run.cancel();
                }
            });
        });
    }

    pub(super) fn toolbar(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.label("Tool:");
            ui.selectable_value(&mut self.map.tool, Tool::Select, "Select / move");
            ui.selectable_value(&mut self.map.tool, Tool::AddWaypoint, "Add waypoint");
            ui.selectable_value(&mut self.map.tool, Tool::AddBuilding, "Add building");
            ui.separator();
            let title = match &self.doc.path {
                Some(p) => p.display().to_string(),
                None => "untitled".into(),
            };
            let dirty = if self.doc.is_dirty() { " •" } else { "" };
            ui.label(RichText::new(format!("{}{dirty}", title)).strong());
        });
    }

    pub(super) fn status_bar(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            if let Some(h) = &self.map.hover {
                ui.monospace(crate::map_view::format_hover(h));
                ui.separator();
            }
            match &self.validation.problem {
                Some(p) => {
                    ui.label(RichText::new(format!("⚠ {p}")).color(Color32::from_rgb(230, 80, 60)));
                }
                None => match &self.trim_check.result {
                    Some((i, msg)) => {
                        ui.label(
                            RichText::new(format!("⚠ segment {}: {msg}", i + 1))
                                .color(Color32::from_rgb(230, 80, 60)),
                        );
                    }
                    None => {
                        ui.label(
                            RichText::new("✔ scene valid").color(Color32::from_rgb(90, 200, 90)),
                        );
                    }
                },
            }
            for m in self.missing_files() {
                ui.label(RichText::new(format!("⚠ {m}")).color(Color32::from_rgb(230, 170, 40)));
            }
            if let Some(e) = &self.autosave.last_error {
                ui.label(RichText::new(e).color(Color32::from_rgb(230, 80, 60)));
            }
            if !self.status.is_empty() {
                ui.separator();
                ui.label(&self.status);
            }
        });
    }
}
