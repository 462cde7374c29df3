//! Make a copy of a DEM as an int16 GeoTIFF (Deflate + horizontal predictor), optionally keeping
//! only every FACTOR-th sample in each direction and/or a latitude/longitude crop. The kept
//! samples are the original values (rounded to whole metres, which changes nothing for integer
//! sources; the largest rounding change is printed); nothing is averaged, filled or invented,
//! and voids stay no data (−32768). Used for `assets/terrain/` (see its PROVENANCE.md):
//!
//! ```text
//! cargo run -p voltwake-sim --no-default-features --example downsample_dem -- \
//!     ../shared/data/terrain/la/NASADEM_HGT_n34w119.tif \
//!     assets/terrain/la/NASADEM_HGT_n34w119_3arcsec.tif 3
//! cargo run -p voltwake-sim --no-default-features --example downsample_dem -- \
//!     ../shared/data/terrain/socal/md30_gmted_gmt.tif \
//!     assets/terrain/socal/gmted2010_md30_la_crop.tif 1 --crop 33.0 35.5 -119.5 -117.0
//! ```
//!
//! `--crop SOUTH NORTH WEST EAST` (degrees, geographic sources only) keeps the samples whose
//! centres lie in the box plus one more sample on each side (where the source has one), so the
//! whole box is inside the copy's footprint and bilinear queries in it see the same samples as
//! in the original.

use std::path::PathBuf;
use std::process::ExitCode;

use voltwake_sim::terrain::geotiff_write::write_geotiff_i16;
use voltwake_sim::terrain::{Crs, LoadOptions, Raster, Source};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: downsample_dem INPUT OUTPUT FACTOR [--crop SOUTH NORTH WEST EAST]";
    let (input, output, factor, crop) = match args.as_slice() {
        [i, o, f] => (i, o, f, None),
        [i, o, f, flag, s, n, w, e] if flag == "--crop" => {
            let deg = |v: &String| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| format!("--crop: `{v}` is not a number of degrees"))
            };
            (i, o, f, Some([deg(s)?, deg(n)?, deg(w)?, deg(e)?]))
        }
        _ => return Err(usage.to_owned()),
    };
    let factor: usize = match factor.parse() {
        Ok(f) if f >= 1 => f,
        _ => return Err(format!("FACTOR must be a whole number ≥ 1, got `{factor}`")),
    };
    // Keep the source's voids as voids: no filling in a copy.
    let opts = LoadOptions {
        fill_voids_max_dist_cells: 0,
        ..LoadOptions::default()
    };
    let src = Source::load(&PathBuf::from(input), &opts).map_err(|e| e.to_string())?;
    let r = src.raster();
    // Sample ranges kept (inclusive), before decimation.
    let (mut c0, mut c1, mut r0, mut r1) = (0usize, r.width - 1, 0usize, r.height - 1);
    if let Some([s, n, w, e]) = crop {
        if r.crs != Crs::Wgs84Geographic {
            return Err("--crop needs a geographic (EPSG:4326) source".to_owned());
        }
        if !(s < n && w < e) {
            return Err(format!(
                "--crop {s} {n} {w} {e}: need SOUTH < NORTH and WEST < EAST"
            ));
        }
        let (ca, ra) = r.col_row(w, n);
        let (cb, rb) = r.col_row(e, s);
        let clamp = |v: f64, hi: usize| v.clamp(0.0, hi as f64) as usize;
        c0 = clamp(ca.min(cb).ceil() - 1.0, r.width - 1);
        c1 = clamp(ca.max(cb).floor() + 1.0, r.width - 1);
        r0 = clamp(ra.min(rb).ceil() - 1.0, r.height - 1);
        r1 = clamp(ra.max(rb).floor() + 1.0, r.height - 1);
        if c1 <= c0 || r1 <= r0 {
            return Err(format!(
                "--crop {s} {n} {w} {e} does not overlap {input} (lat {:.4}..{:.4}, lon {:.4}..{:.4})",
                src.bounds().south_deg,
                src.bounds().north_deg,
                src.bounds().west_deg,
                src.bounds().east_deg
            ));
        }
    }
    let (span_c, span_r) = (c1 - c0, r1 - r0);
    if span_c % factor != 0 || span_r % factor != 0 {
        eprintln!(
            "note: {}×{} samples is not 1 + a multiple of {factor}; the last samples are dropped",
            span_c + 1,
            span_r + 1
        );
    }
    let (w, h) = (span_c / factor + 1, span_r / factor + 1);
    let mut hs = Vec::with_capacity(w * h);
    let mut worst_rounding_m = 0.0f32;
    for row in 0..h {
        for col in 0..w {
            let v = r
                .get(c0 + col * factor, r0 + row * factor)
                .unwrap_or(f32::NAN);
            if !v.is_nan() {
                worst_rounding_m = worst_rounding_m.max((v - v.round()).abs());
            }
            hs.push(v);
        }
    }
    let out = Raster::new(
        w,
        h,
        r.crs,
        (r.x0 + c0 as f64 * r.dx, r.y0 - r0 as f64 * r.dy),
        (r.dx * factor as f64, r.dy * factor as f64),
        hs,
    )?;
    write_geotiff_i16(&PathBuf::from(output), &out, src.info().raster_type)
        .map_err(|e| e.to_string())?;
    println!(
        "{} → {output}: {w}×{h} (columns {c0}..={c1}, rows {r0}..={r1}, every {factor}), {} no-data samples, largest rounding to whole metres {worst_rounding_m} m",
        src.description(),
        out.nodata_count()
    );
    Ok(())
}
