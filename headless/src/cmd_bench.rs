//! `voltwake bench [--scene S]... [--all]`: real-time factor of a mission (full powertrain and
//! thermal coupling, the scene's default step, recording off; best of `--repeat` runs on one
//! thread, scene build and terrain preparation excluded and reported apart), and for the first
//! scene the time to run it while writing its `.rrd`. `--all` adds one reference scene of each
//! vehicle class (quadrotor trip, e-Genius record flight, lift+cruise rotor fault).
//!
//! `--vs-jsbsim` instead times the fixed-wing scene side by side with JSBSim (see
//! [`vs_jsbsim`]): the speed target of issue 11 is a ratio to that peer, measured in one run.

use anyhow::{Context, Result};
use std::path::PathBuf;
use std::time::Instant;
use voltwake_sim::recorder::Recorder;
use voltwake_sim::recorder::rerun_rec::{RerunRecorder, RerunSink};

#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// Scene(s) to time (default scenes/kvny_ktoa.toml).
    #[arg(long)]
    pub scene: Vec<PathBuf>,
    /// Also time the reference scene of every other vehicle class.
    #[arg(long)]
    pub all: bool,
    /// Runs per scene (the best is reported).
    #[arg(long, default_value_t = 5)]
    pub repeat: usize,
    /// Write the figures as JSON.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Time the first scene (default kvny_ktoa) against JSBSim's c172 trimmed cruise at 120 Hz,
    /// alternating the two, and report the ratio of time per simulated second (target ≥ 13×).
    /// Needs the PyPI `jsbsim` in the Python of `VOLTWAKE_PYTHON` (else `.venv/bin/python`).
    #[arg(long)]
    pub vs_jsbsim: bool,
    /// With --vs-jsbsim: rounds of (ours, JSBSim) alternated; medians over rounds are reported.
    #[arg(long, default_value_t = 3, requires = "vs_jsbsim")]
    pub rounds: usize,
    /// With --vs-jsbsim: simulated seconds of each JSBSim run.
    #[arg(long, default_value_t = 600.0, requires = "vs_jsbsim")]
    pub jsbsim_seconds: f64,
    /// With --vs-jsbsim: the JSBSim model (c172p, or c172x with its autopilot systems).
    #[arg(long, default_value = "c172p", requires = "vs_jsbsim")]
    pub jsbsim_aircraft: String,
    /// Time the route planner on KPOC → KWJF (scenes/kpoc_kwjf_direct.toml): planning (best of
    /// `--repeat`), segment-cost evaluations per second, the full re-flight of the best route
    /// (the in-run reference) and one reachability state.
    #[arg(long)]
    pub planner: bool,
}

const OTHER_CLASSES: [&str; 3] = [
    "quadrotor_30nm_1000m.toml",
    "egenius_record_2000km.toml",
    "rooftop_approach_rotor1_fault.toml",
];

/// Best of `repeat` runs of a scene, recording off, on this thread.
pub struct SceneTiming {
    /// Least wall time of a run (the scene build excluded), s.
    pub best_s: f64,
    /// Least time to build the simulation (terrain preparation included), s.
    pub best_build_s: f64,
    pub sim_time_s: f64,
    pub ticks: u64,
    pub outcome: String,
}

pub fn time_runs(
    loaded: &voltwake_sim::scenario::LoadedScene,
    path: &std::path::Path,
    repeat: usize,
) -> Result<SceneTiming> {
    let mut t = SceneTiming {
        best_s: f64::INFINITY,
        best_build_s: f64::INFINITY,
        sim_time_s: 0.0,
        ticks: 0,
        outcome: String::new(),
    };
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let mut sim =
            voltwake_sim::vehicle::build(loaded).with_context(|| format!("{}", path.display()))?;
        t.best_build_s = t.best_build_s.min(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let r = voltwake_sim::runner::run(sim.as_mut(), None, None);
        t.best_s = t.best_s.min(t0.elapsed().as_secs_f64());
        t.sim_time_s = r.outcome.t_s();
        t.ticks = r.ticks;
        t.outcome = r.outcome.describe();
    }
    Ok(t)
}

fn time_scene(path: &std::path::Path, repeat: usize) -> Result<serde_json::Value> {
    let loaded = voltwake_sim::scenario::load_scene(path)?;
    let t = time_runs(&loaded, path, repeat)?;
    let (best, best_build, sim_time, ticks, outcome) =
        (t.best_s, t.best_build_s, t.sim_time_s, t.ticks, t.outcome);
    println!("scene            {}", path.display());
    println!("  outcome        {outcome}");
    println!("  simulated      {sim_time:.1} s in {ticks} ticks");
    println!(
        "  recording off  {:.4} s wall → {:.0}× real time ({:.2} µs/tick); build {:.3} s",
        best,
        sim_time / best,
        best / ticks as f64 * 1e6,
        best_build
    );
    Ok(serde_json::json!({
        "scene": path.display().to_string(),
        "sim_time_s": sim_time,
        "ticks": ticks,
        "wall_s_recording_off": best,
        "real_time_factor": sim_time / best,
        "us_per_tick": best / ticks as f64 * 1e6,
        "build_s": best_build,
        "threads": 1,
    }))
}

pub fn run(args: &BenchArgs) -> Result<serde_json::Value> {
    let mut scenes = args.scene.clone();
    if scenes.is_empty() {
        scenes.push(crate::scenes::default_scene());
    }
    if args.vs_jsbsim {
        let out = vs_jsbsim::run(&scenes[0], args)?;
        if let Some(p) = &args.json {
            voltwake_sim::assets::write_atomic(p, serde_json::to_string_pretty(&out)?.as_bytes())
                .with_context(|| format!("cannot write {}", p.display()))?;
        }
        return Ok(out);
    }
    if args.planner {
        let out = bench_planner(args.repeat.max(1))?;
        if let Some(p) = &args.json {
            voltwake_sim::assets::write_atomic(p, serde_json::to_string_pretty(&out)?.as_bytes())
                .with_context(|| format!("cannot write {}", p.display()))?;
        }
        return Ok(out);
    }
    if args.all {
        scenes.extend(
            OTHER_CLASSES
                .iter()
                .map(|s| crate::scenes::scenes_dir().join(s)),
        );
    }
    let mut results = Vec::new();
    for s in &scenes {
        results.push(time_scene(s, args.repeat)?);
    }
    let mut stages = serde_json::Value::Null;
    if args.all {
        // Per-stage breakdown of the lift+cruise rotor-fault scene (CPU time).
        let p = crate::scenes::scenes_dir().join(OTHER_CLASSES[2]);
        let b = voltwake_sim::vehicle::lift_cruise::bench::bench_lift_cruise(&p)?;
        println!("lift+cruise stages ({}):\n{}", p.display(), b.table());
        stages = serde_json::json!({
            "scene": p.display().to_string(),
            "real_time_factor_cpu": b.real_time_factor(),
            "table": b.table(),
        });
    }
    // The recording cost, on the first scene.
    let loaded = voltwake_sim::scenario::load_scene(&scenes[0])?;
    let dir = tempfile::tempdir()?;
    let rrd = dir.path().join("bench.rrd");
    let mut sim = voltwake_sim::vehicle::build(&loaded)?;
    let t0 = Instant::now();
    let mut rec = RerunRecorder::new(&RerunSink::Save(rrd.clone()), "voltwake-bench")?;
    voltwake_sim::runner::run(sim.as_mut(), Some(&mut rec), None);
    rec.finish()?;
    let with_rrd = t0.elapsed().as_secs_f64();
    let rrd_bytes = std::fs::metadata(&rrd).map(|m| m.len()).unwrap_or(0);
    let off = results[0]["wall_s_recording_off"].as_f64().unwrap_or(0.0);
    println!(
        "with .rrd        {with_rrd:.3} s wall for {} ({:.3} s for the recording, {:.1} MB)",
        scenes[0].display(),
        with_rrd - off,
        rrd_bytes as f64 / 1e6
    );
    let out = serde_json::json!({
        "scenes": results,
        "lift_cruise_stages": stages,
        "rrd": {
            "scene": scenes[0].display().to_string(),
            "wall_s_with_rrd": with_rrd,
            "rrd_write_overhead_s": with_rrd - off,
            "rrd_bytes": rrd_bytes,
        },
    });
    if let Some(p) = &args.json {
        voltwake_sim::assets::write_atomic(p, serde_json::to_string_pretty(&out)?.as_bytes())
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    Ok(out)
}

pub mod vs_jsbsim {
    //! `voltwake bench --vs-jsbsim`: our fixed-wing scene against JSBSim, in one invocation.
    //!
    //! JSBSim (PyPI `jsbsim`, a comparison peer, never our runtime) runs
    //! `scripts/bench/jsbsim_c172_cruise.py`: a c172 trimmed in level cruise at 4,000 ft,
    //! 100 KTAS, at JSBSim's default 120 Hz, for `--jsbsim-seconds`, timed around its `run()`
    //! calls only. Ours: the scene (default `kvny_ktoa`: full powertrain + thermal, its default
    //! step, 0.05 s = 20 Hz; recording off), best of `--repeat` runs, scene build excluded.
    //! The two alternate for `--rounds` rounds (the order flips every round); the figures are
    //! per simulated second (what the target compares: JSBSim takes 120 steps for one simulated
    //! second, we take 20) and, for information, per step. The ratio is JSBSim's median µs per
    //! simulated second over ours; the 1-minute load average is read before and after.

    use super::BenchArgs;
    use anyhow::{Context, Result, bail};
    use std::path::{Path, PathBuf};
    use std::process::Command;

    /// The speed target of issue 11: at least this many times faster than JSBSim per simulated
    /// second.
    pub const TARGET_RATIO: f64 = 13.0;

    fn repo_root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    /// The JSBSim driver script.
    pub fn driver_script() -> PathBuf {
        repo_root().join("scripts/bench/jsbsim_c172_cruise.py")
    }

    /// The Python that has the peers: `VOLTWAKE_PYTHON` (set by `scripts/setup.sh`), else the
    /// repository's `.venv/bin/python`, else `python3` on PATH.
    pub fn python() -> PathBuf {
        if let Some(p) = std::env::var_os("VOLTWAKE_PYTHON").filter(|p| !p.is_empty()) {
            return PathBuf::from(p);
        }
        let venv = repo_root().join(".venv/bin/python");
        if venv.is_file() {
            return venv;
        }
        PathBuf::from("python3")
    }

    /// The 1-minute load average (`/proc/loadavg`), when readable.
    pub fn load_1min() -> Option<f64> {
        std::fs::read_to_string("/proc/loadavg")
            .ok()?
            .split_whitespace()
            .next()?
            .parse()
            .ok()
    }

    fn profile() -> &'static str {
        if cfg!(debug_assertions) {
            "dev (voltwake-sim at opt-level 3, dependencies at 2, debug assertions on)"
        } else {
            "release"
        }
    }

    /// One JSBSim run through the driver (its JSON object).
    pub fn jsbsim_run(seconds: f64, aircraft: &str) -> Result<serde_json::Value> {
        let py = python();
        let script = driver_script();
        let out = Command::new(&py)
            .arg(&script)
            .args(["--repeat", "1", "--seconds", &seconds.to_string()])
            .args(["--aircraft", aircraft])
            .output()
            .with_context(|| {
                format!(
                    "cannot run {} (set VOLTWAKE_PYTHON to a Python 3 with jsbsim, or run \
                     `bash scripts/setup.sh`)",
                    py.display()
                )
            })?;
        let stderr = String::from_utf8_lossy(&out.stderr);
        match out.status.code() {
            Some(0) => {}
            Some(3) => bail!(
                "JSBSim is not installed for {py}: {err}\n  install it with `{py} -m pip install \
                 -r tests/python/requirements.txt` (pins jsbsim), or `bash scripts/setup.sh` in a \
                 fresh clone; or point VOLTWAKE_PYTHON at a Python that has it",
                py = py.display(),
                err = stderr.trim()
            ),
            Some(4) => bail!(
                "JSBSim's c172 did not hold the trimmed cruise ({}): {}",
                script.display(),
                stderr.trim()
            ),
            _ => bail!(
                "{} {} failed ({}): {}",
                py.display(),
                script.display(),
                out.status,
                stderr.trim()
            ),
        }
        let v: serde_json::Value = serde_json::from_slice(&out.stdout)
            .with_context(|| format!("{} printed no JSON", script.display()))?;
        if v["cruise_ok"] != serde_json::Value::Bool(true) {
            bail!("JSBSim's run did not stay in cruise: {v}");
        }
        Ok(v)
    }

    fn median(v: &[f64]) -> f64 {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        if n == 0 {
            f64::NAN
        } else if n % 2 == 1 {
            s[n / 2]
        } else {
            0.5 * (s[n / 2 - 1] + s[n / 2])
        }
    }

    pub fn run(scene: &Path, args: &BenchArgs) -> Result<serde_json::Value> {
        if args.jsbsim_seconds.is_nan() || args.jsbsim_seconds <= 0.0 {
            bail!("--jsbsim-seconds must be > 0");
        }
        let load_start = load_1min();
        // A short JSBSim run first: fails early (with how to install it) when jsbsim is missing,
        // and warms the interpreter's files; its figures are not used.
        jsbsim_run(1.0, &args.jsbsim_aircraft)?;
        let loaded = voltwake_sim::scenario::load_scene(scene)?;
        let rounds = args.rounds.max(1);
        let mut ours = Vec::new();
        let mut peer = Vec::new();
        for r in 0..rounds {
            // ours, JSBSim; then JSBSim, ours; …
            if r % 2 == 0 {
                ours.push(super::time_runs(&loaded, scene, args.repeat)?);
                peer.push(jsbsim_run(args.jsbsim_seconds, &args.jsbsim_aircraft)?);
            } else {
                peer.push(jsbsim_run(args.jsbsim_seconds, &args.jsbsim_aircraft)?);
                ours.push(super::time_runs(&loaded, scene, args.repeat)?);
            }
        }
        let load_end = load_1min();

        let ours_us_s: Vec<f64> = ours.iter().map(|t| t.best_s / t.sim_time_s * 1e6).collect();
        let ours_us_tick: Vec<f64> = ours
            .iter()
            .map(|t| t.best_s / t.ticks as f64 * 1e6)
            .collect();
        let peer_f = |k: &str| -> Vec<f64> {
            peer.iter()
                .map(|v| v["best"][k].as_f64().unwrap_or(f64::NAN))
                .collect()
        };
        let (peer_us_s, peer_us_step) = (peer_f("us_per_sim_s"), peer_f("us_per_step"));
        let round_ratio: Vec<f64> = peer_us_s
            .iter()
            .zip(&ours_us_s)
            .map(|(p, o)| p / o)
            .collect();
        let (o_s, o_tick) = (median(&ours_us_s), median(&ours_us_tick));
        let (p_s, p_step) = (median(&peer_us_s), median(&peer_us_step));
        let ratio = p_s / o_s;
        let worst = round_ratio.iter().copied().fold(f64::INFINITY, f64::min);
        let meets = ratio >= TARGET_RATIO;
        let last = ours.last().expect("at least one round");
        // Mean step (the scene's last tick may be shorter than the others).
        let step_s = last.sim_time_s / last.ticks as f64;
        let p0 = &peer[0];
        let peer_dt = p0["dt_s"].as_f64().unwrap_or(f64::NAN);
        let fmt_load = |l: Option<f64>| l.map_or("n/a".to_string(), |l| format!("{l:.2}"));

        println!("voltwake vs JSBSim, {rounds} round(s) alternated, medians over rounds");
        println!(
            "  load (1 min)   {} at start, {} at end; build profile: {}",
            fmt_load(load_start),
            fmt_load(load_end),
            profile()
        );
        println!(
            "  voltwake       {} ({}): {:.1} s simulated in {} ticks of {:.3} s ({:.0} Hz), \
             best of {} run(s) per round, recording off",
            scene.display(),
            last.outcome,
            last.sim_time_s,
            last.ticks,
            step_s,
            1.0 / step_s,
            args.repeat.max(1)
        );
        println!(
            "                 {o_s:.1} µs per simulated second, {o_tick:.2} µs per tick \
             ({:.0}× real time)",
            1e6 / o_s
        );
        println!(
            "  JSBSim {}   {} trimmed cruise at {} ft, {} KTAS: {:.0} s simulated in {} steps of \
             1/{:.0} s, python {}",
            p0["jsbsim_version"].as_str().unwrap_or("?"),
            args.jsbsim_aircraft,
            p0["cruise"]["alt_ft"],
            p0["cruise"]["ktas"],
            p0["sim_seconds"].as_f64().unwrap_or(f64::NAN),
            p0["steps"],
            1.0 / peer_dt,
            p0["python"].as_str().unwrap_or("?")
        );
        println!(
            "                 {p_s:.1} µs per simulated second, {p_step:.2} µs per step \
             ({:.0}× real time)",
            1e6 / p_s
        );
        println!(
            "  ratio          {ratio:.1}× per simulated second (rounds: {}; worst {worst:.1}×); \
             target ≥ {TARGET_RATIO}×: {}",
            round_ratio
                .iter()
                .map(|r| format!("{r:.1}×"))
                .collect::<Vec<_>>()
                .join(", "),
            if meets { "met" } else { "NOT met" }
        );
        println!(
            "  per step       {:.1}× (JSBSim µs/step over ours µs/tick; not the target: \
             JSBSim takes {:.0} steps per simulated second, we take {:.0})",
            p_step / o_tick,
            1.0 / peer_dt,
            1.0 / step_s
        );

        Ok(serde_json::json!({
            "target_ratio": TARGET_RATIO,
            "ratio_per_sim_second": ratio,
            "ratio_per_step": p_step / o_tick,
            "round_ratios": round_ratio,
            "worst_round_ratio": worst,
            "meets_target": meets,
            "rounds": rounds,
            "load_1min_start": load_start,
            "load_1min_end": load_end,
            "build_profile": profile(),
            "voltwake": {
                "scene": scene.display().to_string(),
                "outcome": last.outcome,
                "sim_time_s": last.sim_time_s,
                "ticks": last.ticks,
                "mean_step_s": step_s,
                "repeat_per_round": args.repeat.max(1),
                "us_per_sim_s": o_s,
                "us_per_tick": o_tick,
                "rounds_us_per_sim_s": ours_us_s,
                "threads": 1,
            },
            "jsbsim": {
                "version": p0["jsbsim_version"],
                "python": python().display().to_string(),
                "aircraft": args.jsbsim_aircraft,
                "dt_s": peer_dt,
                "sim_seconds": p0["sim_seconds"],
                "steps": p0["steps"],
                "us_per_sim_s": p_s,
                "us_per_step": p_step,
                "rounds_us_per_sim_s": peer_us_s,
                "runs": peer,
            },
        }))
    }
}

/// `bench --planner`: KPOC → KWJF planning against the full run of its best route.
fn bench_planner(repeat: usize) -> Result<serde_json::Value> {
    use voltwake_sim::planner::{PlanInputs, PlanOptions, plan};
    let load0 = vs_jsbsim::load_1min();
    let path = crate::scenes::scenes_dir().join("kpoc_kwjf_direct.toml");
    let loaded = voltwake_sim::scenario::load_scene(&path)?;
    let t_in = Instant::now();
    let inputs = PlanInputs::from_scene(&loaded, None, "KPOC", "KWJF")?;
    let climb = inputs.env.climb;
    let inputs_s = t_in.elapsed().as_secs_f64();
    // the request is infeasible under the 30 % reserve (the best route lands near 23 %): time
    // the search that returns routes
    let opts = PlanOptions {
        climb,
        reserve_soc: 0.0,
        ..PlanOptions::default()
    };
    let mut best: Option<voltwake_sim::planner::PlanResult> = None;
    for _ in 0..repeat {
        let r = plan(&inputs, &opts)?;
        if best
            .as_ref()
            .is_none_or(|b| r.stats.total_s < b.stats.total_s)
        {
            best = Some(r);
        }
    }
    let r = best.expect("repeat ≥ 1");
    let dir = tempfile::tempdir()?;
    let scene_path = dir.path().join("route_1.toml");
    let scene = voltwake_sim::planner::scene_out::route_scene(
        &loaded.scene,
        &loaded.path,
        &scene_path,
        &r,
        &r.routes[0],
    );
    voltwake_sim::assets::write_atomic(
        &scene_path,
        scene.to_toml().map_err(anyhow::Error::msg)?.as_bytes(),
    )
    .with_context(|| format!("cannot write {}", scene_path.display()))?;
    let l = voltwake_sim::scenario::load_scene(&scene_path)?;
    let t_fly = Instant::now();
    let full = voltwake_sim::planner::scene_out::refly(&l).map_err(anyhow::Error::msg)?;
    let refly_s = t_fly.elapsed().as_secs_f64();
    // one reachability state, at the route's top of climb
    let env = voltwake_sim::planner::SceneEnvironment::from_scene(&loaded, None)?;
    let table = voltwake_sim::planner::reach::reach_table(&env);
    let fields = voltwake_sim::planner::reach::scene_fields(&loaded.scene, &env.frame);
    let reach = voltwake_sim::planner::reach::Reach::in_environment(
        &env,
        &table,
        &fields,
        Default::default(),
    );
    let leg = &r.routes[0].legs[r.routes[0].legs.len() / 2];
    let state = voltwake_sim::planner::reach::ReachState {
        t_s: 0.0,
        east_m: leg.to_m.0,
        north_m: leg.to_m.1,
        alt_msl_m: leg.to_alt_msl_m,
        soc: 0.6,
    };
    let t_r = Instant::now();
    let _ = reach.from_state(&state);
    let reach_s = t_r.elapsed().as_secs_f64();
    let load1 = vs_jsbsim::load_1min();
    let st = &r.stats;
    println!(
        "plan KPOC → KWJF: {:.2} s (best of {repeat}; inputs {:.2} s: terrain files, asset): cost \
         table {:.2} s ({} trims), terrain {:.2} s ({} samples), search {:.2} s \
         ({} evaluations, {:.0}/s; {} states expanded in {} searches)",
        st.total_s,
        inputs_s,
        st.table_s,
        st.trims,
        st.terrain_s,
        st.terrain_samples,
        st.search_s,
        st.evaluations,
        st.evaluations_per_s,
        st.expanded,
        st.searches
    );
    println!(
        "full run of the best route: {refly_s:.2} s ({:.1} min flown) → planning = {:.2} full runs; \
         reach from one state {reach_s:.3} s; load average {} → {}",
        full.flight_time_s.unwrap_or(0.0) / 60.0,
        st.total_s / refly_s,
        load0.map_or("?".into(), |l| format!("{l:.2}")),
        load1.map_or("?".into(), |l| format!("{l:.2}"))
    );
    Ok(serde_json::json!({
        "planner": {
            "trip": "KPOC → KWJF",
            "plan_s": st.total_s,
            "inputs_s": inputs_s,
            "stats": st,
            "refly_s": refly_s,
            "plan_over_refly": st.total_s / refly_s,
            "reach_one_state_s": reach_s,
            "load_1min_before": load0,
            "load_1min_after": load1,
        }
    }))
}
