//! The terrain as a vehicle sees it: heights in the local frame, a display mesh and clearance
//! along a flown path, or nothing where the scene has no terrain (every query then says so).
//!
//! The local grid covers the scene's airports, waypoints and buildings plus a margin, at the
//! finest source's spacing, kept between 30 m and 90 m (coarser when the area is large, to stay
//! within a node budget). Grids are cached per process (keyed by sources, origin and extent), so
//! a sweep of hundreds of runs of one scene loads and resamples its terrain once.
//!
//! Clearance results say how much of the path was checked against each source resolution (by
//! 3-D path length), how much could not be checked, and which resolution the minimum came from;
//! a minimum read on a coarse grid (30″) carries [`COARSE_GRID_WARNING`].

use crate::frames::LocalFrame;
use crate::recorder::Mesh;
use crate::scenario::LoadedScene;
use crate::terrain::{COARSE_GRID_WARNING, LocalTerrain, Terrain};
use serde::Serialize;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

/// The share of a flown path checked against one source resolution (metrics
/// `terrain_coverage_by_resolution`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoverageShare {
    /// `1″`, `3″`, `30″` (geographic grids), `30 m` (projected), or `unknown`.
    pub resolution: String,
    /// Sample spacing of that resolution, m (`null` when unknown).
    pub cell_m: Option<f64>,
    /// Share of the path length, 0–1.
    pub fraction: f64,
    /// Path length checked against it, m.
    pub length_m: f64,
    /// Cells over 250 m (e.g. 30″): such a grid reads ridges low.
    pub coarse: bool,
}

/// Clearance of a flown path over the terrain.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Clearance {
    pub min_agl_m: Option<f64>,
    /// Resolution (e.g. `1″`, `30″`) of the terrain under the minimum.
    pub min_agl_resolution: Option<String>,
    /// Set when the minimum came from a coarse grid: [`COARSE_GRID_WARNING`].
    pub min_agl_warning: Option<String>,
    /// Fraction of the path length over terrain with data, 0–1.
    pub coverage: f64,
    /// The checked part by source resolution, finest first (fractions of the path length;
    /// they add up to `coverage`).
    pub by_resolution: Vec<CoverageShare>,
    pub checked_length_m: f64,
    /// Spacing of the local grid the path was checked on, m (0 without terrain).
    pub grid_spacing_m: f64,
    /// Human-readable note on what could be checked.
    pub note: String,
}

/// Terrain around the scene origin (or none).
#[derive(Debug, Clone, Default)]
pub struct TerrainView {
    grid: Option<Arc<LocalTerrain>>,
}

/// Margin around the scene's points, m.
const MARGIN_M: f64 = 15_000.0;
/// Coarsest preferred grid spacing, m (3″ ≈ 93 m DEMs are resampled at 90 m).
const SPACING_M: f64 = 90.0;
/// Finest grid spacing, m: the 1″ (≈ 31 m) DEMs' posting.
const MIN_SPACING_M: f64 = 30.0;
/// Node budget of a cached grid.
const MAX_NODES: f64 = 4.0e6;

type Key = (Vec<PathBuf>, u64, u64, i64, i64, i64, i64);

fn cache() -> &'static Mutex<HashMap<Key, Arc<LocalTerrain>>> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<LocalTerrain>>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

impl TerrainView {
    pub fn none() -> Self {
        Self { grid: None }
    }

    pub fn from_grid(grid: Arc<LocalTerrain>) -> Self {
        Self { grid: Some(grid) }
    }

    /// The terrain of a scene (its `terrain.sources`), around the scene origin. Missing or bad
    /// files are errors naming the file; a scene without sources has no terrain.
    pub fn for_scene(loaded: &LoadedScene) -> Result<Self, String> {
        let s = &loaded.scene;
        if s.terrain.sources.is_empty() {
            return Ok(Self::none());
        }
        let frame = LocalFrame::new(s.origin.lat_deg, s.origin.lon_deg);
        let mut pts: Vec<(f64, f64)> = vec![(0.0, 0.0)];
        pts.extend(
            s.airports
                .iter()
                .map(|a| frame.en_from_latlon(a.lat_deg, a.lon_deg)),
        );
        pts.extend(
            s.waypoints
                .iter()
                .map(|w| frame.en_from_latlon(w.lat_deg, w.lon_deg)),
        );
        pts.extend(s.buildings.iter().map(|b| (b.east_m, b.north_m)));
        let (mut e0, mut e1, mut n0, mut n1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (e, n) in pts {
            e0 = e0.min(e);
            e1 = e1.max(e);
            n0 = n0.min(n);
            n1 = n1.max(n);
        }
        let (e0, e1, n0, n1) = (e0 - MARGIN_M, e1 + MARGIN_M, n0 - MARGIN_M, n1 + MARGIN_M);
        let sources: Vec<PathBuf> = s
            .terrain
            .sources
            .iter()
            .map(|p| loaded.resolve(p))
            .collect();
        // The spacing follows from the sources and the extent, so they are the key.
        let key: Key = (
            sources.clone(),
            s.origin.lat_deg.to_bits(),
            s.origin.lon_deg.to_bits(),
            e0.round() as i64,
            e1.round() as i64,
            n0.round() as i64,
            n1.round() as i64,
        );
        if let Some(g) = cache().lock().map_err(|e| e.to_string())?.get(&key) {
            return Ok(Self::from_grid(g.clone()));
        }
        let terrain = Terrain::load(&sources)
            .map_err(|e| format!("{}: terrain.sources: {e}", loaded.path.display()))?;
        // The finest source's spacing (sources are finest first), within 30–90 m, then the budget.
        let preferred = terrain
            .sources()
            .first()
            .map_or(SPACING_M, |s| s.resolution().cell_m)
            .clamp(MIN_SPACING_M, SPACING_M);
        let nodes = ((e1 - e0) / preferred) * ((n1 - n0) / preferred);
        let spacing = if nodes > MAX_NODES {
            preferred * (nodes / MAX_NODES).sqrt()
        } else {
            preferred
        };
        let grid = LocalTerrain::build(&terrain, &frame, (e0, e1), (n0, n1), spacing)
            .map_err(|e| format!("{}: terrain: {e}", loaded.path.display()))?;
        let grid = Arc::new(grid);
        cache()
            .lock()
            .map_err(|e| e.to_string())?
            .insert(key, grid.clone());
        Ok(Self::from_grid(grid))
    }

    pub fn grid(&self) -> Option<&LocalTerrain> {
        self.grid.as_deref()
    }

    /// Height under a local east/north point, m MSL; `None` where there is no data.
    pub fn height_msl_m(&self, east_m: f64, north_m: f64) -> Option<f64> {
        self.grid
            .as_ref()
            .and_then(|g| g.height_msl_m(east_m, north_m))
    }

    pub fn display_mesh(&self, max_vertices: usize) -> Option<Mesh> {
        self.grid.as_ref().map(|g| g.display_mesh(max_vertices))
    }

    pub fn clearance(&self, path_enu_m: &[[f64; 3]]) -> Clearance {
        let total: f64 = path_enu_m
            .windows(2)
            .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
            .sum();
        let Some(g) = &self.grid else {
            return Clearance {
                note: format!(
                    "no terrain in this scene: none of the {:.1} km flown could be checked",
                    total / 1000.0
                ),
                ..Clearance::default()
            };
        };
        let r = g.clearance_along(path_enu_m);
        let by_resolution: Vec<CoverageShare> = r
            .checked_by_resolution
            .iter()
            .map(|c| CoverageShare {
                resolution: c
                    .resolution
                    .map_or_else(|| "unknown".to_owned(), |q| q.label()),
                cell_m: c.resolution.map(|q| q.cell_m),
                fraction: c.fraction,
                length_m: c.length_m,
                coarse: c.resolution.is_some_and(|q| q.is_coarse()),
            })
            .collect();
        let split = by_resolution
            .iter()
            .map(|c| format!("{} {:.1} %", c.resolution, 100.0 * c.fraction))
            .collect::<Vec<_>>()
            .join(", ");
        let mut note = if r.checked_fraction >= 0.9999 {
            format!(
                "the whole route ({:.1} km) was checked against the terrain on a {:.0} m grid: {split} (by path length)",
                r.total_length_m / 1000.0,
                g.spacing_m()
            )
        } else if r.checked_fraction > 0.0 {
            format!(
                "{:.1} of {:.1} km ({:.1} %) had terrain data, checked on a {:.0} m grid: {split} (by path length); the rest ({:.1} %) lies outside the terrain data and was not checked",
                r.checked_length_m / 1000.0,
                r.total_length_m / 1000.0,
                100.0 * r.checked_fraction,
                g.spacing_m(),
                100.0 * r.unchecked_fraction()
            )
        } else {
            format!(
                "none of the {:.1} km flown had terrain data: nothing was checked",
                r.total_length_m / 1000.0
            )
        };
        let min_agl_resolution = r.min_agl_resolution.map(|q| q.label());
        let min_agl_warning = r
            .min_agl_resolution
            .filter(|q| q.is_coarse())
            .map(|_| COARSE_GRID_WARNING.to_owned());
        if let (Some(m), Some(q)) = (r.min_agl_m, &min_agl_resolution) {
            note.push_str(&format!("; minimum clearance {m:.0} m over {q} data"));
            if let Some(w) = &min_agl_warning {
                note.push_str(&format!(" ({w})"));
            }
        }
        Clearance {
            min_agl_m: r.min_agl_m,
            min_agl_resolution,
            min_agl_warning,
            coverage: r.checked_fraction,
            by_resolution,
            checked_length_m: r.checked_length_m,
            grid_spacing_m: g.spacing_m(),
            note,
        }
    }
}
