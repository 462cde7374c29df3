//! Map markers (waypoint discs with a ring) drawn as textured quads from a tiny atlas of
//! anti-aliased discs, all in one mesh. A tessellated circle with a stroke is about a hundred
//! feathered triangles; hundreds of them (a survey route) cost more frame time on a software
//! renderer (Mesa llvmpipe sets up every triangle) than the rest of the map. A quad is two.

use egui::{Color32, Mesh, Pos2, Rect, TextureHandle, TextureOptions, pos2, vec2};

/// Outer radius of a waypoint marker (the ring's outside), points.
pub const RING_OUTER_R_PT: f32 = 7.0;
/// Radius of its fill (the ring's inside), points.
pub const FILL_R_PT: f32 = 5.0;

/// Discs of the marker radii rasterised for the current pixels-per-point (cheap to clone).
#[derive(Clone)]
pub struct DiscAtlas {
    tex: TextureHandle,
    pixels_per_point: f32,
    /// Texture coordinates and side (points) of each disc, in the order of `RADII_PT`.
    discs: [(Rect, f32); 2],
}

const RADII_PT: [f32; 2] = [RING_OUTER_R_PT, FILL_R_PT];

/// An RGBA image (white, coverage in alpha) holding discs of the given radii (pixels) side by
/// side, and each one's cell: x offset and side length, pixels.
pub fn disc_image(radii_px: &[f32]) -> (egui::ColorImage, Vec<(usize, usize)>) {
    let cells: Vec<usize> = radii_px
        .iter()
        .map(|r| 2 * (r + 1.0).ceil() as usize + 1)
        .collect();
    let width: usize = cells.iter().sum();
    let height = cells.iter().copied().max().unwrap_or(1);
    let mut rgba = vec![0u8; width * height * 4];
    let mut placed = Vec::new();
    let mut x0 = 0;
    for (&r, &w) in radii_px.iter().zip(&cells) {
        let c = w as f32 / 2.0;
        for y in 0..w {
            for x in 0..w {
                let d = ((x as f32 + 0.5 - c).powi(2) + (y as f32 + 0.5 - c).powi(2)).sqrt();
                let coverage = (r + 0.5 - d).clamp(0.0, 1.0);
                let i = (y * width + x0 + x) * 4;
                rgba[i..i + 4].copy_from_slice(&[255, 255, 255, (coverage * 255.0).round() as u8]);
            }
        }
        placed.push((x0, w));
        x0 += w;
    }
    (
        egui::ColorImage::from_rgba_unmultiplied([width, height], &rgba),
        placed,
    )
}

impl std::fmt::Debug for DiscAtlas {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DiscAtlas")
            .field("texture", &self.tex.id())
            .field("pixels_per_point", &self.pixels_per_point)
            .finish()
    }
}

impl DiscAtlas {
    /// The atlas for `ctx`'s current scale, made (again) when the scale changed.
    pub fn ensure<'a>(slot: &'a mut Option<DiscAtlas>, ctx: &egui::Context) -> &'a DiscAtlas {
        let ppp = ctx.pixels_per_point();
        if slot.as_ref().is_none_or(|a| a.pixels_per_point != ppp) {
            let radii_px = RADII_PT.map(|r| r * ppp);
            let (image, placed) = disc_image(&radii_px);
            let [w, h] = image.size;
            let tex = ctx.load_texture("map-marker-discs", image, TextureOptions::LINEAR);
            let disc = |k: usize| {
                let (x0, side) = placed[k];
                let uv = Rect::from_min_max(
                    pos2(x0 as f32 / w as f32, 0.0),
                    pos2((x0 + side) as f32 / w as f32, side as f32 / h as f32),
                );
                (uv, side as f32 / ppp)
            };
            *slot = Some(DiscAtlas {
                tex,
                pixels_per_point: ppp,
                discs: [disc(0), disc(1)],
            });
        }
        slot.as_ref().expect("made above")
    }

    pub fn mesh(&self) -> Mesh {
        Mesh::with_texture(self.tex.id())
    }

    /// A waypoint marker: a `ring`-coloured disc with a `fill`-coloured centre.
    pub fn add_marker(&self, mesh: &mut Mesh, center: Pos2, fill: Color32, ring: Color32) {
        for ((uv, side), color) in self.discs.iter().zip([ring, fill]) {
            let rect = Rect::from_center_size(center, vec2(*side, *side));
            mesh.add_rect_with_uv(rect, *uv, color);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discs_cover_their_area_with_a_soft_edge() {
        let r = 7.0_f32;
        let (img, placed) = disc_image(&[r, 5.0]);
        assert_eq!(placed.len(), 2);
        let (x0, side) = placed[0];
        assert_eq!(x0, 0);
        // Coverage summed over the cell is the disc's area (the edge is anti-aliased, not cut).
        let mut sum = 0.0;
        for y in 0..side {
            for x in 0..side {
                sum += img.pixels[y * img.size[0] + x].a() as f64 / 255.0;
            }
        }
        let area = std::f64::consts::PI * (r as f64).powi(2);
        assert!((sum - area).abs() / area < 0.02, "{sum} vs {area}");
        // Opaque in the middle, clear in the corner, partial on the rim.
        let at = |x: usize, y: usize| img.pixels[y * img.size[0] + x].a();
        assert_eq!(at(side / 2, side / 2), 255);
        assert_eq!(at(0, 0), 0);
        let rim = at(side / 2 + r as usize, side / 2);
        assert!(rim > 0 && rim < 255, "{rim}");
        // The second disc sits right of the first and is smaller.
        assert_eq!(placed[1].0, side);
        assert!(placed[1].1 < side);
    }

    #[test]
    fn a_marker_is_two_quads() {
        let ctx = egui::Context::default();
        let mut slot = None;
        let atlas = DiscAtlas::ensure(&mut slot, &ctx);
        let mut mesh = atlas.mesh();
        atlas.add_marker(&mut mesh, pos2(50.0, 50.0), Color32::WHITE, Color32::RED);
        assert_eq!(mesh.indices.len(), 12);
        assert_eq!(mesh.vertices.len(), 8);
        // The ring's quad is the larger and is drawn first (the fill on top).
        let side = |q: &[egui::epaint::Vertex]| q[1].pos.x - q[0].pos.x;
        assert!(side(&mesh.vertices[0..4]) > side(&mesh.vertices[4..8]));
        assert_eq!(mesh.vertices[0].color, Color32::RED);
    }
}
