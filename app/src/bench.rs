//! `--bench-frames N`: pan the map continuously for N frames once the terrain is loaded and
//! print frame statistics (not a test; numbers go to BENCHMARKS.md), with what the last frame
//! asked the renderer to draw: triangles and pixels (a software renderer's cost).

use crate::commands::Command;
use egui::epaint::{ClippedPrimitive, Primitive};
use egui::{Pos2, Rect};
use std::time::Instant;
use voltwake_sim::scenario::{PowerSetting, Scene, Segment};

/// What one frame's meshes cost to rasterise.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PaintStats {
    pub meshes: usize,
    pub triangles: usize,
    /// Pixels covered, summed over all triangles (each clipped to its clip rectangle).
    pub pixels: f64,
}

/// Area of a triangle clipped to `clip` (Sutherland–Hodgman against the four edges).
pub fn clipped_triangle_area(tri: [Pos2; 3], clip: Rect) -> f64 {
    let mut poly: Vec<Pos2> = tri.to_vec();
    // Signed distance inside each edge (left, right, top, bottom).
    let edges: [fn(Pos2, Rect) -> f32; 4] = [
        |p, r| p.x - r.min.x,
        |p, r| r.max.x - p.x,
        |p, r| p.y - r.min.y,
        |p, r| r.max.y - p.y,
    ];
    for inside in edges {
        if poly.is_empty() {
            break;
        }
        let mut out = Vec::with_capacity(poly.len() + 2);
        for i in 0..poly.len() {
            let a = poly[i];
            let b = poly[(i + 1) % poly.len()];
            let (da, db) = (inside(a, clip), inside(b, clip));
            if da >= 0.0 {
                out.push(a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                out.push(a + (b - a) * t);
            }
        }
        poly = out;
    }
    let mut twice = 0.0f64;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        twice += a.x as f64 * b.y as f64 - b.x as f64 * a.y as f64;
    }
    twice.abs() / 2.0
}

/// Triangles and pixels of tessellated primitives (positions in points, scaled to pixels).
pub fn paint_stats(prims: &[ClippedPrimitive], pixels_per_point: f32) -> PaintStats {
    let mut s = PaintStats::default();
    let k = (pixels_per_point as f64).powi(2);
    for p in prims {
        let Primitive::Mesh(m) = &p.primitive else {
            continue;
        };
        s.meshes += 1;
        s.triangles += m.indices.len() / 3;
        for t in m.indices.chunks_exact(3) {
            let v = |i: u32| m.vertices[i as usize].pos;
            s.pixels += clipped_triangle_area([v(t[0]), v(t[1]), v(t[2])], p.clip_rect) * k;
        }
    }
    s
}

pub struct Bench {
    pub frames: u32,
    process_start: Instant,
    first_frame_s: Option<f64>,
    ready_s: Option<f64>,
    last_frame: Option<Instant>,
    intervals_ms: Vec<f64>,
    ui_ms: Vec<f64>,
    /// eframe's CPU time of the previous frame (UI, tessellation, handing the meshes to GL;
    /// not the swap, where a software renderer finishes rasterising).
    cpu_ms: Vec<f64>,
    pub done: bool,
    /// Of all layers of the last frame (panels, map, popups), with the window's size in
    /// pixels.
    pub last_paint: Option<(PaintStats, f64)>,
}

impl Bench {
    pub fn new(frames: u32, process_start: Instant) -> Self {
        Self {
            frames,
            process_start,
            first_frame_s: None,
            ready_s: None,
            last_frame: None,
            intervals_ms: Vec::new(),
            ui_ms: Vec::new(),
            cpu_ms: Vec::new(),
            done: false,
            last_paint: None,
        }
    }

    /// Start of a frame. Returns the pan (points) to apply this frame, if measuring.
    pub fn begin_frame(&mut self, ready: bool) -> Option<egui::Vec2> {
        let now = Instant::now();
        if self.first_frame_s.is_none() {
            self.first_frame_s = Some(now.duration_since(self.process_start).as_secs_f64());
        }
        if !ready || self.done {
            return None;
        }
        if self.ready_s.is_none() {
            self.ready_s = Some(now.duration_since(self.process_start).as_secs_f64());
        } else if let Some(l) = self.last_frame {
            self.intervals_ms
                .push(now.duration_since(l).as_secs_f64() * 1e3);
        }
        self.last_frame = Some(now);
        let k = self.intervals_ms.len() as f32;
        Some(egui::vec2((k * 0.05).cos() * 6.0, (k * 0.05).sin() * 6.0))
    }

    /// eframe's CPU time of the previous frame, as it reports it at the start of this one.
    pub fn note_cpu(&mut self, cpu_s: Option<f32>) {
        if let (Some(s), Some(_), false) = (cpu_s, self.last_frame, self.done) {
            self.cpu_ms.push(s as f64 * 1e3);
        }
    }

    /// End of a frame's UI code, with its duration.
    pub fn end_frame(&mut self, ui_s: f64, ctx: &egui::Context) -> bool {
        if self.ready_s.is_some() && !self.done {
            self.ui_ms.push(ui_s * 1e3);
            if self.intervals_ms.len() as u32 >= self.frames {
                // After the timed frames: tessellating here again would have cost frame time.
                let mut layers: Vec<egui::LayerId> = ctx
                    .memory(|m| m.areas().visible_layer_ids())
                    .into_iter()
                    .collect();
                if !layers.contains(&egui::LayerId::background()) {
                    layers.push(egui::LayerId::background());
                }
                if std::env::var("VOLTWAKE_BENCH_MESHES").is_ok() {
                    for id in &layers {
                        let n = ctx.graphics(|g| g.get(*id).map(|l| l.all_entries().count()));
                        eprintln!("layer {id:?}: {n:?} shapes");
                    }
                }
                let shapes = ctx.graphics(|g| {
                    layers
                        .iter()
                        .filter_map(|id| g.get(*id))
                        .flat_map(|l| l.all_entries().cloned())
                        .collect::<Vec<_>>()
                });
                let ppp = ctx.pixels_per_point();
                let prims = ctx.tessellate(shapes, ppp);
                let window_px = (ctx.content_rect().area() * ppp * ppp) as f64;
                self.last_paint = Some((paint_stats(&prims, ppp), window_px));
                if std::env::var("VOLTWAKE_BENCH_MESHES").is_ok() {
                    for p in &prims {
                        if let Primitive::Mesh(m) = &p.primitive {
                            let one = paint_stats(std::slice::from_ref(p), ppp);
                            eprintln!(
                                "mesh tex {:?} clip {:?}: {} tris {:.0} px",
                                m.texture_id, p.clip_rect, one.triangles, one.pixels
                            );
                        }
                    }
                }
                self.done = true;
                println!("{}", self.report());
                return true;
            }
        }
        false
    }

    pub fn report(&self) -> String {
        fn stats(v: &[f64]) -> String {
            if v.is_empty() {
                return "no samples".into();
            }
            let mut s = v.to_vec();
            s.sort_by(f64::total_cmp);
            let q = |f: f64| s[((s.len() - 1) as f64 * f).round() as usize];
            format!(
                "mean {:.2}  p50 {:.2}  p95 {:.2}  max {:.2}  (n = {})",
                s.iter().sum::<f64>() / s.len() as f64,
                q(0.5),
                q(0.95),
                s[s.len() - 1],
                s.len()
            )
        }
        let paint = match self.last_paint {
            Some((p, window_px)) => format!(
                "\nlast frame drawn: {} meshes, {} triangles, {:.2} Mpixel = {:.2}× the window",
                p.meshes,
                p.triangles,
                p.pixels / 1e6,
                p.pixels / window_px
            ),
            None => String::new(),
        };
        format!(
            "start to first frame: {:.3} s\nstart to terrain ready: {:.3} s\nframe interval while panning (ms): {}\nUI+layout per frame (ms): {}\nCPU per frame before the swap (ms): {}{paint}",
            self.first_frame_s.unwrap_or(f64::NAN),
            self.ready_s.unwrap_or(f64::NAN),
            stats(&self.intervals_ms),
            stats(&self.ui_ms),
            stats(&self.cpu_ms)
        )
    }
}

/// `scene` with its route replaced by an `n`-segment survey flight over the 1° × 1° tile that
/// holds its origin (benchmark: the whole route lies on the full-resolution terrain): a climb
/// to 9,500 ft MSL (clear of the tile's highest ground, Frazier Mountain at 8,013 ft, by
/// more than the 500 ft minimum), then `n − 1` cruise legs in lawn-mower rows 0.8° long.
pub fn survey_route(s: &Scene, n: usize) -> Scene {
    let (lat_s, lon_w) = (s.origin.lat_deg.floor(), s.origin.lon_deg.floor());
    let mut scene = s.clone();
    scene.waypoints.clear();
    scene.route = None;
    let legs = n.saturating_sub(1).max(1);
    let rows = legs.div_ceil(2);
    for i in 0..legs {
        let row = i / 2;
        let lat = lat_s + 0.95 - 0.9 * row as f64 / rows as f64;
        // Each row is flown west to east or back: 2 waypoints per row.
        let east = (i % 2 == 0) == (row % 2 == 0);
        let lon = lon_w + if east { 0.1 } else { 0.9 };
        let _ = Command::AddWaypoint {
            lat_deg: lat,
            lon_deg: lon,
        }
        .apply(&mut scene);
    }
    let first = scene.waypoints.first().map(|w| w.name.clone());
    let _ = Command::InsertSegment {
        index: 0,
        segment: Segment::Climb {
            airspeed_kias: 75.0,
            to_alt_ft: 9500.0,
            climb_rate_fpm: None,
            flight_path_deg: None,
            power: Some(PowerSetting::MaxContinuous),
            power_kw: None,
            to: first,
            heading_deg: None,
        },
    }
    .apply(&mut scene);
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn clipped_area_of_a_triangle() {
        let clip = Rect::from_min_max(pos2(0.0, 0.0), pos2(10.0, 10.0));
        // Inside: ½·b·h.
        let t = [pos2(1.0, 1.0), pos2(5.0, 1.0), pos2(1.0, 5.0)];
        assert!((clipped_triangle_area(t, clip) - 8.0).abs() < 1e-6);
        // Half outside: the right triangle (0,0)-(20,0)-(0,20) clipped to the 10×10 square
        // is the square minus nothing (the hypotenuse passes through (10,10)): 100.
        let big = [pos2(0.0, 0.0), pos2(20.0, 0.0), pos2(0.0, 20.0)];
        assert!((clipped_triangle_area(big, clip) - 100.0).abs() < 1e-4);
        // Outside entirely.
        let away = [pos2(20.0, 20.0), pos2(30.0, 20.0), pos2(20.0, 30.0)];
        assert_eq!(clipped_triangle_area(away, clip), 0.0);
    }

    #[test]
    fn the_survey_route_has_n_segments_inside_the_tile() {
        let mut s = crate::default_scene::empty_scene();
        s.origin.lat_deg = 34.2;
        s.origin.lon_deg = -118.5;
        let r = survey_route(&s, 200);
        let route = r.route.as_ref().unwrap();
        assert_eq!(route.segments.len(), 200);
        assert!(
            matches!(route.segments[0], Segment::Climb { to_alt_ft, .. } if to_alt_ft == 9500.0)
        );
        assert_eq!(r.waypoints.len(), 199);
        for w in &r.waypoints {
            assert!((34.0..=35.0).contains(&w.lat_deg) && (-119.0..=-118.0).contains(&w.lon_deg));
        }
    }

    #[test]
    fn stats_count_a_clipped_quad() {
        let mut mesh = egui::Mesh::default();
        mesh.add_colored_rect(
            Rect::from_min_max(pos2(-5.0, 0.0), pos2(5.0, 4.0)),
            egui::Color32::WHITE,
        );
        let prims = vec![ClippedPrimitive {
            clip_rect: Rect::from_min_max(pos2(0.0, 0.0), pos2(100.0, 100.0)),
            primitive: Primitive::Mesh(mesh),
        }];
        let s = paint_stats(&prims, 2.0);
        assert_eq!((s.meshes, s.triangles), (1, 2));
        // 5 × 4 points inside the clip, at 2 pixels per point: 80 pixels.
        assert!((s.pixels - 80.0).abs() < 1e-6, "{s:?}");
    }
}
