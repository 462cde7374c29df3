//! Map labels: text with a dark halo so it reads over any terrain, placed so that none overlaps
//! another.

use egui::{Color32, Pos2, Rect, vec2};

/// Map text (bottom-left at `pos`) with a dark halo so it reads over any terrain; returns the
/// screen rectangle it covers.
pub fn text_with_halo(painter: &egui::Painter, pos: Pos2, text: &str, color: Color32) -> Rect {
    let galley = label_galley(painter, text);
    let rect = label_rect(pos, &galley);
    paint_label(painter, rect, galley, color);
    rect
}

fn label_galley(painter: &egui::Painter, text: &str) -> std::sync::Arc<egui::Galley> {
    painter.layout_no_wrap(
        text.to_owned(),
        egui::FontId::proportional(13.0),
        Color32::WHITE,
    )
}

fn label_rect(pos: Pos2, galley: &egui::Galley) -> Rect {
    egui::Align2::LEFT_BOTTOM.anchor_size(pos, galley.size())
}

fn paint_label(
    painter: &egui::Painter,
    rect: Rect,
    galley: std::sync::Arc<egui::Galley>,
    color: Color32,
) {
    for d in [vec2(1.0, 1.0), vec2(-1.0, -1.0)] {
        painter.galley_with_override_text_color(rect.min + d, galley.clone(), Color32::BLACK);
    }
    painter.galley_with_override_text_color(rect.min, galley, color);
}

/// Places map labels so that none overlaps another: a dense route (a survey pattern of
/// hundreds of legs) stays readable instead of becoming a smear of names.
#[derive(Default)]
pub struct LabelPlacer {
    taken: Vec<Rect>,
}

impl LabelPlacer {
    /// Draw `text` unless it would overlap a label already placed (`force` draws it anyway).
    /// Returns whether it was drawn.
    pub fn place(
        &mut self,
        painter: &egui::Painter,
        pos: Pos2,
        text: &str,
        color: Color32,
        force: bool,
    ) -> bool {
        let galley = label_galley(painter, text);
        let rect = label_rect(pos, &galley);
        if !self.try_take(rect, force) {
            return false;
        }
        paint_label(painter, rect, galley, color);
        true
    }

    /// Claim `rect` (plus a 2-point margin) if it is free or `force`d.
    pub fn try_take(&mut self, rect: Rect, force: bool) -> bool {
        let r = rect.expand(2.0);
        if !force && self.taken.iter().any(|t| t.intersects(r)) {
            return false;
        }
        self.taken.push(r);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn labels_do_not_overlap_unless_forced() {
        let mut p = LabelPlacer::default();
        let a = Rect::from_min_size(pos2(0.0, 0.0), vec2(40.0, 14.0));
        assert!(p.try_take(a, false));
        // Overlapping (or within the margin): refused.
        assert!(!p.try_take(a.translate(vec2(30.0, 5.0)), false));
        assert!(!p.try_take(a.translate(vec2(41.0, 0.0)), false));
        // Clear of it: placed.
        assert!(p.try_take(a.translate(vec2(50.0, 0.0)), false));
        // The selected waypoint's label is always drawn.
        assert!(p.try_take(a.translate(vec2(10.0, 0.0)), true));
    }
}
