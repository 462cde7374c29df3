//! SRTM `.hgt` tiles: a square grid of big-endian int16 heights (m), 1201² samples (3″) or
//! 3601² (1″), rows from north to south, the outer samples on the whole-degree lines. The
//! south-west corner comes from the file name (`N37W122.hgt`: 37° N, 122° W). −32768 = void.

use std::io::Read;
use std::path::Path;

use super::error::TerrainError;
use super::mosaic::{LoadOptions, SourceFormat, SourceInfo};
use super::raster::{Crs, Raster, RasterType};

/// Sizes of SRTM tiles: (samples per side, file bytes).
const SIZES: [(usize, u64); 2] = [(1201, 1201 * 1201 * 2), (3601, 3601 * 3601 * 2)];

/// South-west corner (lat, lon) of a tile from its file name, e.g. `N37W122`, `s05e110.hgt`,
/// `N37W123_raw_with_voids.hgt` (the first seven characters).
pub fn corner_from_name(path: &Path) -> Option<(i32, i32)> {
    let name = path.file_name()?.to_str()?;
    let b = name.as_bytes();
    if b.len() < 7 {
        return None;
    }
    let digits = |s: &[u8]| -> Option<i32> {
        if s.iter().all(|c| c.is_ascii_digit()) {
            std::str::from_utf8(s).ok()?.parse().ok()
        } else {
            None
        }
    };
    let lat = digits(&b[1..3])?;
    let lon = digits(&b[4..7])?;
    let lat = match b[0].to_ascii_uppercase() {
        b'N' => lat,
        b'S' => -lat,
        _ => return None,
    };
    let lon = match b[3].to_ascii_uppercase() {
        b'E' => lon,
        b'W' => -lon,
        _ => return None,
    };
    if !(-90..90).contains(&lat) || !(-180..=179).contains(&lon) {
        return None;
    }
    Some((lat, lon))
}

pub(crate) fn load(path: &Path, opts: &LoadOptions) -> Result<(Raster, SourceInfo), TerrainError> {
    let Some((lat_sw, lon_sw)) = corner_from_name(path) else {
        return Err(TerrainError::no_georef(
            path,
            "an SRTM .hgt tile is located by its file name (e.g. N37W122.hgt), and this name is not one",
        ));
    };
    let file = crate::input_file::open_regular(path).map_err(|e| TerrainError::io(path, e))?;
    let len = file
        .metadata()
        .map_err(|e| TerrainError::io(path, e))?
        .len();
    let Some(&(n, bytes)) = SIZES.iter().find(|(_, b)| *b == len) else {
        let what = format!(
            "{len} bytes; an SRTM tile is exactly {} bytes (3″, 1201×1201) or {} bytes (1″, 3601×3601)",
            SIZES[0].1, SIZES[1].1
        );
        return Err(if len < SIZES[1].1 {
            TerrainError::truncated(path, what)
        } else {
            TerrainError::malformed(path, what)
        });
    };
    if (n * n) as u64 > opts.max_cells {
        return Err(TerrainError::TooLarge {
            path: path.to_path_buf(),
            width: n as u64,
            height: n as u64,
            cells: (n * n) as u64,
            max_cells: opts.max_cells,
        });
    }
    let mut raw = Vec::with_capacity(bytes as usize);
    file.take(bytes)
        .read_to_end(&mut raw)
        .map_err(|e| TerrainError::io(path, e))?;
    if raw.len() as u64 != bytes {
        return Err(TerrainError::truncated(
            path,
            format!("read {} of {bytes} bytes", raw.len()),
        ));
    }
    let heights: Vec<f32> = raw
        .chunks_exact(2)
        .map(|b| {
            let v = i16::from_be_bytes([b[0], b[1]]);
            if v == i16::MIN { f32::NAN } else { v as f32 }
        })
        .collect();
    let step = 1.0 / (n - 1) as f64;
    let mut raster = Raster::new(
        n,
        n,
        Crs::Wgs84Geographic,
        (lon_sw as f64, lat_sw as f64 + 1.0),
        (step, step),
        heights,
    )
    .map_err(|e| TerrainError::malformed(path, e))?;
    let void_cells = raster.nodata_count();
    let filled_cells = raster.fill_voids(opts.fill_voids_max_dist_cells);
    let info = SourceInfo {
        path: path.to_path_buf(),
        format: SourceFormat::SrtmHgt,
        encoding: format!("int16 big-endian, {}″", if n == 1201 { 3 } else { 1 }),
        raster_type: RasterType::PixelIsPoint,
        georeferenced_from: "file name".to_owned(),
        void_cells,
        filled_cells,
        implausible_cells: 0,
    };
    Ok((raster, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn names() {
        assert_eq!(
            corner_from_name(&PathBuf::from("a/N37W122.hgt")),
            Some((37, -122))
        );
        assert_eq!(
            corner_from_name(&PathBuf::from("s05e110.hgt")),
            Some((-5, 110))
        );
        assert_eq!(
            corner_from_name(&PathBuf::from("N37W123_raw_with_voids.hgt")),
            Some((37, -123))
        );
        assert_eq!(corner_from_name(&PathBuf::from("X37W122.hgt")), None);
        assert_eq!(corner_from_name(&PathBuf::from("N3xW122.hgt")), None);
        assert_eq!(corner_from_name(&PathBuf::from("N95W122.hgt")), None);
        assert_eq!(corner_from_name(&PathBuf::from("N3.hgt")), None);
    }
}
