//! No-go areas (the scene's `[[no_go]]`) in the planner's local frame, and the test of a
//! straight segment against them.

use crate::frames::LocalFrame;
use crate::scenario::NoGoArea;
use crate::units::ft_to_m;

/// A no-go polygon in local east/north metres, with its vertical band (m MSL).
#[derive(Debug, Clone, PartialEq)]
pub struct NoGoZone {
    pub name: String,
    /// Vertices (east, north), m.
    pub vertices_m: Vec<(f64, f64)>,
    pub floor_msl_m: f64,
    pub ceiling_msl_m: f64,
}

impl NoGoZone {
    pub fn from_scene(area: &NoGoArea, frame: &LocalFrame) -> Self {
        Self {
            name: area.name.clone(),
            vertices_m: area
                .points
                .iter()
                .map(|[lat, lon]| frame.en_from_latlon(*lat, *lon))
                .collect(),
            floor_msl_m: area.floor_ft.map_or(f64::NEG_INFINITY, ft_to_m),
            ceiling_msl_m: area.ceiling_ft.map_or(f64::INFINITY, ft_to_m),
        }
    }

    /// Whether the point lies inside the polygon (even-odd rule).
    pub fn contains(&self, p: (f64, f64)) -> bool {
        let v = &self.vertices_m;
        let mut inside = false;
        let mut j = v.len() - 1;
        for i in 0..v.len() {
            let (a, b) = (v[i], v[j]);
            if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
                inside = !inside;
            }
            j = i;
        }
        inside
    }

    /// Whether the horizontal segment `a`–`b` touches the polygon (crosses an edge or lies
    /// inside).
    pub fn touches_segment(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        if self.contains(a) || self.contains(b) {
            return true;
        }
        let v = &self.vertices_m;
        (0..v.len()).any(|i| segments_cross(a, b, v[i], v[(i + 1) % v.len()]))
    }

    /// Whether flying between `lo_m` and `hi_m` MSL overlaps the zone's vertical band.
    pub fn overlaps_band(&self, lo_m: f64, hi_m: f64) -> bool {
        hi_m >= self.floor_msl_m && lo_m <= self.ceiling_msl_m
    }
}

fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Proper or touching intersection of two segments.
fn segments_cross(p1: (f64, f64), p2: (f64, f64), q1: (f64, f64), q2: (f64, f64)) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: (f64, f64), b: (f64, f64), c: (f64, f64), d: f64| {
        d == 0.0
            && c.0 >= a.0.min(b.0)
            && c.0 <= a.0.max(b.0)
            && c.1 >= a.1.min(b.1)
            && c.1 <= a.1.max(b.1)
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> NoGoZone {
        NoGoZone {
            name: "sq".into(),
            vertices_m: vec![(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)],
            floor_msl_m: 100.0,
            ceiling_msl_m: 500.0,
        }
    }

    #[test]
    fn segment_tests_against_a_square() {
        let z = square();
        assert!(z.contains((5.0, 5.0)) && !z.contains((15.0, 5.0)));
        // through the middle, both ends outside
        assert!(z.touches_segment((-5.0, 5.0), (15.0, 5.0)));
        // passing beside it
        assert!(!z.touches_segment((-5.0, 11.0), (15.0, 11.0)));
        // diagonal clipping a corner
        assert!(z.touches_segment((-1.0, 8.0), (3.0, 12.0)));
        // wholly inside
        assert!(z.touches_segment((2.0, 2.0), (3.0, 3.0)));
        assert!(z.overlaps_band(0.0, 150.0) && !z.overlaps_band(600.0, 900.0));
    }
}
