//! [`Terrain`]: a mosaic of height sources; at each point the finest source (smallest sample
//! spacing) with data there wins, whatever the order the sources were listed in.

use std::path::{Path, PathBuf};

use super::error::TerrainError;
use super::raster::{Crs, Raster, RasterType};
use super::{geotiff, srtm};

/// How sources are read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadOptions {
    /// Largest grid accepted (width × height samples); larger declared sizes are refused before
    /// any sample is read. The default (40 M) holds three 1″ tiles' worth of samples.
    pub max_cells: u64,
    /// Void regions whose every cell is within this many cells (Chebyshev) of data are filled by
    /// inverse-distance weighting; regions reaching farther stay no data. 0 (the default)
    /// disables filling: voids are no data, never heights. Filling is for looking at a single
    /// source on its own; a [`Terrain`] of several sources refuses it ([`Terrain::load_with`]),
    /// because a filled void would hide the coarser source's real data under it.
    pub fill_voids_max_dist_cells: usize,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            max_cells: 40_000_000,
            fill_voids_max_dist_cells: 0,
        }
    }
}

/// Sample spacing above which a grid is *coarse*: its cells are wider than the ridges and
/// summits of the terrain they smooth, so it reads them low (GMTED2010 at 30″ ≈ 925 m reads
/// peaks 100–260 m low in southern California). A clearance margin computed on a coarse grid
/// is flagged ([`COARSE_GRID_WARNING`]). 3″ (≈ 93 m) is not coarse; 30″ is.
pub const COARSE_CELL_M: f64 = 250.0;

/// What a report says next to a clearance margin that came from a coarse grid.
pub const COARSE_GRID_WARNING: &str = "a coarse grid (cells over 250 m; e.g. 30″) reads ridges low (GMTED2010 30″ peaks read 100–260 m low): the true margin may be smaller";

/// Mean Earth radius (IUGG), m: converts a geographic grid's latitude spacing to metres.
const EARTH_MEAN_RADIUS_M: f64 = 6_371_008.8;

/// A source's grid resolution: its sample spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Sample spacing along a meridian (between rows), m. For geographic grids: the latitude
    /// spacing × the mean Earth radius (1″ ≈ 30.9 m, 3″ ≈ 92.7 m, 30″ ≈ 926.6 m).
    pub cell_m: f64,
    /// The latitude spacing in arc-seconds for geographic grids; `None` for projected ones.
    pub arcsec: Option<f64>,
}

impl Resolution {
    /// The resolution of a raster (its row spacing).
    pub fn of_raster(r: &Raster) -> Self {
        match r.crs {
            Crs::Wgs84Geographic => Self {
                cell_m: r.dy.abs().to_radians() * EARTH_MEAN_RADIUS_M,
                arcsec: Some(r.dy.abs() * 3600.0),
            },
            Crs::Utm { .. } => Self {
                cell_m: r.dy.abs(),
                arcsec: None,
            },
        }
    }

    /// Short name: `1″`, `3″`, `30″` for geographic grids, `30 m` for projected ones.
    pub fn label(&self) -> String {
        match self.arcsec {
            Some(a) if (a - a.round()).abs() < 0.01 => format!("{a:.0}″"),
            Some(a) => format!("{a:.2}″"),
            None => format!("{:.0} m", self.cell_m),
        }
    }

    /// Whether the grid is coarse (cells over [`COARSE_CELL_M`]), so it reads ridges low.
    pub fn is_coarse(&self) -> bool {
        self.cell_m > COARSE_CELL_M
    }

    /// Ordering key: spacing in millimetres (equal for the same nominal spacing written in
    /// different ways, e.g. an `.hgt` tile's 1/3600° and a GeoTIFF's 0.000277…°).
    pub(crate) fn key(&self) -> i64 {
        (self.cell_m * 1000.0).round() as i64
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceFormat {
    GeoTiff,
    SrtmHgt,
}

/// What a loader found in a file.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceInfo {
    pub path: PathBuf,
    pub format: SourceFormat,
    /// Sample type, layout and compression, e.g. `float32, tiles 1024×1024, Deflate + predictor 3`.
    pub encoding: String,
    pub raster_type: RasterType,
    /// `GeoTIFF tags`, `world file` or `file name`.
    pub georeferenced_from: String,
    /// No-data cells as read (nodata value, −32768 voids, NaN, implausible values).
    pub void_cells: usize,
    /// Of those, cells filled from neighbours (see [`LoadOptions::fill_voids_max_dist_cells`]).
    pub filled_cells: usize,
    /// Values outside [`super::raster::PLAUSIBLE_HEIGHT_M`], counted among the voids.
    pub implausible_cells: usize,
}

/// A latitude/longitude box (degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoBounds {
    pub south_deg: f64,
    pub north_deg: f64,
    pub west_deg: f64,
    pub east_deg: f64,
}

impl GeoBounds {
    #[inline]
    pub fn contains(&self, lat_deg: f64, lon_deg: f64) -> bool {
        lat_deg >= self.south_deg
            && lat_deg <= self.north_deg
            && lon_deg >= self.west_deg
            && lon_deg <= self.east_deg
    }
}

/// One loaded height grid with its provenance.
#[derive(Debug, Clone)]
pub struct Source {
    raster: Raster,
    info: SourceInfo,
    bounds: GeoBounds,
}

impl Source {
    /// Wrap a raster (e.g. built in code) as a source.
    pub fn new(raster: Raster, info: SourceInfo) -> Self {
        let bounds = geo_bounds(&raster);
        Self {
            raster,
            info,
            bounds,
        }
    }

    /// Load one file: `.hgt` is SRTM; anything else must be a TIFF (checked by its header).
    pub fn load(path: &Path, opts: &LoadOptions) -> Result<Self, TerrainError> {
        let meta = std::fs::metadata(path).map_err(|e| TerrainError::io(path, e))?;
        if meta.is_dir() {
            return Err(TerrainError::unsupported(
                path,
                "directory (name the terrain files)",
            ));
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let (raster, info) = if ext == "hgt" {
            srtm::load(path, opts)?
        } else if geotiff::has_tiff_magic(path) {
            geotiff::load(path, opts)?
        } else if meta.len() < 8 {
            return Err(TerrainError::truncated(
                path,
                format!("{} bytes: too short for a TIFF header", meta.len()),
            ));
        } else {
            return Err(TerrainError::unsupported(
                path,
                "file format: not a TIFF (no II*/MM* header) and not an SRTM .hgt",
            ));
        };
        Ok(Self::new(raster, info))
    }

    pub fn raster(&self) -> &Raster {
        &self.raster
    }
    pub fn info(&self) -> &SourceInfo {
        &self.info
    }
    pub fn path(&self) -> &Path {
        &self.info.path
    }
    /// Latitude/longitude box enclosing the footprint (for UTM sources, of the projected footprint).
    pub fn bounds(&self) -> GeoBounds {
        self.bounds
    }
    /// No-data cells left after void filling.
    pub fn nodata_cells(&self) -> usize {
        self.info.void_cells - self.info.filled_cells
    }

    /// The grid's resolution (its sample spacing).
    pub fn resolution(&self) -> Resolution {
        Resolution::of_raster(&self.raster)
    }

    /// One line describing the source, e.g. for logs and the editor.
    pub fn description(&self) -> String {
        let r = &self.raster;
        let b = self.bounds;
        let name = self
            .info
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.info.path.display().to_string());
        let (fmt, rt) = match (self.info.format, self.info.raster_type) {
            (SourceFormat::GeoTiff, RasterType::PixelIsArea) => ("GeoTIFF", "PixelIsArea"),
            (SourceFormat::GeoTiff, RasterType::PixelIsPoint) => ("GeoTIFF", "PixelIsPoint"),
            (SourceFormat::SrtmHgt, _) => ("SRTM .hgt", "PixelIsPoint"),
        };
        let range = match r.min_max_m() {
            Some((lo, hi)) => format!("{lo:.0}..{hi:.0} m"),
            None => "no data".to_owned(),
        };
        format!(
            "{name}: {fmt} {}×{} {} ({} grid, ~{:.0} m), EPSG:{} {rt} (from {}), lat {:.4}..{:.4}, lon {:.4}..{:.4}, heights {range}, {} void cells ({} filled, {} left as no data)",
            r.width,
            r.height,
            self.info.encoding,
            self.resolution().label(),
            self.resolution().cell_m,
            r.crs.epsg(),
            self.info.georeferenced_from,
            b.south_deg,
            b.north_deg,
            b.west_deg,
            b.east_deg,
            self.info.void_cells,
            self.info.filled_cells,
            self.nodata_cells(),
        )
    }

    /// CRS coordinates of a latitude/longitude, with geographic longitudes brought into the
    /// raster's range.
    #[inline]
    fn xy(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        match self.raster.crs {
            Crs::Wgs84Geographic => {
                let mut lon = lon_deg;
                if lon < self.bounds.west_deg {
                    lon += 360.0;
                } else if lon > self.bounds.east_deg {
                    lon -= 360.0;
                }
                (lon, lat_deg)
            }
            crs => crs.xy_from_latlon(lat_deg, lon_deg),
        }
    }

    #[inline]
    fn in_bounds(&self, lat_deg: f64, lon_deg: f64) -> bool {
        let b = &self.bounds;
        let lon = if lon_deg < b.west_deg {
            lon_deg + 360.0
        } else if lon_deg > b.east_deg {
            lon_deg - 360.0
        } else {
            lon_deg
        };
        b.contains(lat_deg, lon)
    }

    /// Whether the point is inside this source's footprint (data or not).
    #[inline]
    pub fn covers(&self, lat_deg: f64, lon_deg: f64) -> bool {
        if !self.in_bounds(lat_deg, lon_deg) {
            return false;
        }
        let (x, y) = self.xy(lat_deg, lon_deg);
        self.raster.covers_xy(x, y)
    }

    /// Bilinear height (m MSL); `None` outside the footprint or over no data.
    #[inline]
    pub fn height_msl_m(&self, lat_deg: f64, lon_deg: f64) -> Option<f64> {
        if !self.in_bounds(lat_deg, lon_deg) {
            return None;
        }
        let (x, y) = self.xy(lat_deg, lon_deg);
        self.raster.sample_xy(x, y)
    }
}

/// Lat/lon box of a raster's footprint; projected footprints are traced along their edges.
fn geo_bounds(r: &Raster) -> GeoBounds {
    let (xa, xb, ya, yb) = r.footprint_xy();
    match r.crs {
        Crs::Wgs84Geographic => GeoBounds {
            south_deg: ya,
            north_deg: yb,
            west_deg: xa,
            east_deg: xb,
        },
        crs => {
            let mut b = GeoBounds {
                south_deg: f64::INFINITY,
                north_deg: f64::NEG_INFINITY,
                west_deg: f64::INFINITY,
                east_deg: f64::NEG_INFINITY,
            };
            const N: usize = 64;
            for k in 0..=N {
                let t = k as f64 / N as f64;
                let x = xa + (xb - xa) * t;
                let y = ya + (yb - ya) * t;
                for (px, py) in [(x, ya), (x, yb), (xa, y), (xb, y)] {
                    if let Some((lat, lon)) = crs.latlon_from_xy(px, py) {
                        b.south_deg = b.south_deg.min(lat);
                        b.north_deg = b.north_deg.max(lat);
                        b.west_deg = b.west_deg.min(lon);
                        b.east_deg = b.east_deg.max(lon);
                    }
                }
            }
            // Edges of a transverse-Mercator footprint bulge slightly between samples: pad by
            // 1e-4° (≈ 10 m); the exact footprint test is done in CRS coordinates anyway.
            b.south_deg -= 1e-4;
            b.north_deg += 1e-4;
            b.west_deg -= 1e-4;
            b.east_deg += 1e-4;
            b
        }
    }
}

/// Terrain heights from several sources, finest first. At a point, the finest source (smallest
/// [`Resolution::cell_m`]) that covers it *and has data there* gives the height, so a coarse
/// source backs up a fine one's voids and the area beyond its footprint; where none has data
/// the answer is `None` — heights are never invented. Sources are kept sorted by resolution
/// whatever order they are listed or pushed in; sources of the same resolution (e.g. adjacent
/// 1″ tiles) keep their listed order, which decides only their shared edge.
#[derive(Debug, Clone, Default)]
pub struct Terrain {
    sources: Vec<Source>,
}

impl Terrain {
    /// No terrain: every query is `None`.
    pub fn empty() -> Self {
        Self::default()
    }

    /// Load files with [`LoadOptions::default`] (no void filling).
    pub fn load(paths: &[PathBuf]) -> Result<Self, TerrainError> {
        Self::load_with(paths, &LoadOptions::default())
    }

    /// Load files (then ordered finest first). Void filling
    /// ([`LoadOptions::fill_voids_max_dist_cells`] > 0) is refused for more than one file: in a
    /// mosaic a void must fall through to the next source, not be filled.
    pub fn load_with(paths: &[PathBuf], opts: &LoadOptions) -> Result<Self, TerrainError> {
        if paths.len() > 1 && opts.fill_voids_max_dist_cells > 0 {
            return Err(TerrainError::Mosaic {
                detail: format!(
                    "void filling (fill_voids_max_dist_cells = {}) is refused for a mosaic of {} files: a void falls through to the next, coarser source instead",
                    opts.fill_voids_max_dist_cells,
                    paths.len()
                ),
            });
        }
        // Decoding a DEM is most of a terrain scene's start-up: the files in parallel, kept in
        // the given order (the first bad file in that order is the one reported).
        let loaded: Vec<Result<Source, TerrainError>> = {
            use rayon::prelude::*;
            paths.par_iter().map(|p| Source::load(p, opts)).collect()
        };
        let sources = loaded.into_iter().collect::<Result<Vec<_>, _>>()?;
        Ok(Self::from_sources(sources))
    }

    /// A mosaic of already-built sources (ordered finest first; ties keep the given order).
    pub fn from_sources(mut sources: Vec<Source>) -> Self {
        sources.sort_by_key(|s| s.resolution().key());
        Self { sources }
    }

    /// Add a source at its place by resolution (after the sources of the same resolution).
    pub fn push(&mut self, source: Source) {
        let k = source.resolution().key();
        let at = self.sources.partition_point(|s| s.resolution().key() <= k);
        self.sources.insert(at, source);
    }

    /// The sources, finest first.
    pub fn sources(&self) -> &[Source] {
        &self.sources
    }

    pub fn is_empty(&self) -> bool {
        self.sources.is_empty()
    }

    /// One line per source, finest first.
    pub fn descriptions(&self) -> Vec<String> {
        self.sources.iter().map(Source::description).collect()
    }

    /// Bilinear height (m MSL) at a WGS-84 latitude/longitude; `None` = no data.
    #[inline]
    pub fn height_msl_m(&self, lat_deg: f64, lon_deg: f64) -> Option<f64> {
        self.sample(lat_deg, lon_deg).map(|(h, _)| h)
    }

    /// Height (m MSL) and the index (into [`Terrain::sources`]) of the source that gave it: the
    /// finest with data at the point; `None` = no source has data there.
    #[inline]
    pub fn sample(&self, lat_deg: f64, lon_deg: f64) -> Option<(f64, usize)> {
        self.sources
            .iter()
            .enumerate()
            .find_map(|(i, s)| s.height_msl_m(lat_deg, lon_deg).map(|h| (h, i)))
    }

    /// Height (m MSL) and the resolution of the source that gave it.
    pub fn sample_with_resolution(&self, lat_deg: f64, lon_deg: f64) -> Option<(f64, Resolution)> {
        self.sample(lat_deg, lon_deg)
            .map(|(h, i)| (h, self.sources[i].resolution()))
    }

    /// Whether some source's footprint contains the point (it may still be a void there).
    pub fn covers(&self, lat_deg: f64, lon_deg: f64) -> bool {
        self.sources.iter().any(|s| s.covers(lat_deg, lon_deg))
    }

    /// Lat/lon box enclosing every source; `None` when empty.
    pub fn bounds(&self) -> Option<GeoBounds> {
        let mut it = self.sources.iter().map(Source::bounds);
        let first = it.next()?;
        Some(it.fold(first, |a, b| GeoBounds {
            south_deg: a.south_deg.min(b.south_deg),
            north_deg: a.north_deg.max(b.north_deg),
            west_deg: a.west_deg.min(b.west_deg),
            east_deg: a.east_deg.max(b.east_deg),
        }))
    }
}
