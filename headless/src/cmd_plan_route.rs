//! `voltwake plan-route --from KPOC --to KWJF [--scene SCENE] [--objective …] --out DIR`: plan
//! energy-aware routes over the terrain ([`voltwake_sim::planner`]), write each as a scene,
//! re-fly each (and any `--compare` scene) with the full simulation, and write the comparison
//! (`plan.md`, `plan.json`, `plan.png`).

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use voltwake_sim::planner::scene_out::{Reflight, refly, route_scene};
use voltwake_sim::planner::{
    Constraint, Objective, PlanError, PlanInputs, PlanOptions, PlanResult, plan,
};
use voltwake_sim::units::{ft_to_m, m_to_ft};

#[derive(clap::Args, Debug)]
pub struct PlanRouteArgs {
    /// Departure airport (an ident of the scene's `[[airports]]`).
    #[arg(long)]
    pub from: String,
    /// Destination airport.
    #[arg(long)]
    pub to: String,
    /// Scene for the terrain, atmosphere, wind, battery state, airports and no-go areas
    /// (default: the embedded default scene, scenes/kvny_ktoa.toml).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Aircraft asset (default: the scene's).
    #[arg(long)]
    pub aircraft: Option<PathBuf>,
    /// max_landing_soc, min_time or min_energy.
    #[arg(long, default_value = "max_landing_soc")]
    pub objective: String,
    /// Clearance over the terrain en route, ft.
    #[arg(long, default_value_t = 1000.0)]
    pub min_clearance_ft: f64,
    /// Ceiling, ft MSL.
    #[arg(long, default_value_t = 12_000.0)]
    pub max_alt_ft: f64,
    /// Landing reserve, SOC 0–1.
    #[arg(long, default_value_t = 0.30)]
    pub reserve: f64,
    /// Reject routes whose full run exceeds a component temperature limit.
    #[arg(long)]
    pub respect_limits: bool,
    /// Routes to return.
    #[arg(long, default_value_t = 3)]
    pub routes: usize,
    /// Lattice spacing, m.
    #[arg(long, default_value_t = 2000.0)]
    pub cell_m: f64,
    /// Hand-drawn scenes of the same trip to re-fly and compare against.
    #[arg(long, num_args = 1..)]
    pub compare: Vec<PathBuf>,
    /// Output folder (default: out/plans/FROM_TO).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One row of the comparison.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    pub name: String,
    pub scene: String,
    pub planned: bool,
    pub estimate: Option<voltwake_sim::planner::RouteEstimate>,
    pub full_run: Reflight,
    /// Why the route does not meet the request (reserve, limits, not completed).
    pub rejected: Option<String>,
}

/// The planned and compared routes after their full runs, best first by the objective.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Comparison {
    pub objective: Objective,
    pub rows: Vec<Row>,
    pub best_planned: Option<String>,
    pub best_reference: Option<String>,
    /// Whether the best planned route is at least as good as the best reference under the
    /// objective (None without references): a route that meets the request beats one that
    /// does not; among those that do not, the one landing with more charge.
    pub planned_at_least_as_good: Option<bool>,
    /// Set where no route keeps the reserve (the rows are then the best without it).
    pub infeasible: Option<String>,
    /// The planner's reserve before each re-plan made because the full runs landed below it.
    pub planner_reserve_raised_from: Vec<f64>,
    /// The reserve the planner kept in the last plan (by its estimate).
    pub planner_reserve_soc: f64,
}

pub fn options(args: &PlanRouteArgs) -> Result<PlanOptions> {
    let objective: Objective = args.objective.parse().map_err(anyhow::Error::msg)?;
    let check = |name: &str, v: f64, lo: f64, hi: f64| -> Result<()> {
        if !(v.is_finite() && (lo..=hi).contains(&v)) {
            bail!("--{name} {v} is outside {lo}…{hi}");
        }
        Ok(())
    };
    check("min-clearance-ft", args.min_clearance_ft, 0.0, 10_000.0)?;
    check("max-alt-ft", args.max_alt_ft, 500.0, 30_000.0)?;
    check("reserve", args.reserve, 0.0, 0.95)?;
    check("cell-m", args.cell_m, 200.0, 20_000.0)?;
    if args.routes == 0 || args.routes > 10 {
        bail!("--routes {} is outside 1…10", args.routes);
    }
    Ok(PlanOptions {
        objective,
        min_clearance_m: ft_to_m(args.min_clearance_ft),
        max_alt_msl_m: ft_to_m(args.max_alt_ft),
        reserve_soc: args.reserve,
        respect_limits: args.respect_limits,
        routes: args.routes,
        cell_m: args.cell_m,
        ..PlanOptions::default()
    })
}

/// Why a full run does not meet the request.
pub fn rejection(r: &Reflight, opts: &PlanOptions) -> Option<String> {
    if !r.completed {
        return Some(format!("did not arrive: {}", r.outcome.describe()));
    }
    if let Some(s) = r.final_soc
        && s < opts.reserve_soc
    {
        return Some(format!(
            "lands at {:.1} % SOC, below the {:.0} % reserve",
            100.0 * s,
            100.0 * opts.reserve_soc
        ));
    }
    if opts.respect_limits && !r.limit_exceedances.is_empty() {
        return Some(format!(
            "temperature limit exceeded: {}",
            r.limit_exceedances.join(", ")
        ));
    }
    None
}

/// Plan, write the route scenes, re-fly them and the references, rank.
///
/// The planner keeps the reserve by its estimate; where the full run of every planned route
/// lands below it (the estimate was optimistic), the planner's reserve is raised by the
/// shortfall (+0.5 point) and the plan made again, at most twice. Where no route keeps the
/// reserve at all, the best routes without it are still written, re-flown and shown (marked
/// below the reserve), and the infeasibility is returned in `infeasible`.
pub fn plan_and_compare(args: &PlanRouteArgs, out: &Path) -> Result<Planned> {
    let scene_path = args
        .scene
        .clone()
        .unwrap_or_else(crate::scenes::default_scene);
    let loaded = voltwake_sim::scenario::load_scene(&scene_path)?;
    let request = options(args)?;
    let inputs = PlanInputs::from_scene(&loaded, args.aircraft.as_deref(), &args.from, &args.to)?;
    let climb = inputs.env.climb;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut base = loaded.scene.clone();
    if let Some(a) = &args.aircraft {
        // the override is relative to the working folder: make it absolute before rebasing
        base.aircraft.asset = std::fs::canonicalize(a).unwrap_or_else(|_| a.clone());
    }
    let mut planner_opts = PlanOptions {
        climb,
        ..request.clone()
    };
    let mut infeasible = None;
    let mut attempts = Vec::new();
    let (result, mut rows) = loop {
        let result = match plan(&inputs, &planner_opts) {
            Ok(r) => r,
            Err(
                e @ PlanError::Infeasible {
                    constraint: Constraint::LandingReserve,
                    ..
                },
            ) => {
                infeasible = Some(e.to_string());
                plan(
                    &inputs,
                    &PlanOptions {
                        reserve_soc: 0.0,
                        ..planner_opts.clone()
                    },
                )?
            }
            Err(e) => return Err(e.into()),
        };
        let mut rows = Vec::new();
        for r in &result.routes {
            let path = out.join(format!("route_{}.toml", r.index));
            let scene = route_scene(&base, &loaded.path, &path, &result, r);
            let text = scene.to_toml().map_err(anyhow::Error::msg)?;
            crate::report_files::write_output(&path, text.as_bytes())?;
            let l = voltwake_sim::scenario::load_scene(&path)
                .with_context(|| format!("the written route {} does not load", path.display()))?;
            let full = refly(&l).map_err(anyhow::Error::msg)?;
            rows.push(Row {
                name: format!("planned {}", r.index),
                scene: path.display().to_string(),
                planned: true,
                estimate: Some(r.estimate),
                rejected: rejection(&full, &request),
                full_run: full,
            });
        }
        let kept = rows.iter().any(|r| r.rejected.is_none());
        let shortfall = rows
            .iter()
            .filter_map(|r| r.full_run.final_soc)
            .map(|s| request.reserve_soc - s)
            .fold(f64::INFINITY, f64::min);
        if kept || infeasible.is_some() || attempts.len() >= 2 || !shortfall.is_finite() {
            break (result, rows);
        }
        attempts.push(planner_opts.reserve_soc);
        planner_opts.reserve_soc += shortfall.max(0.0) + 0.005;
    };
    for c in &args.compare {
        let l = voltwake_sim::scenario::load_scene(c)?;
        let full = refly(&l).map_err(anyhow::Error::msg)?;
        rows.push(Row {
            name: l.scene.name.clone(),
            scene: c.display().to_string(),
            planned: false,
            estimate: None,
            rejected: rejection(&full, &request),
            full_run: full,
        });
    }
    let objective = request.objective;
    let key = |r: &Row| {
        if r.rejected.is_some() {
            // rejected rows last, among them the one that got furthest on the objective
            return (1, r.full_run.final_soc.map_or(f64::INFINITY, |s| -s));
        }
        (0, r.full_run.rank_key(objective).unwrap_or(f64::INFINITY))
    };
    rows.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    let best = |planned: bool| {
        rows.iter()
            .find(|r| r.planned == planned)
            .map(|r| (r.name.clone(), key(r)))
    };
    let (bp, br) = (best(true), best(false));
    let planned_at_least_as_good = if args.compare.is_empty() {
        None
    } else {
        match (&bp, &br) {
            (Some((_, p)), Some((_, r))) => Some(p.0 < r.0 || (p.0 == r.0 && p.1 <= r.1 + 1e-9)),
            (Some(_), None) => Some(true),
            (None, _) => Some(false),
        }
    };
    Ok(Planned {
        result,
        comparison: Comparison {
            objective,
            rows,
            best_planned: bp.map(|b| b.0),
            best_reference: br.map(|b| b.0),
            planned_at_least_as_good,
            infeasible,
            planner_reserve_raised_from: attempts,
            planner_reserve_soc: planner_opts.reserve_soc,
        },
        inputs,
    })
}

/// What [`plan_and_compare`] returns.
pub struct Planned {
    pub result: PlanResult,
    pub comparison: Comparison,
    pub inputs: PlanInputs,
}

pub fn run(args: &PlanRouteArgs) -> Result<()> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/plans").join(format!("{}_{}", args.from, args.to)));
    let Planned {
        result,
        comparison: cmp,
        inputs,
    } = plan_and_compare(args, &out)?;
    let md = markdown(&result, &cmp);
    print!("{md}");
    crate::report_files::write_output(&out.join("plan.md"), md.as_bytes())?;
    let json = serde_json::json!({ "plan": result, "comparison": cmp });
    crate::report_files::write_output(
        &out.join("plan.json"),
        (serde_json::to_string_pretty(&json)? + "\n").as_bytes(),
    )?;
    let png = plot_png(&result, &inputs)?;
    crate::report_files::write_output(&out.join("plan.png"), &png)?;
    println!(
        "wrote {}/plan.md, plan.json, plan.png and the route scenes",
        out.display()
    );
    if let Some(why) = &cmp.infeasible {
        bail!("{why} (the best routes without the reserve are written and compared above)");
    }
    Ok(())
}

fn fmt_opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or("—".into(), f)
}

/// The comparison as Markdown.
pub fn markdown(result: &PlanResult, cmp: &Comparison) -> String {
    let mut s = String::new();
    let st = &result.stats;
    s += &format!(
        "# Route plan {} → {} ({})\n\n",
        result.from.ident,
        result.to.ident,
        result.objective.name()
    );
    s += "Full-run figures are those of the coupled simulation flying each scene; the planner's \
          estimate and its error against the full run are beside them.\n\n";
    s += "| rank | route | full run: landing SOC | time, min | energy, kWh | estimate: SOC / min / kWh | estimate error: SOC / time / energy | status |\n";
    s += "|---|---|---|---|---|---|---|---|\n";
    for (i, r) in cmp.rows.iter().enumerate() {
        let f = &r.full_run;
        let (est, err) = match &r.estimate {
            Some(e) => (
                format!(
                    "{:.1} % / {:.1} / {:.2}",
                    100.0 * e.landing_soc,
                    e.flight_time_s / 60.0,
                    e.energy_kwh
                ),
                format!(
                    "{} / {} / {}",
                    fmt_opt(f.final_soc, |x| format!(
                        "{:+.1} pt",
                        100.0 * (e.landing_soc - x)
                    )),
                    fmt_opt(f.flight_time_s, |x| format!(
                        "{:+.1} %",
                        100.0 * (e.flight_time_s / x - 1.0)
                    )),
                    fmt_opt(f.energy_used_kwh, |x| format!(
                        "{:+.1} %",
                        100.0 * (e.energy_kwh / x - 1.0)
                    )),
                ),
            ),
            None => ("(hand-drawn)".into(), "—".into()),
        };
        s += &format!(
            "| {} | {} (`{}`) | {} | {} | {} | {} | {} | {} |\n",
            i + 1,
            r.name,
            r.scene,
            fmt_opt(f.final_soc, |x| format!("{:.1} %", 100.0 * x)),
            fmt_opt(f.flight_time_s, |x| format!("{:.1}", x / 60.0)),
            fmt_opt(f.energy_used_kwh, |x| format!("{x:.2}")),
            est,
            err,
            r.rejected.as_deref().unwrap_or("ok"),
        );
    }
    if let Some(why) = &cmp.infeasible {
        s += &format!(
            "\n**Infeasible request**: {why}. The rows above are the best routes without the \
             reserve.\n"
        );
    }
    if !cmp.planner_reserve_raised_from.is_empty() {
        s += &format!(
            "\nThe full runs landed below the reserve the estimate kept, so the planner's reserve \
             was raised (from {}) to {:.1} % and the plan made again.\n",
            cmp.planner_reserve_raised_from
                .iter()
                .map(|r| format!("{:.1} %", 100.0 * r))
                .collect::<Vec<_>>()
                .join(", "),
            100.0 * cmp.planner_reserve_soc
        );
    }
    if let Some(ok) = cmp.planned_at_least_as_good {
        s += &format!(
            "\nBest planned: {}; best hand-drawn: {}; planned at least as good under {}: **{}**.\n",
            cmp.best_planned.as_deref().unwrap_or("none"),
            cmp.best_reference.as_deref().unwrap_or("none"),
            cmp.objective.name(),
            if ok { "yes" } else { "no" }
        );
    }
    s += "\n## Planned routes\n\n";
    for r in &result.routes {
        s += &format!(
            "Route {}: {} legs, {:.1} km, highest {:.0} ft, least margin over terrain + \
             clearance {:.0} ft (planned profile).\n\n",
            r.index,
            r.legs.len(),
            r.estimate.distance_m / 1000.0,
            m_to_ft(r.estimate.max_alt_msl_m),
            m_to_ft(r.estimate.min_clearance_margin_m)
        );
        s += "| leg | to (lat, lon) | alt, ft | course | km | KCAS | highest terrain, ft |\n|---|---|---|---|---|---|---|\n";
        for (i, l) in r.legs.iter().enumerate() {
            s += &format!(
                "| {} | {:.4}, {:.4} | {:.0} → {:.0} | {:03.0}° | {:.1} | {} | {:.0} |\n",
                i + 1,
                l.to_lat_deg,
                l.to_lon_deg,
                m_to_ft(l.from_alt_msl_m),
                m_to_ft(l.to_alt_msl_m),
                l.course_deg,
                l.distance_m / 1000.0,
                l.cruise_kcas.map_or("—".into(), |v| format!("{v:.0}")),
                m_to_ft(l.max_terrain_m)
            );
        }
        s += "\n";
    }
    s += &format!(
        "## Search\n\n{} lattice nodes × {} levels ({} states); {} searches expanded {} states \
         and evaluated {} segment costs in {:.2} s ({:.0} evaluations/s); cost table {} trims in \
         {:.2} s; terrain {} samples in {:.2} s ({:.1} % from coarse grids, {:.1} % without \
         data); total {:.2} s. Deterministic: no randomness in the search.\n",
        st.lattice_nodes,
        st.levels,
        st.states,
        st.searches,
        st.expanded,
        st.evaluations,
        st.search_s,
        st.evaluations_per_s,
        st.trims,
        st.table_s,
        st.terrain_samples,
        st.terrain_s,
        100.0 * st.terrain_coarse_fraction,
        100.0 * st.terrain_nodata_fraction,
        st.total_s
    );
    s
}

/// Plan view (east/north, km) and altitude profiles with the terrain under each route.
pub fn plot_png(result: &PlanResult, inputs: &PlanInputs) -> Result<Vec<u8>> {
    use plotters::prelude::*;
    voltwake_sim::mission::sweep::register_font().map_err(anyhow::Error::msg)?;
    let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("plot: {e}");
    let (w, h) = (1400u32, 600u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let start = inputs.start_m();
    let colors = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
    ];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let (left, right) = root.split_horizontally(w * 2 / 5);
        let mut pts: Vec<(f64, f64)> = vec![start];
        for r in &result.routes {
            pts.extend(r.legs.iter().map(|l| l.to_m));
        }
        for z in &inputs.env.zones {
            pts.extend(z.vertices_m.iter().copied());
        }
        let (mut e0, mut e1, mut n0, mut n1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &pts {
            e0 = e0.min(p.0 / 1000.0);
            e1 = e1.max(p.0 / 1000.0);
            n0 = n0.min(p.1 / 1000.0);
            n1 = n1.max(p.1 / 1000.0);
        }
        let pad = 0.08 * (e1 - e0).max(n1 - n0).max(1.0);
        let mut c = ChartBuilder::on(&left)
            .caption(
                format!(
                    "{} → {}: planned routes",
                    result.from.ident, result.to.ident
                ),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d((e0 - pad)..(e1 + pad), (n0 - pad)..(n1 + pad))
            .map_err(|e| err(&e))?;
        c.configure_mesh()
            .x_desc("east, km")
            .y_desc("north, km")
            .draw()
            .map_err(|e| err(&e))?;
        for z in &inputs.env.zones {
            let mut v: Vec<(f64, f64)> = z
                .vertices_m
                .iter()
                .map(|p| (p.0 / 1000.0, p.1 / 1000.0))
                .collect();
            v.push(v[0]);
            c.draw_series(std::iter::once(Polygon::new(
                v.clone(),
                RGBColor(220, 80, 80).mix(0.25),
            )))
            .map_err(|e| err(&e))?;
        }
        for (k, r) in result.routes.iter().enumerate() {
            let col = colors[k % colors.len()];
            let mut line = vec![(start.0 / 1000.0, start.1 / 1000.0)];
            line.extend(
                r.legs
                    .iter()
                    .map(|l| (l.to_m.0 / 1000.0, l.to_m.1 / 1000.0)),
            );
            c.draw_series(LineSeries::new(line.clone(), col.stroke_width(2)))
                .map_err(|e| err(&e))?
                .label(format!("route {}", r.index))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2))
                });
            c.draw_series(line.iter().map(|p| Circle::new(*p, 3, col.filled())))
                .map_err(|e| err(&e))?;
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        // profiles
        let mut profiles = Vec::new();
        let mut top: f64 = 1000.0;
        let mut far: f64 = 1.0;
        for r in &result.routes {
            let mut alt = vec![(0.0, m_to_ft(inputs.from.elevation_msl_m + ft_to_m(50.0)))];
            let mut ground = Vec::new();
            let mut s = 0.0;
            let mut a = start;
            for l in &r.legs {
                let n = (l.distance_m / 200.0).ceil().max(1.0) as usize;
                for i in 0..=n {
                    let f = i as f64 / n as f64;
                    let p = (a.0 + f * (l.to_m.0 - a.0), a.1 + f * (l.to_m.1 - a.1));
                    let (lat, lon) = inputs.env.frame.latlon_from_en(p.0, p.1);
                    if let Some((hm, _)) = inputs
                        .env
                        .heights
                        .as_deref()
                        .and_then(|t| t.height(lat, lon))
                    {
                        ground.push(((s + f * l.distance_m) / 1000.0, m_to_ft(hm)));
                    }
                }
                s += l.distance_m;
                alt.push((s / 1000.0, m_to_ft(l.to_alt_msl_m)));
                a = l.to_m;
            }
            top = alt
                .iter()
                .chain(ground.iter())
                .map(|p| p.1)
                .fold(top, f64::max);
            far = far.max(s / 1000.0);
            profiles.push((alt, ground));
        }
        let mut c = ChartBuilder::on(&right)
            .caption(
                "Planned altitude (line) and the terrain under the track (shaded)",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..far * 1.02, 0.0..top * 1.1)
            .map_err(|e| err(&e))?;
        c.configure_mesh()
            .x_desc("distance along the route, km")
            .y_desc("ft MSL")
            .draw()
            .map_err(|e| err(&e))?;
        for (k, (alt, ground)) in profiles.iter().enumerate() {
            let col = colors[k % colors.len()];
            if let (Some(first), Some(last)) = (ground.first(), ground.last()) {
                let mut poly = ground.clone();
                poly.push((last.0, 0.0));
                poly.push((first.0, 0.0));
                c.draw_series(std::iter::once(Polygon::new(poly, col.mix(0.12))))
                    .map_err(|e| err(&e))?;
            }
            c.draw_series(LineSeries::new(alt.clone(), col.stroke_width(2)))
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    voltwake_sim::mission::quadrotor_trip::plot::encode_png(&buf, w, h)
        .map_err(|e| anyhow::anyhow!("{e}"))
}
