//! `voltwake reach [--scene SCENE] [--at T_S]`: from the aircraft's state at a moment of a run
//! (position, altitude, charge, wind), which of the scene's airports it can still reach with the
//! reserve kept, by glide and with power, and the footprints of both on the terrain
//! ([`voltwake_sim::planner::reach`]). Without `--at`, along the whole run (every `--every`
//! seconds): the moments when no airport is reachable any more.

use anyhow::{Context, Result, bail};
use std::path::PathBuf;
use voltwake_sim::events::Level;
use voltwake_sim::planner::SceneEnvironment;
use voltwake_sim::planner::reach::{
    Reach, ReachOptions, ReachResult, ReachState, reach_table, scene_fields,
};
use voltwake_sim::recorder::Recorder;
use voltwake_sim::recorder::rerun_rec::{RerunRecorder, RerunSink};
use voltwake_sim::units::m_to_ft;

#[derive(clap::Args, Debug)]
pub struct ReachArgs {
    /// Scene to fly (default: the embedded default scene, scenes/kvny_ktoa.toml).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Time of the run to take the state at, s (default: along the whole run).
    #[arg(long)]
    pub at: Option<f64>,
    /// Spacing of the states along the run, s.
    #[arg(long, default_value_t = 30.0)]
    pub every: f64,
    /// Reserve kept, SOC 0–1.
    #[arg(long, default_value_t = 0.30)]
    pub reserve: f64,
    /// Write the result (with footprints as lat/lon) as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// With --at: record the run to this `.rrd` with the reach as a layer (`world/reach/glide`,
    /// `world/reach/powered` footprints over the terrain; one `reach/airports` event per field
    /// at the chosen time).
    #[arg(long, value_name = "OUT.rrd", requires = "at")]
    pub save: Option<PathBuf>,
}

/// The states of a run at its recorded times: (t, east, north, alt, soc). `rec` also receives
/// the run.
fn run_states(
    loaded: &voltwake_sim::scenario::LoadedScene,
    rec: Option<&mut dyn Recorder>,
) -> Result<Vec<ReachState>> {
    let mut sim = voltwake_sim::vehicle::build(loaded)?;
    let report = voltwake_sim::runner::run(sim.as_mut(), rec, None);
    let get = |k: &str| {
        report
            .series
            .get(k)
            .with_context(|| format!("the run records no `{k}` (reach is for fixed-wing scenes)"))
    };
    let (e, n, a, soc) = (
        get("flight/east_m")?,
        get("flight/north_m")?,
        get("flight/alt_msl_m")?,
        get("battery/soc")?,
    );
    Ok((0..e
        .values
        .len()
        .min(n.values.len())
        .min(a.values.len())
        .min(soc.values.len()))
        .map(|i| ReachState {
            t_s: e.t_s[i],
            east_m: e.values[i],
            north_m: n.values[i],
            alt_msl_m: a.values[i],
            soc: soc.values[i],
        })
        .collect())
}

pub fn run(args: &ReachArgs) -> Result<()> {
    if !(args.reserve.is_finite() && (0.0..0.95).contains(&args.reserve)) {
        bail!("--reserve {} is outside 0…0.95", args.reserve);
    }
    if !(args.every.is_finite() && args.every >= 1.0) {
        bail!("--every {} s: at least 1 s", args.every);
    }
    let scene_path = args
        .scene
        .clone()
        .unwrap_or_else(crate::scenes::default_scene);
    let loaded = voltwake_sim::scenario::load_scene(&scene_path)?;
    let env = SceneEnvironment::from_scene(&loaded, None)?;
    let table = reach_table(&env);
    let fields = scene_fields(&loaded.scene, &env.frame);
    if fields.is_empty() {
        bail!(
            "{}: the scene has no airports to reach",
            scene_path.display()
        );
    }
    let opts = ReachOptions {
        reserve_soc: args.reserve,
        ..ReachOptions::default()
    };
    let reach = Reach::in_environment(&env, &table, &fields, opts);
    let mut rrd = match &args.save {
        Some(p) => {
            let r = RerunRecorder::new(
                &RerunSink::Save(p.clone()),
                &voltwake_sim::recorder::scene_recording_id(&loaded.scene),
            )
            .context("cannot open the Rerun recording")?;
            r.send_recording_name(&format!("{} (reach)", loaded.scene.name))
                .context("cannot write the recording's name")?;
            Some(r)
        }
        None => None,
    };
    let states = run_states(&loaded, rrd.as_mut().map(|r| r as &mut dyn Recorder))?;
    let Some(last) = states.last() else {
        bail!("the run recorded no state");
    };
    match args.at {
        Some(t) => {
            if !(t.is_finite() && t >= 0.0 && t <= last.t_s) {
                bail!("--at {t} s is outside the run (0…{:.1} s)", last.t_s);
            }
            let s = states
                .iter()
                .min_by(|a, b| (a.t_s - t).abs().total_cmp(&(b.t_s - t).abs()))
                .expect("states");
            let t0 = std::time::Instant::now();
            let r = reach.from_state(s);
            let secs = t0.elapsed().as_secs_f64();
            print_one(&r, secs);
            if let Some(rec) = &mut rrd {
                record_reach(rec, &r, &env);
                rec.finish().context("cannot finish the recording")?;
                println!(
                    "recorded the run and the reach layer to {}",
                    args.save.as_ref().expect("--save").display()
                );
            }
            if let Some(p) = &args.json {
                let v = serde_json::json!({
                    "reach": r,
                    "glide_footprint_latlon": latlon(&env, &r.glide_footprint_m),
                    "powered_footprint_latlon": latlon(&env, &r.powered_footprint_m),
                    "compute_s": secs,
                });
                crate::report_files::write_output(
                    p,
                    (serde_json::to_string_pretty(&v)? + "\n").as_bytes(),
                )?;
            }
        }
        None => {
            let mut picked = Vec::new();
            let mut next = 0.0;
            for s in &states {
                if s.t_s + 1e-9 >= next {
                    picked.push(*s);
                    next = s.t_s + args.every;
                }
            }
            let t0 = std::time::Instant::now();
            let results: Vec<ReachResult> = picked.iter().map(|s| reach.from_state(s)).collect();
            let secs = t0.elapsed().as_secs_f64();
            println!(
                "{} states along the run ({:.0} s apart), {:.3} s each:",
                results.len(),
                args.every,
                secs / results.len().max(1) as f64
            );
            println!(
                "{:>7} {:>8} {:>6} {:>22} {:>22}",
                "t, s", "alt, ft", "SOC", "by glide", "with power"
            );
            for r in &results {
                let names = |f: &dyn Fn(&voltwake_sim::planner::reach::AirportReach) -> bool| {
                    let v: Vec<&str> = r
                        .airports
                        .iter()
                        .filter(|a| f(a))
                        .map(|a| a.ident.as_str())
                        .collect();
                    if v.is_empty() {
                        "NONE".to_owned()
                    } else {
                        v.join(",")
                    }
                };
                println!(
                    "{:>7.0} {:>8.0} {:>5.1}% {:>22} {:>22}",
                    r.state.t_s,
                    m_to_ft(r.state.alt_msl_m),
                    100.0 * r.state.soc,
                    names(&|a| a.by_glide),
                    names(&|a| a.by_power)
                );
            }
            for (what, f) in [
                (
                    "by glide",
                    (|r: &ReachResult| r.any_by_glide()) as fn(&ReachResult) -> bool,
                ),
                ("with power (reserve kept)", |r: &ReachResult| {
                    r.any_by_power()
                }),
            ] {
                let gaps = intervals(&results, f);
                if gaps.is_empty() {
                    println!("an airport stays reachable {what} along the whole run");
                } else {
                    for (a, b) in gaps {
                        println!("no airport reachable {what} from {a:.0} s to {b:.0} s");
                    }
                }
            }
            if let Some(p) = &args.json {
                crate::report_files::write_output(
                    p,
                    (serde_json::to_string_pretty(&serde_json::json!({ "along": results }))?
                        + "\n")
                        .as_bytes(),
                )?;
            }
        }
    }
    Ok(())
}

/// The stretches of the run (first and last sample time) where `ok` is false.
fn intervals(results: &[ReachResult], ok: fn(&ReachResult) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut open: Option<(f64, f64)> = None;
    for r in results {
        if ok(r) {
            if let Some(iv) = open.take() {
                out.push(iv);
            }
        } else {
            open = Some(open.map_or((r.state.t_s, r.state.t_s), |(a, _)| (a, r.state.t_s)));
        }
    }
    out.extend(open);
    out
}

/// The reach as a recording layer: the footprints on the terrain (20 m above it) and one event
/// per airport at the state's time.
fn record_reach(rec: &mut dyn Recorder, r: &ReachResult, env: &SceneEnvironment) {
    let on_ground = |pts: &[(f64, f64)]| -> Vec<[f64; 3]> {
        let mut v: Vec<[f64; 3]> = pts
            .iter()
            .map(|p| {
                let (lat, lon) = env.frame.latlon_from_en(p.0, p.1);
                let h = env
                    .heights
                    .as_deref()
                    .and_then(|t| t.height(lat, lon))
                    .map_or(0.0, |(h, _)| h);
                [p.0, p.1, h + 20.0]
            })
            .collect();
        if let Some(first) = v.first().copied() {
            v.push(first);
        }
        v
    };
    rec.set_time(r.state.t_s);
    rec.static_line_strip(
        "world/reach/glide",
        &on_ground(&r.glide_footprint_m),
        [60, 200, 90, 255],
    );
    rec.static_line_strip(
        "world/reach/powered",
        &on_ground(&r.powered_footprint_m),
        [255, 170, 30, 255],
    );
    for a in &r.airports {
        rec.event(
            "reach/airports",
            if a.by_glide || a.by_power {
                Level::Info
            } else {
                Level::Warn
            },
            &format!(
                "{}: {:.1} km at {:.0}°; by glide {} (margin {:.0} ft); with power {} ({:.1} % SOC on arrival)",
                a.ident,
                a.distance_m / 1000.0,
                a.bearing_deg,
                if a.by_glide { "yes" } else { "no" },
                m_to_ft(a.glide_arrival_margin_m),
                if a.by_power { "yes" } else { "no" },
                100.0 * a.powered_arrival_soc
            ),
        );
    }
}

fn latlon(env: &SceneEnvironment, pts: &[(f64, f64)]) -> Vec<[f64; 2]> {
    pts.iter()
        .map(|p| {
            let (lat, lon) = env.frame.latlon_from_en(p.0, p.1);
            [lat, lon]
        })
        .collect()
}

fn print_one(r: &ReachResult, secs: f64) {
    let s = &r.state;
    println!(
        "at {:.0} s: {:.0} ft MSL, SOC {:.1} % ({:.2} kWh above the reserve); best glide {:.0} KCAS at {:.1}:1",
        s.t_s,
        m_to_ft(s.alt_msl_m),
        100.0 * s.soc,
        r.energy_to_reserve_kwh,
        r.best_glide_kcas,
        r.glide_ratio
    );
    println!(
        "{:<6} {:>8} {:>7} {:>8} {:>16} {:>8} {:>10}",
        "field", "km", "brg", "glide", "margin, ft", "power", "SOC there"
    );
    for a in &r.airports {
        println!(
            "{:<6} {:>8.1} {:>6.0}° {:>8} {:>16.0} {:>8} {:>9.1}%",
            a.ident,
            a.distance_m / 1000.0,
            a.bearing_deg,
            if a.by_glide { "yes" } else { "no" },
            m_to_ft(a.glide_arrival_margin_m),
            if a.by_power { "yes" } else { "no" },
            100.0 * a.powered_arrival_soc
        );
    }
    let radius = |fp: &[(f64, f64)]| {
        let d: Vec<f64> = fp
            .iter()
            .map(|p| (p.0 - s.east_m).hypot(p.1 - s.north_m) / 1000.0)
            .collect();
        (
            d.iter().copied().fold(f64::INFINITY, f64::min),
            d.iter().copied().fold(0.0, f64::max),
        )
    };
    let (g0, g1) = radius(&r.glide_footprint_m);
    let (p0, p1) = radius(&r.powered_footprint_m);
    println!(
        "glide footprint {g0:.1}–{g1:.1} km, powered footprint {p0:.1}–{p1:.1} km ({} bearings); computed in {secs:.3} s",
        r.glide_footprint_m.len()
    );
}
