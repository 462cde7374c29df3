//! Adapter over the simulator's terrain (`voltwake_sim::terrain`): load the DEM mosaic, resample
//! it onto a local grid around the scene origin and shade it (hillshade × hypsometric tint, the
//! terrain module's `hillshade_rgba`), and answer height queries from the mosaic itself.

use crate::terrain_layer::{EnImage, HeightQuery};
use std::path::PathBuf;
use std::sync::Arc;
use voltwake_sim::frames::LocalFrame;
use voltwake_sim::terrain::{HillshadeOptions, LocalTerrain, Resolution, Terrain};

struct MosaicHeights(Terrain);

impl HeightQuery for MosaicHeights {
    fn height_msl_m(&self, lat_deg: f64, lon_deg: f64) -> Option<f64> {
        self.0.height_msl_m(lat_deg, lon_deg)
    }
    fn resolution_at(&self, lat_deg: f64, lon_deg: f64) -> Option<Resolution> {
        self.0
            .sample_with_resolution(lat_deg, lon_deg)
            .map(|(_, r)| r)
    }
}

/// Load `paths` (all exist), return one shaded image per source (at most `max_px` a side;
/// coarsest first, so finer images are drawn over coarser ones) and a height query over the
/// whole mosaic (finest source with data wins).
pub fn load(
    paths: &[PathBuf],
    max_px: usize,
    frame: &LocalFrame,
    problems: &mut Vec<String>,
) -> Result<(Vec<EnImage>, Arc<dyn HeightQuery>), String> {
    let mut sources = Vec::new();
    for p in paths {
        match Terrain::load(std::slice::from_ref(p)) {
            Ok(t) => sources.push(t),
            Err(e) => problems.push(format!("terrain: {e}")),
        }
    }
    if sources.is_empty() {
        return Err(problems.join("; "));
    }
    // Coarsest first: the map draws images in order, so the finest ends up on top.
    sources.sort_by(|a, b| {
        let cell = |t: &Terrain| t.sources().first().map_or(0.0, |s| s.resolution().cell_m);
        cell(b).total_cmp(&cell(a))
    });
    let mut images = Vec::new();
    for t in &sources {
        let Some(b) = t.bounds() else { continue };
        // The source's footprint in local metres (bounding box of its corners and edge midpoints).
        let mut e = (f64::MAX, f64::MIN);
        let mut n = (f64::MAX, f64::MIN);
        for (la, lo) in [
            (b.south_deg, b.west_deg),
            (b.south_deg, b.east_deg),
            (b.north_deg, b.west_deg),
            (b.north_deg, b.east_deg),
            (b.south_deg, 0.5 * (b.west_deg + b.east_deg)),
            (b.north_deg, 0.5 * (b.west_deg + b.east_deg)),
        ] {
            let (x, y) = frame.en_from_latlon(la, lo);
            e = (e.0.min(x), e.1.max(x));
            n = (n.0.min(y), n.1.max(y));
        }
        // A few cells of margin: the grid may get one more sample than extent / spacing, and
        // the texture must stay within `max_px` (the GPU's limit).
        let cells = max_px.saturating_sub(4).max(16);
        let spacing = ((e.1 - e.0).max(n.1 - n.0) / cells as f64).max(1.0);
        let local = LocalTerrain::build_with_max_cells(t, frame, e, n, spacing, max_px * max_px)
            .map_err(|err| format!("terrain: {err}"))?;
        let (nx, ny) = local.size();
        let rgba = local.hillshade_rgba(nx, ny, &HillshadeOptions::default());
        let (e0, e1) = local.east_range_m();
        let (n0, n1) = local.north_range_m();
        images.push(EnImage {
            width: nx,
            height: ny,
            rgba,
            east_min_m: e0,
            east_max_m: e1,
            north_min_m: n0,
            north_max_m: n1,
        });
    }
    let mut all = Terrain::empty();
    for t in sources {
        for s in t.sources() {
            all.push(s.clone());
        }
    }
    Ok((images, Arc::new(MosaicHeights(all))))
}
