//! `voltwake size-hybrid SCENE --hf 0.1:0.9:9`: the hybrid-electric sizing sweep (SPEC §5) over
//! the hybridisation factor for the four architectures; prints a table and writes `sizing.json`
//! and `sizing.png` (endurance and energy masses vs HF) to `--out`.

use anyhow::Context;
use std::path::PathBuf;
use voltwake_sim::mission::hybrid_sizing::{SizingSweep, parse_hf_range, sweep};
use voltwake_sim::powertrain::hybrid::Architecture;

#[derive(clap::Args, Debug)]
pub struct SizeHybridArgs {
    /// Scene with a `[hybrid]` mission whose aircraft asset has a `[sizing]` section.
    pub scene: PathBuf,
    /// Hybridisation factors HF = P_EM/(P_EM + P_ICE): `LO:HI:N` or a comma list, each in 0–1.
    #[arg(long, default_value = "0.1:0.9:9")]
    pub hf: String,
    /// Folder for `sizing.json` and `sizing.png`.
    #[arg(long, default_value = "out/size-hybrid")]
    pub out: PathBuf,
    /// Do not write the PNG plot.
    #[arg(long)]
    pub no_plot: bool,
}

pub fn run(args: &SizeHybridArgs) -> anyhow::Result<()> {
    let loaded = voltwake_sim::scenario::load_scene(&args.scene)?;
    voltwake_sim::scenario::hybrid::validate(&loaded)?;
    let hfs = parse_hf_range(&args.hf)?;
    // the engine map's Willans fit (R² of the regression over the engine's test points)
    let asset_path = loaded.resolve(&loaded.scene.aircraft.asset);
    let asset = voltwake_sim::vehicle::hybrid::HybridAircraftAsset::load(&asset_path)?;
    if let Some(e) = asset.resolve_engine(&asset_path, None)?
        && let (Some(fit), Some(map)) = (&e.fit, &e.map)
    {
        println!(
            "engine map `{}`: Willans fit over {} test points, R² = {:.4} (RMS {:.3} bar)",
            map.name,
            fit.n_points,
            fit.r_squared,
            fit.rmse_pa * 1e-5
        );
    }
    let s = sweep(
        &loaded,
        &hfs,
        &voltwake_sim::vehicle::hybrid::default_battery_factory,
    )?;
    print_table(&s);
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let json_path = args.out.join("sizing.json");
    voltwake_sim::assets::write_atomic(&json_path, serde_json::to_string_pretty(&s)?.as_bytes())
        .with_context(|| format!("cannot write {}", json_path.display()))?;
    println!("wrote {}", json_path.display());
    if !args.no_plot {
        let png_path = args.out.join("sizing.png");
        let bytes = plot_png(&s)?;
        voltwake_sim::assets::write_atomic(&png_path, &bytes)
            .with_context(|| format!("cannot write {}", png_path.display()))?;
        println!("wrote {}", png_path.display());
    }
    Ok(())
}

fn print_table(s: &SizingSweep) {
    println!(
        "Hybrid sizing: {}  (MTOM {:.1} kg, mission peak shaft power {:.2} kW)",
        s.scene,
        s.takeoff_mass_kg,
        s.peak_shaft_power_w * 1e-3
    );
    println!(
        "{:<9} {:>5} {:>7} {:>7} {:>9} {:>8} {:>8} {:>10} {:>9}  note",
        "arch", "HF", "EM kW", "ICE kW", "prop kg", "fuel kg", "batt kg", "endur. h", "range km"
    );
    for r in &s.results {
        let hf = match r.architecture {
            Architecture::Electric | Architecture::Gasoline => format!("({:.0})", r.hf),
            _ => format!("{:.2}", r.hf),
        };
        println!(
            "{:<9} {:>5} {:>7.2} {:>7.2} {:>9.2} {:>8.2} {:>8.2} {:>10.2} {:>9.0}  {}",
            r.architecture.name(),
            hf,
            r.motor_power_w * 1e-3,
            r.engine_power_w * 1e-3,
            r.propulsion_mass_kg,
            r.fuel_mass_kg + r.fuel_system_mass_kg,
            r.battery_mass_kg,
            r.endurance_s / 3600.0,
            r.range_m * 1e-3,
            if r.feasible {
                String::new()
            } else {
                format!("infeasible: {}", r.note)
            }
        );
    }
    println!("(electric and gasoline have fixed HF 1 and 0; their rows repeat for each HF asked)");
}

fn color(a: Architecture) -> plotters::style::RGBColor {
    use plotters::style::RGBColor;
    match a {
        Architecture::Electric => RGBColor(31, 119, 180),
        Architecture::Gasoline => RGBColor(214, 39, 40),
        Architecture::Series => RGBColor(44, 160, 44),
        Architecture::Parallel => RGBColor(148, 103, 189),
    }
}

/// Render the sweep: endurance vs HF (left) and fuel/battery mass vs HF (right), as PNG bytes.
pub fn plot_png(s: &SizingSweep) -> anyhow::Result<Vec<u8>> {
    use plotters::prelude::*;
    voltwake_sim::mission::sweep::register_font().map_err(anyhow::Error::msg)?;
    let (w, h) = (1200u32, 500u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let (left, right) = root.split_horizontally(w / 2);
        let hf_lo = s
            .hf_values
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .min(0.0);
        let hf_hi = s.hf_values.iter().copied().fold(0.0, f64::max).max(1.0);
        let e_max = s
            .results
            .iter()
            .map(|r| r.endurance_s / 3600.0)
            .fold(1.0, f64::max)
            * 1.1;
        let mut c = ChartBuilder::on(&left)
            .caption("Endurance vs hybridisation factor", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(hf_lo..hf_hi, 0.0..e_max)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        c.configure_mesh()
            .x_desc("HF = P_EM / (P_EM + P_ICE)")
            .y_desc("endurance, h")
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        for a in Architecture::ALL {
            let pts: Vec<(f64, f64)> = s
                .results
                .iter()
                .filter(|r| r.architecture == a)
                .map(|r| (r.hf_requested, r.endurance_s / 3600.0))
                .collect();
            let col = color(a);
            c.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .label(a.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2))
                });
            let feas: Vec<(f64, f64)> = s
                .results
                .iter()
                .filter(|r| r.architecture == a)
                .map(|r| (r.hf_requested, r.endurance_s / 3600.0, r.feasible))
                .map(|(x, y, ok)| if ok { (x, y) } else { (f64::NAN, f64::NAN) })
                .filter(|p| p.0.is_finite())
                .collect();
            c.draw_series(feas.into_iter().map(|p| Circle::new(p, 4, col.filled())))
                .map_err(|e| anyhow::anyhow!("{e}"))?;
        }
        c.configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let m_max = s
            .results
            .iter()
            .map(|r| (r.fuel_mass_kg + r.fuel_system_mass_kg).max(r.battery_mass_kg))
            .fold(1.0, f64::max)
            * 1.1;
        let mut c = ChartBuilder::on(&right)
            .caption("Fuel (solid) and battery (dashed) mass", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(hf_lo..hf_hi, 0.0..m_max)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        c.configure_mesh()
            .x_desc("HF")
            .y_desc("mass, kg")
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        for a in Architecture::ALL {
            let col = color(a);
            let sel: Vec<_> = s.results.iter().filter(|r| r.architecture == a).collect();
            c.draw_series(LineSeries::new(
                sel.iter()
                    .map(|r| (r.hf_requested, r.fuel_mass_kg + r.fuel_system_mass_kg)),
                col.stroke_width(2),
            ))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label(a.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
            c.draw_series(
                sel.iter().map(|r| {
                    Circle::new((r.hf_requested, r.battery_mass_kg), 3, col.stroke_width(1))
                }),
            )
            .map_err(|e| anyhow::anyhow!("{e}"))?;
            c.draw_series(DashedLineSeries::new(
                sel.iter().map(|r| (r.hf_requested, r.battery_mass_kg)),
                6,
                4,
                col.stroke_width(1),
            ))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        }
        c.configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header()?;
        wr.write_image_data(&buf)?;
    }
    Ok(out)
}
