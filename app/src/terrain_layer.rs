//! The terrain under the map and the profile: loaded on a background thread (the first frame
//! never waits for it), shown as a shaded-relief texture, queried for heights.
//! Loading and shading are the simulator's (`voltwake_sim::terrain`); this module only moves
//! the result onto the GPU and into the map's coordinates.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};
use voltwake_sim::terrain::Resolution;

/// Height above mean sea level at a latitude/longitude, `None` where no source has data.
pub trait HeightQuery: Send + Sync {
    fn height_msl_m(&self, lat_deg: f64, lon_deg: f64) -> Option<f64>;
    /// Resolution of the source that answers at a point (the finest with data); `None` where
    /// none has data or it is not known.
    fn resolution_at(&self, _lat_deg: f64, _lon_deg: f64) -> Option<Resolution> {
        None
    }
}

/// An RGBA image covering a rectangle of the scene's local East-North frame (row 0 north).
#[derive(Debug, Clone)]
pub struct EnImage {
    pub width: usize,
    pub height: usize,
    pub rgba: Vec<u8>,
    pub east_min_m: f64,
    pub east_max_m: f64,
    pub north_min_m: f64,
    pub north_max_m: f64,
}

/// What a load produced.
pub struct LoadedTerrain {
    pub images: Vec<EnImage>,
    pub heights: Arc<dyn HeightQuery>,
    /// Files named by the scene that could not be used, with the reason.
    pub problems: Vec<String>,
    pub load_s: f64,
}

pub enum TerrainState {
    /// The scene names no terrain.
    NoSources,
    Loading(Receiver<Result<LoadedTerrain, String>>),
    Ready {
        textures: Vec<(egui::TextureHandle, EnImage)>,
        heights: Arc<dyn HeightQuery>,
        problems: Vec<String>,
        load_s: f64,
    },
    Failed(String),
}

/// Terrain of the open scene (runtime resource, not part of the document).
pub struct TerrainLayer {
    pub sources: Vec<PathBuf>,
    /// Scene origin the images were made for.
    origin: (f64, f64),
    pub state: TerrainState,
    /// Longest side of the shaded-relief texture, pixels.
    pub max_texture_px: usize,
}

impl TerrainLayer {
    pub fn new() -> Self {
        Self {
            sources: Vec::new(),
            origin: (f64::NAN, f64::NAN),
            state: TerrainState::NoSources,
            max_texture_px: 2048,
        }
    }

    /// Start loading `sources` (absolute paths) for a scene origin, unless that is what is
    /// loaded already.
    pub fn request(&mut self, sources: Vec<PathBuf>, origin: (f64, f64), ctx: &egui::Context) {
        if sources == self.sources
            && origin == self.origin
            && (!matches!(self.state, TerrainState::NoSources) || sources.is_empty())
        {
            return;
        }
        self.sources = sources.clone();
        self.origin = origin;
        if sources.is_empty() {
            self.state = TerrainState::NoSources;
            return;
        }
        let (tx, rx) = channel();
        let ctx = ctx.clone();
        let max_px = self.max_texture_px;
        let spawned = std::thread::Builder::new()
            .name("terrain-load".into())
            .spawn(move || {
                let frame = voltwake_sim::frames::LocalFrame::new(origin.0, origin.1);
                let r = load_terrain(&sources, max_px, &frame);
                let _ = tx.send(r);
                ctx.request_repaint();
            });
        self.state = match spawned {
            Ok(_) => TerrainState::Loading(rx),
            Err(e) => TerrainState::Failed(format!("cannot start the terrain loader: {e}")),
        };
    }

    /// Pick up a finished load (call once a frame).
    pub fn poll(&mut self, ctx: &egui::Context) {
        let TerrainState::Loading(rx) = &self.state else {
            return;
        };
        match rx.try_recv() {
            Ok(Ok(t)) => {
                let textures = t
                    .images
                    .into_iter()
                    .enumerate()
                    .map(|(i, img)| {
                        let ci = egui::ColorImage::from_rgba_unmultiplied(
                            [img.width, img.height],
                            &img.rgba,
                        );
                        let tex = ctx.load_texture(
                            format!("terrain-{i}"),
                            ci,
                            // Mipmapped: the 2048-pixel relief is usually shown a few
                            // times smaller, and panning it unfiltered shimmers.
                            egui::TextureOptions::LINEAR
                                .with_mipmap_mode(Some(egui::TextureFilter::Linear)),
                        );
                        (
                            tex,
                            EnImage {
                                rgba: Vec::new(),
                                ..img
                            },
                        )
                    })
                    .collect();
                self.state = TerrainState::Ready {
                    textures,
                    heights: t.heights,
                    problems: t.problems,
                    load_s: t.load_s,
                };
            }
            Ok(Err(e)) => self.state = TerrainState::Failed(e),
            Err(std::sync::mpsc::TryRecvError::Empty) => {}
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.state = TerrainState::Failed("the terrain loader stopped".into())
            }
        }
    }

    pub fn is_loading(&self) -> bool {
        matches!(self.state, TerrainState::Loading(_))
    }

    pub fn heights(&self) -> Option<&Arc<dyn HeightQuery>> {
        match &self.state {
            TerrainState::Ready { heights, .. } => Some(heights),
            _ => None,
        }
    }

    pub fn height_msl_m(&self, lat: f64, lon: f64) -> Option<f64> {
        self.heights().and_then(|h| h.height_msl_m(lat, lon))
    }

    /// Resolution of the source answering at a point (see [`HeightQuery::resolution_at`]).
    pub fn resolution_at(&self, lat: f64, lon: f64) -> Option<Resolution> {
        self.heights().and_then(|h| h.resolution_at(lat, lon))
    }

    /// Problems to show the user (missing files, failed loads).
    pub fn problems(&self) -> Vec<String> {
        match &self.state {
            TerrainState::Ready { problems, .. } => problems.clone(),
            TerrainState::Failed(e) => vec![e.clone()],
            _ => Vec::new(),
        }
    }
}

impl Default for TerrainLayer {
    fn default() -> Self {
        Self::new()
    }
}

/// Sources that exist, and a message for each that does not.
pub fn split_missing(sources: &[PathBuf]) -> (Vec<PathBuf>, Vec<String>) {
    let mut ok = Vec::new();
    let mut missing = Vec::new();
    for p in sources {
        if p.is_file() {
            ok.push(p.clone());
        } else {
            missing.push(format!("terrain file not found: {}", p.display()));
        }
    }
    (ok, missing)
}

/// Load and shade terrain sources (runs on the loader thread).
pub fn load_terrain(
    sources: &[PathBuf],
    max_px: usize,
    frame: &voltwake_sim::frames::LocalFrame,
) -> Result<LoadedTerrain, String> {
    let t0 = std::time::Instant::now();
    let (ok, mut problems) = split_missing(sources);
    if ok.is_empty() {
        return Err(problems.join("; "));
    }
    let (images, heights) = crate::terrain_source::load(&ok, max_px, frame, &mut problems)?;
    Ok(LoadedTerrain {
        images,
        heights,
        problems,
        load_s: t0.elapsed().as_secs_f64(),
    })
}
