//! `voltwake-studio`: the desktop editor.

use clap::Parser;
use std::path::PathBuf;
use voltwake_studio::{StartOptions, StudioApp};

#[derive(Parser, Debug)]
#[command(name = "voltwake-studio", version, about = "Voltwake scenario editor")]
struct Args {
    /// Scene file to open.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Scene file to open (same as --scene).
    #[arg(conflicts_with = "scene")]
    file: Option<PathBuf>,
    /// Render the scene once it has settled, write this PNG and exit.
    #[arg(long, value_name = "OUT.png")]
    screenshot: Option<PathBuf>,
    /// Window size in points, WIDTHxHEIGHT.
    #[arg(long, default_value = "1600x1000")]
    size: String,
    /// Benchmark: pan the map for N frames once loaded, print frame times and exit.
    #[arg(long, value_name = "N")]
    bench_frames: Option<u32>,
    /// Benchmark: replace the route with N segments (a climb, then survey legs over the 1° tile
    /// of the scene origin).
    #[arg(long, value_name = "N")]
    bench_segments: Option<usize>,
    /// Use these terrain files instead of the scene's (e.g. the full-resolution tile).
    #[arg(long, value_name = "FILE")]
    terrain: Vec<PathBuf>,
    /// Renderer: glow (OpenGL; default, works with Mesa software rendering) or wgpu.
    #[arg(long, default_value = "glow")]
    renderer: String,
    /// Start running the opened scene at once (background; streamed live to the Rerun viewer,
    /// or saved to out/SCENE.rrd when the viewer cannot be started).
    #[arg(long)]
    run: bool,
    /// Do not offer recovery of unsaved work from an earlier session.
    #[arg(long)]
    no_recovery: bool,
    /// Plan a route between two airports of the opened scene at once (the Plan tab), e.g.
    /// `--plan KVNY:KTOA`.
    #[arg(long, value_name = "FROM:TO")]
    plan: Option<String>,
}

fn main() -> anyhow::Result<()> {
    let process_start = std::time::Instant::now();
    let args = Args::parse();
    let (w, h) = args
        .size
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<f32>().ok()?, h.parse::<f32>().ok()?)))
        .ok_or_else(|| anyhow::anyhow!("--size wants WIDTHxHEIGHT, got {}", args.size))?;
    let renderer = match args.renderer.as_str() {
        "glow" => eframe::Renderer::Glow,
        #[cfg(feature = "wgpu")]
        "wgpu" => eframe::Renderer::Wgpu,
        other => anyhow::bail!(
            "unknown renderer `{other}` (glow; wgpu when built with the `wgpu` feature)"
        ),
    };
    let scene = args.scene.or(args.file);
    // `--run`: stream to a spawned viewer and also keep the recording in out/SCENE.rrd, so it
    // is not lost when the viewer starts but cannot draw (or is closed) mid-run.
    let run_options = (args.run && scene.is_some()).then(|| {
        let defaults = voltwake_studio::run_panel::RunOptions::default();
        let stem = scene
            .as_ref()
            .and_then(|p| p.file_stem())
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into());
        voltwake_studio::run_panel::RunOptions {
            spawn_viewer: cfg!(feature = "rerun"),
            save_rrd: Some(defaults.fallback_dir.join(format!("{stem}.rrd"))),
            ..defaults
        }
    });
    let plan_at_start = match &args.plan {
        Some(p) => {
            let (a, b) = p
                .split_once(':')
                .ok_or_else(|| anyhow::anyhow!("--plan wants FROM:TO (airport idents), got {p}"))?;
            Some((a.to_owned(), b.to_owned()))
        }
        None => None,
    };
    let opts = StartOptions {
        scene,
        screenshot: args.screenshot,
        bench_frames: args.bench_frames,
        bench_segments: args.bench_segments,
        terrain_override: args.terrain,
        state_dir: None,
        offer_recovery: !args.no_recovery,
        run_at_start: args.run,
        plan_at_start,
        run_options,
        builder: None,
        process_start,
    };
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Voltwake Studio")
            .with_inner_size([w, h]),
        renderer,
        ..Default::default()
    };
    let mut native = native;
    // The benchmark measures frame times, not the display's refresh.
    native.glow_options.vsync = args.bench_frames.is_none();
    // No dithering: the editor draws flat colours and an 8-bit relief texture (nothing that
    // bands), and it is per-pixel work that software renderers (Mesa llvmpipe) pay for.
    native.dithering = false;
    eframe::run_native(
        "Voltwake Studio",
        native,
        Box::new(move |_cc| Ok(Box::new(StudioApp::new(opts)))),
    )
    .map_err(|e| anyhow::anyhow!("cannot start the window: {e}"))
}
