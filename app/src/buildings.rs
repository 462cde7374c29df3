//! Building (vertiport) inspector: position, heading, size, airwake table attachment and a
//! slice of the attached table as a heat map.

use crate::airwake_view::AirwakePreview;
use crate::commands::Command;
use crate::widgets::{NumSpec, num_field, opt_num_field};
use egui::Ui;
use std::path::Path;
use voltwake_sim::scenario::{AirwakeAttachment, Building, Scene};

pub fn building_ui(
    ui: &mut Ui,
    scene: &Scene,
    index: usize,
    scene_path: &Path,
    preview: &mut AirwakePreview,
) -> Vec<Command> {
    let mut out = Vec::new();
    let Some(b) = scene.buildings.get(index) else {
        return out;
    };
    let set = |building: Building, field: &'static str| Command::SetBuilding {
        index,
        building,
        field,
    };
    ui.heading(format!("Building {}", b.name));
    egui::Grid::new(("bldg", index))
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("Name");
            let mut name = b.name.clone();
            let r = ui.text_edit_singleline(&mut name);
            if r.changed() && !name.trim().is_empty() {
                let mut n = b.clone();
                n.name = name.trim().to_owned();
                out.push(set(n, "name"));
            }
            ui.end_row();
            let specs: [(NumSpec, f64, &'static str); 6] = [
                (
                    NumSpec::new("East", "m", -1.0e6, 1.0e6),
                    b.east_m,
                    "position",
                ),
                (
                    NumSpec::new("North", "m", -1.0e6, 1.0e6),
                    b.north_m,
                    "position",
                ),
                (
                    NumSpec::new("Length", "m", 0.5, 2000.0),
                    b.length_m,
                    "length",
                ),
                (NumSpec::new("Width", "m", 0.5, 2000.0), b.width_m, "width"),
                (
                    NumSpec::new("Height", "m", 0.5, 1000.0),
                    b.height_m,
                    "height",
                ),
                (
                    NumSpec::new("Heading", "deg true", -360.0, 360.0),
                    b.heading_deg,
                    "heading",
                ),
            ];
            for (k, (spec, v, field)) in specs.into_iter().enumerate() {
                if let Some(nv) = num_field(ui, (index, k), spec, v) {
                    let mut n = b.clone();
                    match k {
                        0 => n.east_m = nv,
                        1 => n.north_m = nv,
                        2 => n.length_m = nv,
                        3 => n.width_m = nv,
                        4 => n.height_m = nv,
                        _ => n.heading_deg = nv,
                    }
                    out.push(set(n, field));
                }
            }
            if let Some(v) = opt_num_field(
                ui,
                index,
                NumSpec::new("Base elevation", "m MSL (empty: terrain)", -500.0, 9000.0),
                b.base_alt_msl_m,
            ) {
                let mut n = b.clone();
                n.base_alt_msl_m = v;
                out.push(set(n, "base elevation"));
            }
        });
    ui.separator();
    ui.strong("Airwake table");
    let id = ui.make_persistent_id(("airwake-path", index));
    let mut path_text: String = ui.data(|d| d.get_temp(id)).unwrap_or_else(|| {
        b.airwake
            .as_ref()
            .map(|a| a.table.display().to_string())
            .unwrap_or_default()
    });
    ui.horizontal(|ui| {
        ui.label("File");
        ui.text_edit_singleline(&mut path_text);
        if ui.button("Attach").clicked() && !path_text.trim().is_empty() {
            let mut n = b.clone();
            n.airwake = Some(AirwakeAttachment {
                table: path_text.trim().into(),
                scale_with_wind: b.airwake.as_ref().is_none_or(|a| a.scale_with_wind),
                // finer tables belong to the table they were baked with
                nested: Vec::new(),
            });
            out.push(set(n, "airwake"));
        }
        if b.airwake.is_some() && ui.button("Detach").clicked() {
            let mut n = b.clone();
            n.airwake = None;
            out.push(set(n, "airwake"));
            path_text.clear();
        }
    });
    ui.data_mut(|d| d.insert_temp(id, path_text));
    if let Some(a) = &b.airwake {
        let mut scale = a.scale_with_wind;
        if ui
            .checkbox(&mut scale, "Scale and rotate with the scene wind")
            .changed()
        {
            let mut n = b.clone();
            n.airwake = Some(AirwakeAttachment {
                scale_with_wind: scale,
                ..a.clone()
            });
            out.push(set(n, "airwake scaling"));
        }
        let full = voltwake_sim::assets::resolve_relative(scene_path, &a.table);
        preview.ui(ui, &full, b, &scene.wind);
    }
    ui.separator();
    if ui.button("Delete building").clicked() {
        out.push(Command::DeleteBuilding { index });
    }
    out
}
