//! GeoTIFF height grids, read with the `tiff` crate.
//!
//! Georeferencing: ModelTiepoint (33922) + ModelPixelScale (33550), or a ModelTransformation
//! (34264) without rotation, or else a world file beside the image (`.tfw`, `.tifw`, `.wld`). The
//! CRS comes from the GeoKeyDirectory (34735): EPSG:4326, or WGS 84 / UTM (EPSG:326zz, 327zz).
//! GTRasterTypeGeoKey decides whether the tie point is a pixel corner (PixelIsArea, the default)
//! or a pixel centre (PixelIsPoint). Single band; int16, int32, uint16, float32, float64 samples;
//! strips or tiles; uncompressed, Deflate, LZW or PackBits, with any predictor the `tiff` crate
//! decodes (horizontal 2 and floating-point 3 included). A tiled cloud-optimised GeoTIFF is read
//! at full resolution (the first IFD that is not a reduced-resolution overview or a mask).

use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::{CompressionMethod, SampleFormat, Tag};

use super::error::TerrainError;
use super::mosaic::{LoadOptions, SourceFormat, SourceInfo};
use super::raster::{Crs, PLAUSIBLE_HEIGHT_M, Raster, RasterType};

/// Decoder memory limits: one strip/tile, one tag value. The whole image is bounded separately
/// by [`LoadOptions::max_cells`] before anything is decoded.
fn limits(opts: &LoadOptions) -> Limits {
    let mut l = Limits::default();
    // The decoded image (≤ max_cells samples of ≤ 8 bytes).
    l.decoding_buffer_size = (opts.max_cells.saturating_mul(8)).min(usize::MAX as u64) as usize;
    l.ifd_value_size = 16 << 20;
    l.intermediate_buffer_size = 256 << 20;
    l
}

/// The transform of a raster: CRS coordinates of the centre of pixel (0, 0) and spacings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transform {
    pub x0: f64,
    pub y0: f64,
    pub dx: f64,
    pub dy: f64,
}

/// Load a GeoTIFF height grid.
pub(crate) fn load(path: &Path, opts: &LoadOptions) -> Result<(Raster, SourceInfo), TerrainError> {
    let file = crate::input_file::open_regular(path).map_err(|e| TerrainError::io(path, e))?;
    let file_len = file
        .metadata()
        .map_err(|e| TerrainError::io(path, e))?
        .len();
    let reader = BufReader::new(file);
    let mut dec = Decoder::new(reader)
        .map_err(|e| TerrainError::from_tiff(path, e))?
        .with_limits(limits(opts));
    let tiff_err = |e| TerrainError::from_tiff(path, e);

    // Full-resolution image: skip reduced-resolution (bit 0) and mask (bit 2) sub-files.
    let mut ifd_index = 0usize;
    loop {
        let subfile: u32 = dec
            .find_tag_unsigned(Tag::NewSubfileType)
            .map_err(tiff_err)?
            .unwrap_or(0);
        if subfile & 0b101 == 0 {
            break;
        }
        if !dec.more_images() || ifd_index >= 64 {
            return Err(TerrainError::malformed(
                path,
                "no full-resolution image (every IFD is an overview or a mask)",
            ));
        }
        dec.next_image().map_err(tiff_err)?;
        ifd_index += 1;
    }

    let (w, h) = dec.dimensions().map_err(tiff_err)?;
    let cells = w as u64 * h as u64;
    if cells > opts.max_cells {
        return Err(TerrainError::TooLarge {
            path: path.to_path_buf(),
            width: w as u64,
            height: h as u64,
            cells,
            max_cells: opts.max_cells,
        });
    }
    if w < 2 || h < 2 {
        return Err(TerrainError::malformed(
            path,
            format!("image is {w}×{h}; a height grid needs at least 2×2 samples"),
        ));
    }

    let spp: u16 = dec
        .find_tag_unsigned(Tag::SamplesPerPixel)
        .map_err(tiff_err)?
        .unwrap_or(1);
    if spp != 1 {
        return Err(TerrainError::unsupported(
            path,
            format!("{spp} samples per pixel (a height grid has one band)"),
        ));
    }
    let bits: u16 = dec
        .find_tag_unsigned(Tag::BitsPerSample)
        .map_err(tiff_err)?
        .unwrap_or(1);
    let fmt_code: u16 = dec
        .find_tag_unsigned(Tag::SampleFormat)
        .map_err(tiff_err)?
        .unwrap_or(1);
    let sample_name = match (SampleFormat::from_u16(fmt_code), bits) {
        (Some(SampleFormat::Int), 16) => "int16",
        (Some(SampleFormat::Int), 32) => "int32",
        (Some(SampleFormat::Uint), 16) => "uint16",
        (Some(SampleFormat::IEEEFP), 32) => "float32",
        (Some(SampleFormat::IEEEFP), 64) => "float64",
        (f, b) => {
            let kind = match f {
                Some(SampleFormat::Int) => "signed integer",
                Some(SampleFormat::Uint) => "unsigned integer",
                Some(SampleFormat::IEEEFP) => "floating-point",
                Some(SampleFormat::Void) => "void",
                _ => "unknown-format",
            };
            return Err(TerrainError::unsupported(
                path,
                format!(
                    "sample type: {b}-bit {kind} (SampleFormat {fmt_code}); heights must be int16, int32, uint16, float32 or float64"
                ),
            ));
        }
    };
    let comp_code: u16 = dec
        .find_tag_unsigned(Tag::Compression)
        .map_err(tiff_err)?
        .unwrap_or(1);
    let comp_name = match CompressionMethod::from_u16(comp_code) {
        Some(CompressionMethod::None) => "uncompressed",
        Some(CompressionMethod::Deflate) | Some(CompressionMethod::OldDeflate) => "Deflate",
        Some(CompressionMethod::LZW) => "LZW",
        Some(CompressionMethod::PackBits) => "PackBits",
        Some(CompressionMethod::JPEG) | Some(CompressionMethod::ModernJPEG) => {
            return Err(TerrainError::unsupported(
                path,
                format!("compression: JPEG ({comp_code}) is lossy and not accepted for heights"),
            ));
        }
        _ => {
            return Err(TerrainError::unsupported(
                path,
                format!("compression code {comp_code} (supported: none, Deflate, LZW, PackBits)"),
            ));
        }
    };
    let predictor: u16 = dec
        .find_tag_unsigned(Tag::Predictor)
        .map_err(tiff_err)?
        .unwrap_or(1);
    if !(1..=3).contains(&predictor) {
        return Err(TerrainError::unsupported(
            path,
            format!("predictor {predictor} (supported: 1 none, 2 horizontal, 3 floating point)"),
        ));
    }
    let tiled = dec.find_tag(Tag::TileWidth).map_err(tiff_err)?.is_some();
    let layout = if tiled {
        let tw: u32 = dec
            .find_tag_unsigned(Tag::TileWidth)
            .map_err(tiff_err)?
            .unwrap_or(0);
        let th: u32 = dec
            .find_tag_unsigned(Tag::TileLength)
            .map_err(tiff_err)?
            .unwrap_or(0);
        format!("tiles {tw}×{th}")
    } else {
        "strips".to_owned()
    };

    // Georeferencing and CRS.
    let keys = match dec.find_tag(Tag::GeoKeyDirectoryTag).map_err(tiff_err)? {
        Some(v) => Some(parse_geokeys(path, &v.into_u16_vec().map_err(tiff_err)?)?),
        None => None,
    };
    let raster_type = match keys.as_ref().and_then(|k| k.raster_type) {
        None | Some(1) => RasterType::PixelIsArea,
        Some(2) => RasterType::PixelIsPoint,
        Some(v) => {
            return Err(TerrainError::malformed(
                path,
                format!("GTRasterTypeGeoKey = {v} (1 PixelIsArea or 2 PixelIsPoint)"),
            ));
        }
    };
    let tie = dec
        .find_tag(Tag::ModelTiepointTag)
        .map_err(tiff_err)?
        .map(|v| v.into_f64_vec())
        .transpose()
        .map_err(tiff_err)?;
    let scale = dec
        .find_tag(Tag::ModelPixelScaleTag)
        .map_err(tiff_err)?
        .map(|v| v.into_f64_vec())
        .transpose()
        .map_err(tiff_err)?;
    let matrix = dec
        .find_tag(Tag::ModelTransformationTag)
        .map_err(tiff_err)?
        .map(|v| v.into_f64_vec())
        .transpose()
        .map_err(tiff_err)?;
    let (transform, georef_from) = match transform_from_tags(
        path,
        tie.as_deref(),
        scale.as_deref(),
        matrix.as_deref(),
        raster_type,
    )? {
        Some(t) => (t, "GeoTIFF tags"),
        None => match world_file_beside(path) {
            Some(wf) => (read_world_file(&wf)?, "world file"),
            None => {
                return Err(TerrainError::no_georef(
                    path,
                    "no ModelTiepoint (33922) + ModelPixelScale (33550), no ModelTransformation (34264) and no world file (.tfw) beside it",
                ));
            }
        },
    };
    let Some(keys) = keys else {
        return Err(TerrainError::no_georef(
            path,
            "no GeoKeyDirectory (34735): the coordinate reference system is unknown",
        ));
    };
    let crs = crs_from_keys(path, &keys)?;
    if let Crs::Wgs84Geographic = crs {
        let (x1, y1) = (
            transform.x0 + (w - 1) as f64 * transform.dx,
            transform.y0 - (h - 1) as f64 * transform.dy,
        );
        let ok = |lat: f64, lon: f64| lat.abs() <= 90.5 && lon.abs() <= 540.0;
        if !ok(transform.y0, transform.x0) || !ok(y1, x1) {
            return Err(TerrainError::malformed(
                path,
                format!(
                    "geographic extent lon {:.4}..{x1:.4}, lat {y1:.4}..{:.4} is not on the Earth",
                    transform.x0, transform.y0
                ),
            ));
        }
    }

    let nodata: Option<f64> = match dec.find_tag(Tag::GdalNodata).map_err(tiff_err)? {
        Some(v) => {
            let s = v.into_string().map_err(tiff_err)?;
            let s = s.trim_matches(|c: char| c == '\0' || c.is_whitespace());
            match s.to_ascii_lowercase().as_str() {
                "nan" | "-nan" => Some(f64::NAN),
                t => Some(t.parse::<f64>().map_err(|_| {
                    TerrainError::malformed(
                        path,
                        format!("GDAL_NODATA (42113) `{s}` is not a number"),
                    )
                })?),
            }
        }
        None => None,
    };

    // Before decoding (which allocates the whole image): the declared strips/tiles must lie in
    // the file and could hold the declared image — uncompressed exactly, compressed within a
    // 4096:1 ratio (above LZW's and Deflate's maxima) — so a small hostile file cannot make the
    // decoder allocate for a large image it does not hold.
    let (off_tag, cnt_tag) = if tiled {
        (Tag::TileOffsets, Tag::TileByteCounts)
    } else {
        (Tag::StripOffsets, Tag::StripByteCounts)
    };
    let offsets = dec.get_tag_u64_vec(off_tag).map_err(tiff_err)?;
    let counts = dec.get_tag_u64_vec(cnt_tag).map_err(tiff_err)?;
    if offsets.len() != counts.len() || offsets.is_empty() {
        return Err(TerrainError::malformed(
            path,
            format!(
                "{} data offsets but {} byte counts",
                offsets.len(),
                counts.len()
            ),
        ));
    }
    let mut stored = 0u64;
    for (&o, &c) in offsets.iter().zip(&counts) {
        if o.saturating_add(c) > file_len {
            return Err(TerrainError::truncated(
                path,
                format!(
                    "image data at bytes {o}..{} runs past the end of the file ({file_len} bytes)",
                    o.saturating_add(c)
                ),
            ));
        }
        stored = stored.saturating_add(c);
    }
    let needed = cells * (bits as u64 / 8);
    let max_ratio = if comp_code == 1 { 1 } else { 4096 };
    if stored.saturating_mul(max_ratio) < needed {
        return Err(TerrainError::truncated(
            path,
            format!(
                "declares {w}×{h} {sample_name} samples ({needed} bytes) but stores only {stored} bytes of {comp_name} image data"
            ),
        ));
    }

    // Decode. Uncompressed data past the end of the file is a truncation.
    let img = dec.read_image().map_err(|e| match e {
        tiff::TiffError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            TerrainError::truncated(
                path,
                format!("image data runs past the end of the file ({file_len} bytes)"),
            )
        }
        e => TerrainError::from_tiff(path, e),
    })?;
    let n = w as usize * h as usize;
    let mut implausible = 0usize;
    let (lo, hi) = PLAUSIBLE_HEIGHT_M;
    let mut conv = |v: f64, is_nodata: bool| -> f32 {
        if is_nodata || !v.is_finite() {
            f32::NAN
        } else if v < lo || v > hi {
            implausible += 1;
            f32::NAN
        } else {
            v as f32
        }
    };
    let nd_eq = |v: f64| nodata.is_some_and(|nd| v == nd);
    let heights: Vec<f32> = match img {
        DecodingResult::I16(v) if v.len() >= n => v[..n]
            .iter()
            .map(|&x| conv(x as f64, x == i16::MIN || nd_eq(x as f64)))
            .collect(),
        DecodingResult::I32(v) if v.len() >= n => v[..n]
            .iter()
            .map(|&x| conv(x as f64, nd_eq(x as f64)))
            .collect(),
        DecodingResult::U16(v) if v.len() >= n => v[..n]
            .iter()
            .map(|&x| conv(x as f64, nd_eq(x as f64)))
            .collect(),
        DecodingResult::F32(v) if v.len() >= n => {
            // A float32 GDAL_NODATA may be written in more digits than float32 holds.
            let nd32 = nodata.map(|d| d as f32);
            v[..n]
                .iter()
                .map(|&x| conv(x as f64, Some(x) == nd32 || nd_eq(x as f64)))
                .collect()
        }
        DecodingResult::F64(v) if v.len() >= n => {
            v[..n].iter().map(|&x| conv(x, nd_eq(x))).collect()
        }
        _ => {
            return Err(TerrainError::malformed(
                path,
                "decoded image does not match its declared size or sample type",
            ));
        }
    };
    let mut raster = Raster::new(
        w as usize,
        h as usize,
        crs,
        (transform.x0, transform.y0),
        (transform.dx, transform.dy),
        heights,
    )
    .map_err(|e| TerrainError::malformed(path, e))?;
    let void_cells = raster.nodata_count();
    let filled_cells = raster.fill_voids(opts.fill_voids_max_dist_cells);
    let info = SourceInfo {
        path: path.to_path_buf(),
        format: SourceFormat::GeoTiff,
        encoding: format!(
            "{sample_name}, {layout}, {comp_name}{}",
            if predictor > 1 {
                format!(" + predictor {predictor}")
            } else {
                String::new()
            }
        ),
        raster_type,
        georeferenced_from: georef_from.to_owned(),
        void_cells,
        filled_cells,
        implausible_cells: implausible,
    };
    Ok((raster, info))
}

/// GeoKeys this loader reads (inline SHORT values only).
#[derive(Debug, Default, Clone, PartialEq)]
pub(crate) struct GeoKeys {
    pub model_type: Option<u16>,
    pub raster_type: Option<u16>,
    pub geographic_type: Option<u16>,
    pub geodetic_datum: Option<u16>,
    pub angular_units: Option<u16>,
    pub projected_cs: Option<u16>,
    pub linear_units: Option<u16>,
}

pub(crate) fn parse_geokeys(path: &Path, d: &[u16]) -> Result<GeoKeys, TerrainError> {
    if d.len() < 4 {
        return Err(TerrainError::malformed(
            path,
            "GeoKeyDirectory (34735) shorter than its 4-value header",
        ));
    }
    if d[0] != 1 {
        return Err(TerrainError::unsupported(
            path,
            format!("GeoKeyDirectory version {}", d[0]),
        ));
    }
    let count = d[3] as usize;
    if d.len() < 4 + 4 * count {
        return Err(TerrainError::malformed(
            path,
            format!(
                "GeoKeyDirectory (34735) declares {count} keys but holds {} values",
                d.len()
            ),
        ));
    }
    let mut k = GeoKeys::default();
    for e in d[4..4 + 4 * count].chunks_exact(4) {
        let (id, loc, n, val) = (e[0], e[1], e[2], e[3]);
        if loc != 0 || n != 1 {
            continue; // doubles or ASCII (citations, ellipsoid parameters): not needed
        }
        match id {
            1024 => k.model_type = Some(val),
            1025 => k.raster_type = Some(val),
            2048 => k.geographic_type = Some(val),
            2050 => k.geodetic_datum = Some(val),
            2054 => k.angular_units = Some(val),
            3072 => k.projected_cs = Some(val),
            3076 => k.linear_units = Some(val),
            _ => {}
        }
    }
    Ok(k)
}

pub(crate) fn crs_from_keys(path: &Path, k: &GeoKeys) -> Result<Crs, TerrainError> {
    let model = k.model_type.or(if k.projected_cs.is_some() {
        Some(1)
    } else if k.geographic_type.is_some() {
        Some(2)
    } else {
        None
    });
    match model {
        Some(1) => {
            let Some(pcs) = k.projected_cs else {
                return Err(TerrainError::no_georef(
                    path,
                    "projected model without a ProjectedCSTypeGeoKey (3072)",
                ));
            };
            if let Some(u) = k.linear_units
                && u != 9001
            {
                return Err(TerrainError::unsupported(
                    path,
                    format!("projected linear unit EPSG:{u} (only metres, EPSG:9001)"),
                ));
            }
            match pcs {
                32601..=32660 => Ok(Crs::Utm {
                    zone: (pcs - 32600) as u8,
                    north: true,
                }),
                32701..=32760 => Ok(Crs::Utm {
                    zone: (pcs - 32700) as u8,
                    north: false,
                }),
                32767 => Err(TerrainError::unsupported(
                    path,
                    "user-defined projected CRS (only WGS 84 / UTM, EPSG:326zz and 327zz)",
                )),
                c => Err(TerrainError::unsupported(
                    path,
                    format!("projected CRS EPSG:{c} (only WGS 84 / UTM, EPSG:326zz and 327zz)"),
                )),
            }
        }
        Some(2) => {
            if let Some(u) = k.angular_units
                && u != 9102
                && u != 9122
            {
                return Err(TerrainError::unsupported(
                    path,
                    format!("geographic angular unit EPSG:{u} (only degrees, EPSG:9102)"),
                ));
            }
            match (k.geographic_type, k.geodetic_datum) {
                (Some(4326), _) | (None | Some(32767), Some(6326)) => Ok(Crs::Wgs84Geographic),
                (Some(c), _) => Err(TerrainError::unsupported(
                    path,
                    format!("geographic CRS EPSG:{c} (only WGS 84, EPSG:4326)"),
                )),
                (None, _) => Err(TerrainError::no_georef(
                    path,
                    "geographic model without a GeographicTypeGeoKey (2048)",
                )),
            }
        }
        Some(3) => Err(TerrainError::unsupported(
            path,
            "geocentric model (GTModelType 3)",
        )),
        Some(m) => Err(TerrainError::malformed(
            path,
            format!("GTModelTypeGeoKey = {m}"),
        )),
        None => Err(TerrainError::no_georef(
            path,
            "GeoKeyDirectory names no model type, geographic or projected CRS",
        )),
    }
}

/// Transform from GeoTIFF tags; `Ok(None)` when the tags are absent.
pub(crate) fn transform_from_tags(
    path: &Path,
    tie: Option<&[f64]>,
    scale: Option<&[f64]>,
    matrix: Option<&[f64]>,
    raster_type: RasterType,
) -> Result<Option<Transform>, TerrainError> {
    // Raster coordinate of a pixel centre relative to its index.
    let off = match raster_type {
        RasterType::PixelIsArea => 0.5,
        RasterType::PixelIsPoint => 0.0,
    };
    let t = match (tie, scale, matrix) {
        (Some(tp), Some(sc), _) => {
            if tp.len() < 6 || sc.len() < 2 {
                return Err(TerrainError::malformed(
                    path,
                    format!(
                        "ModelTiepoint has {} values (6 needed), ModelPixelScale {} (3 needed)",
                        tp.len(),
                        sc.len()
                    ),
                ));
            }
            if tp.len() > 6 {
                return Err(TerrainError::unsupported(
                    path,
                    format!(
                        "{} tie points (only one tie point with a pixel scale)",
                        tp.len() / 6
                    ),
                ));
            }
            let (i, j, x, y) = (tp[0], tp[1], tp[3], tp[4]);
            let (sx, sy) = (sc[0], sc[1]);
            Transform {
                x0: x + (off - i) * sx,
                y0: y - (off - j) * sy,
                dx: sx,
                dy: sy,
            }
        }
        (_, _, Some(m)) => {
            if m.len() < 16 {
                return Err(TerrainError::malformed(
                    path,
                    format!("ModelTransformation has {} values (16 needed)", m.len()),
                ));
            }
            if m[1] != 0.0 || m[4] != 0.0 {
                return Err(TerrainError::unsupported(
                    path,
                    "rotated or sheared ModelTransformation",
                ));
            }
            Transform {
                x0: m[3] + m[0] * off,
                y0: m[7] + m[5] * off,
                dx: m[0],
                dy: -m[5],
            }
        }
        (Some(_), None, None) => {
            return Err(TerrainError::unsupported(
                path,
                "ModelTiepoint without ModelPixelScale (tie-point warping)",
            ));
        }
        _ => return Ok(None),
    };
    check_transform(path, t).map(Some)
}

fn check_transform(path: &Path, t: Transform) -> Result<Transform, TerrainError> {
    let ok = [t.x0, t.y0, t.dx, t.dy].iter().all(|v| v.is_finite()) && t.dx > 0.0 && t.dy != 0.0;
    if ok {
        Ok(t)
    } else {
        Err(TerrainError::malformed(
            path,
            format!(
                "pixel spacing ({}, {}) or origin ({}, {}) is not usable (spacing must be finite, x positive, y non-zero)",
                t.dx, t.dy, t.x0, t.y0
            ),
        ))
    }
}

/// A world file beside `path`: same stem with `.tfw`, `.tifw` or `.wld` (either case).
pub(crate) fn world_file_beside(path: &Path) -> Option<PathBuf> {
    for ext in ["tfw", "TFW", "tifw", "TIFW", "wld", "WLD"] {
        let p = path.with_extension(ext);
        if p.is_file() {
            return Some(p);
        }
    }
    None
}

/// Read a world file: six numbers A, D, B, E, C, F; C, F are the centre of the upper-left pixel.
pub(crate) fn read_world_file(path: &Path) -> Result<Transform, TerrainError> {
    let mut text = String::new();
    let f = crate::input_file::open_regular(path).map_err(|e| TerrainError::io(path, e))?;
    // A world file is six short lines; refuse anything large before reading it.
    let mut f = f.take(4096);
    f.read_to_string(&mut text)
        .map_err(|e| TerrainError::malformed(path, format!("not a text world file: {e}")))?;
    let vals: Vec<f64> = text
        .split_whitespace()
        .map(|s| s.parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| TerrainError::malformed(path, format!("world file value: {e}")))?;
    if vals.len() != 6 {
        return Err(TerrainError::malformed(
            path,
            format!("world file has {} values (6 needed)", vals.len()),
        ));
    }
    let (a, d, b, e, c, f) = (vals[0], vals[1], vals[2], vals[3], vals[4], vals[5]);
    if d != 0.0 || b != 0.0 {
        return Err(TerrainError::unsupported(path, "rotated world file"));
    }
    check_transform(
        path,
        Transform {
            x0: c,
            y0: f,
            dx: a,
            dy: -e,
        },
    )
}

/// Whether the first bytes are a TIFF (classic or BigTIFF) header.
pub(crate) fn has_tiff_magic(path: &Path) -> bool {
    let Ok(mut f) = crate::input_file::open_regular(path) else {
        return false;
    };
    let mut b = [0u8; 4];
    if f.read_exact(&mut b).is_err() {
        return false;
    }
    matches!(&b, b"II*\0" | b"MM\0*" | b"II+\0" | b"MM\0+")
}
