//! Terrain: digital elevation models (GeoTIFF, SRTM `.hgt`), mosaics, local height grids,
//! parry3d height fields for clearance and impact queries, and display meshes.
//!
//! # Formats
//! * **GeoTIFF** ([`geotiff`], read with the `tiff` crate): one band of int16, int32, uint16,
//!   float32 or float64 samples; strips or tiles; uncompressed, Deflate, LZW or PackBits, with
//!   the horizontal (2) or floating-point (3) predictor (both decoded by `tiff` 0.11, checked by
//!   tests on hand-built files). A cloud-optimised GeoTIFF is read at full resolution (first IFD
//!   that is neither an overview nor a mask). Multi-band, 8-bit, 64-bit integer, JPEG-compressed
//!   and other layouts are refused with an `Unsupported` error naming the file.
//! * **SRTM `.hgt`** ([`srtm`]): 1201² (3″) or 3601² (1″) big-endian int16, rows north → south,
//!   outer samples on whole degrees; the south-west corner is taken from the file name.
//!
//! # Georeferencing conventions
//! * GeoTIFF: ModelTiepoint (33922) + ModelPixelScale (33550), or ModelTransformation (34264)
//!   without rotation; if neither is present, a world file beside the image (`.tfw`, `.tifw`,
//!   `.wld`; its C, F are the centre of the upper-left pixel). Internal tags take precedence over a
//!   world file (as GDAL does). The CRS must come from the GeoKeyDirectory (34735):
//!   EPSG:4326, or WGS 84 / UTM EPSG:326zz (north) / 327zz (south), projected with the `utm`
//!   crate (round trip better than 1 cm, northing on the central meridian within 1 cm of
//!   0.9996 × Karney's meridian arc — see the tests).
//! * GTRasterTypeGeoKey: **PixelIsArea** (1, the default) — the tie point is the outer corner of
//!   the first pixel, so sample centres sit half a pixel in; **PixelIsPoint** (2) — the tie point
//!   is the first sample itself. Internally every grid stores the CRS position of the centre of
//!   sample (0, 0) and the spacings ([`raster::Raster`]).
//! * A source's footprint is the pixel-area view: half a spacing beyond the outer samples. Heights
//!   are bilinear between sample centres; in the outer half-cell border the edge samples are
//!   used, so adjacent tiles (e.g. Copernicus tiles, which omit the shared edge) join without a
//!   gap. Geographic longitudes are compared modulo 360°.
//! * Heights are taken as metres above mean sea level (the shipped DEMs are EGM96/EGM2008
//!   orthometric heights); see [`crate::frames`] for the local frame (east/north metres of the
//!   tangent plane, vertical kept as altitude MSL).
//!
//! # No-data rules (heights are never invented)
//! * No data: the GDAL_NODATA (42113) value, −32768 in int16 (SRTM voids), NaN/∞, and values
//!   outside [`raster::PLAUSIBLE_HEIGHT_M`] (−11,000 to 9,000 m).
//! * Voids are no data, never heights: nothing is filled by default. [`Raster::fill_voids`]
//!   (inverse-distance fill of void regions within [`LoadOptions::fill_voids_max_dist_cells`]
//!   cells of data) remains for looking at one source alone; a mosaic of several files refuses
//!   it. Void counts are reported per source ([`SourceInfo`]).
//! * A bilinear query returns `None` if a sample carrying weight is no data, and outside every
//!   footprint.
//!
//! # Mosaics across resolutions
//! A [`Terrain`] keeps its sources sorted by [`Resolution`] (sample spacing), finest first,
//! whatever order a scene lists them in (equal spacings keep the listed order). At each point
//! the finest source that covers it *and has data there* answers ([`Terrain::sample`] also
//! says which); a void or the edge of a fine tile falls through to the next, coarser source;
//! none → `None`. [`LocalTerrain`] keeps, per node, the resolution it was read from, and every
//! [`ClearanceReport`] gives the share of the path checked against each resolution
//! ([`ResolutionCoverage`]) and the resolution under its minimum clearance. A grid coarser than
//! [`COARSE_CELL_M`] (e.g. GMTED2010's 30″) reads ridges low: reports say so
//! ([`COARSE_GRID_WARNING`]) next to a margin that came from one.
//! * [`LocalTerrain`] keeps NaN nodes; cells touching one are removed from its parry3d height
//!   field, so no-data is never ground; clearance reports say how much of a path had data.
//!
//! # Clearance
//! [`LocalTerrain::clearance_along`] measures AGL against the bilinear surface (exact minimum per
//! grid cell) and finds the first impact against the parry3d height field's triangles (two per
//! cell over the same nodes; within a cell the two surfaces differ by at most
//! |h00 + h11 − h10 − h01| / 4). A path that starts on the ground should use
//! [`LocalTerrain::clearance_along_with_tolerance`]. See [`clearance`].
//!
//! # Limits (hostile files)
//! Declared image sizes over [`LoadOptions::max_cells`] (default 40 M samples) are refused
//! before any sample is decoded, as are strips/tiles that lie outside the file or hold too few
//! bytes for the declared image; the `tiff` decoder runs with memory [`tiff::decoder::Limits`]
//! on strips, tiles and tag values; truncated, corrupt or inconsistent files give an error naming
//! the file and the problem, never a panic. Local grids are refused over a node budget
//! ([`local::DEFAULT_MAX_CELLS`], 16 M).
//!
//! # Main entry points
//! * [`Terrain::load`], [`Terrain::empty`], [`Terrain::height_msl_m`], [`Terrain::covers`],
//!   [`Terrain::sources`] ([`Source::bounds`], [`Source::description`]).
//! * [`LocalTerrain::build`], [`LocalTerrain::height_msl_m`],
//!   [`LocalTerrain::height_field`] / [`LocalTerrain::height_field_pose`],
//!   [`LocalTerrain::clearance_along`] → [`ClearanceReport`],
//!   [`LocalTerrain::display_mesh`], [`LocalTerrain::hillshade_rgba`].
//! * [`geotiff_write::write_geotiff_i16`] (makes the shipped assets; `sim/examples/downsample_dem.rs`).

pub mod clearance;
pub mod error;
pub mod geotiff;
pub mod geotiff_write;
pub mod local;
pub mod mesh;
pub mod mosaic;
pub mod raster;
pub mod srtm;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_local;
#[cfg(test)]
pub(crate) mod tiff_builder;

pub use clearance::{ClearanceReport, Impact, ResolutionCoverage};
pub use error::TerrainError;
pub use local::LocalTerrain;
pub use mesh::{HillshadeOptions, hillshade_value, hypsometric_rgb};
pub use mosaic::{
    COARSE_CELL_M, COARSE_GRID_WARNING, GeoBounds, LoadOptions, Resolution, Source, SourceFormat,
    SourceInfo, Terrain,
};
pub use raster::{Crs, Raster, RasterType};
