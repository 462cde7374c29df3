//! Geodetic and local frames.
//!
//! * Geodetic: WGS-84 latitude/longitude (degrees) and height (m). Terrain heights and
//!   altitudes are taken as MSL (the DEMs in `assets/` are EGM-referenced orthometric heights).
//! * `LocalFrame`: a local tangent plane at the scene origin. Horizontal positions are East/North
//!   metres of the East-North-Up frame; the vertical coordinate is kept as *altitude MSL* (not the
//!   tangent-plane "up", which would sit ~200 m above the ellipsoid 50 km away), so a flat-earth
//!   vehicle state maps to geodetic positions without a curvature error in height.
//! * NED: North-East-Down, the flight-dynamics convention; `ned = (north, east, -alt_msl)`.
//!
//! Geodesy (ECEF/ENU) uses the `map_3d` crate; geodesic distances and bearings use
//! `geographiclib-rs` (Karney's algorithms).

use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};
use nalgebra::Vector3;

/// A geodetic position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub alt_msl_m: f64,
}

impl Geodetic {
    pub fn new(lat_deg: f64, lon_deg: f64, alt_msl_m: f64) -> Self {
        Self {
            lat_deg,
            lon_deg,
            alt_msl_m,
        }
    }
}

/// Exact ellipsoid inversions every this many points in [`LocalFrame::latlon_along_east`].
pub const ROW_ANCHOR_EVERY: usize = 16;

/// Local tangent-plane frame at a scene origin. The origin's ECEF position and the ENU rotation
/// are computed once, so a conversion costs one rotation and one ECEF ↔ geodetic step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    pub origin_lat_deg: f64,
    pub origin_lon_deg: f64,
    ecef0_m: [f64; 3],
    /// sin/cos of the origin latitude and longitude.
    sl: f64,
    cl: f64,
    so: f64,
    co: f64,
}

impl LocalFrame {
    pub fn new(origin_lat_deg: f64, origin_lon_deg: f64) -> Self {
        let (lat, lon) = (origin_lat_deg.to_radians(), origin_lon_deg.to_radians());
        let (x, y, z) = map_3d::geodetic2ecef(lat, lon, 0.0, map_3d::Ellipsoid::WGS84);
        let (sl, cl) = lat.sin_cos();
        let (so, co) = lon.sin_cos();
        Self {
            origin_lat_deg,
            origin_lon_deg,
            ecef0_m: [x, y, z],
            sl,
            cl,
            so,
            co,
        }
    }

    /// East/North metres (tangent plane at the origin) of a latitude/longitude.
    pub fn en_from_latlon(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let (x, y, z) = map_3d::geodetic2ecef(
            lat_deg.to_radians(),
            lon_deg.to_radians(),
            0.0,
            map_3d::Ellipsoid::WGS84,
        );
        let (dx, dy, dz) = (
            x - self.ecef0_m[0],
            y - self.ecef0_m[1],
            z - self.ecef0_m[2],
        );
        let e = -self.so * dx + self.co * dy;
        let n = -self.sl * self.co * dx - self.sl * self.so * dy + self.cl * dz;
        (e, n)
    }

    /// Latitude/longitude (degrees) under a local East/North point (projected along the local
    /// vertical of the tangent plane onto the ellipsoid).
    pub fn latlon_from_en(&self, east_m: f64, north_m: f64) -> (f64, f64) {
        // ENU → ECEF (up = 0: the tangent-plane point), then ECEF → geodetic latitude/longitude.
        let x = self.ecef0_m[0] - self.so * east_m - self.sl * self.co * north_m;
        let y = self.ecef0_m[1] + self.co * east_m - self.sl * self.so * north_m;
        let z = self.ecef0_m[2] + self.cl * north_m;
        let (lat, lon, _h) = map_3d::ecef2geodetic(x, y, z, map_3d::Ellipsoid::WGS84);
        (lat.to_degrees(), lon.to_degrees())
    }

    /// [`LocalFrame::latlon_from_en`] of `count` points along east (`east0_m + i·spacing_m`,
    /// fixed `north_m`) into `out`: exact every [`ROW_ANCHOR_EVERY`] points and at the last,
    /// linear in between. The interpolation error is below L²·tan φ / (8 R²) rad over the
    /// anchors' spacing L: a few millimetres for L = 16 × 30 m, so a terrain grid of millions
    /// of nodes pays one ellipsoid inversion per 16 of them.
    pub fn latlon_along_east(
        &self,
        east0_m: f64,
        spacing_m: f64,
        count: usize,
        north_m: f64,
        out: &mut Vec<(f64, f64)>,
    ) {
        out.clear();
        if count == 0 {
            return;
        }
        let at = |i: usize| self.latlon_from_en(east0_m + i as f64 * spacing_m, north_m);
        let mut a = 0usize;
        let mut pa = at(0);
        out.push(pa);
        while a + 1 < count {
            let b = (a + ROW_ANCHOR_EVERY).min(count - 1);
            let pb = at(b);
            for i in a + 1..b {
                let f = (i - a) as f64 / (b - a) as f64;
                out.push((pa.0 + f * (pb.0 - pa.0), pa.1 + f * (pb.1 - pa.1)));
            }
            out.push(pb);
            a = b;
            pa = pb;
        }
    }

    /// `ned_from_geodetic`: NED position (north, east, −alt MSL) of a geodetic point.
    pub fn ned_from_geodetic(&self, p: &Geodetic) -> Vector3<f64> {
        let (e, n) = self.en_from_latlon(p.lat_deg, p.lon_deg);
        Vector3::new(n, e, -p.alt_msl_m)
    }

    /// `geodetic_from_ned`.
    pub fn geodetic_from_ned(&self, ned: &Vector3<f64>) -> Geodetic {
        let (lat, lon) = self.latlon_from_en(ned.y, ned.x);
        Geodetic::new(lat, lon, -ned.z)
    }

    /// ENU position (east, north, alt MSL) of a geodetic point; the display frame of recordings.
    pub fn enu_from_geodetic(&self, p: &Geodetic) -> Vector3<f64> {
        let (e, n) = self.en_from_latlon(p.lat_deg, p.lon_deg);
        Vector3::new(e, n, p.alt_msl_m)
    }
}

/// Geodesic distance (m) and initial true bearing (deg, 0 = north, clockwise) from a to b on WGS-84.
pub fn geodesic_inverse(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> (f64, f64) {
    let g = Geodesic::wgs84();
    let (s12, azi1, _azi2, _a12): (f64, f64, f64, f64) = g.inverse(lat1, lon1, lat2, lon2);
    (s12, azi1.rem_euclid(360.0))
}

/// Point reached from (lat, lon) along a geodesic with the given initial bearing and distance.
pub fn geodesic_direct(
    lat_deg: f64,
    lon_deg: f64,
    bearing_deg: f64,
    distance_m: f64,
) -> (f64, f64) {
    let g = Geodesic::wgs84();
    let (lat2, lon2): (f64, f64) = g.direct(lat_deg, lon_deg, bearing_deg, distance_m);
    (lat2, lon2)
}

/// ENU components (east, north, up) of a NED vector.
pub fn enu_from_ned(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, -v.z)
}

/// Navigation on the sphere of mean radius (IUGG R1): fast, and what the point-mass vehicles
/// (quadrotor trip, hybrid mission) fly on. The WGS-84 geodesics are
/// [`geodesic_inverse`] / [`geodesic_direct`].
pub mod sphere {
    /// Mean Earth radius (IUGG R1), m.
    pub const EARTH_MEAN_RADIUS_M: f64 = 6_371_008.8;

    /// Great-circle (haversine) distance, m. Angles in radians.
    pub fn distance_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
        let a = ((lat2 - lat1) / 2.0).sin().powi(2)
            + lat1.cos() * lat2.cos() * ((lon2 - lon1) / 2.0).sin().powi(2);
        2.0 * EARTH_MEAN_RADIUS_M * a.sqrt().min(1.0).asin()
    }

    /// Initial great-circle bearing from point 1 to point 2, rad clockwise from north.
    pub fn bearing_rad(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
        let dlon = lon2 - lon1;
        let y = dlon.sin() * lat2.cos();
        let x = lat1.cos() * lat2.sin() - lat1.sin() * lat2.cos() * dlon.cos();
        y.atan2(x)
    }

    /// Point at `dist_m` along the great circle from (lat, lon) with initial `bearing_rad`
    /// (radians in and out; the longitude is not wrapped).
    pub fn destination(lat: f64, lon: f64, bearing_rad: f64, dist_m: f64) -> (f64, f64) {
        let d = dist_m / EARTH_MEAN_RADIUS_M;
        let lat2 = (lat.sin() * d.cos() + lat.cos() * d.sin() * bearing_rad.cos()).asin();
        let lon2 =
            lon + (bearing_rad.sin() * d.sin() * lat.cos()).atan2(d.cos() - lat.sin() * lat2.sin());
        (lat2, lon2)
    }

    /// [`distance_m`] and the initial true course in degrees [0, 360), from degrees.
    pub fn inverse_deg(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> (f64, f64) {
        let (a, b, c, d) = (
            lat1.to_radians(),
            lon1.to_radians(),
            lat2.to_radians(),
            lon2.to_radians(),
        );
        (
            distance_m(a, b, c, d),
            bearing_rad(a, b, c, d).to_degrees().rem_euclid(360.0),
        )
    }

    /// [`destination`] in degrees, the longitude wrapped to [−180, 180).
    pub fn direct_deg(lat: f64, lon: f64, course_deg: f64, dist_m: f64) -> (f64, f64) {
        let (la, lo) = destination(
            lat.to_radians(),
            lon.to_radians(),
            course_deg.to_radians(),
            dist_m,
        );
        (
            la.to_degrees(),
            (lo.to_degrees() + 540.0).rem_euclid(360.0) - 180.0,
        )
    }
}

/// Wrap an angle to (−π, π].
pub fn wrap_pi(angle_rad: f64) -> f64 {
    let mut a = angle_rad.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI {
        a -= std::f64::consts::TAU;
    }
    a
}

/// Wrap degrees to [0, 360).
pub fn wrap_360(angle_deg: f64) -> f64 {
    angle_deg.rem_euclid(360.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latlon_rows_match_the_exact_inversion_to_a_centimetre() {
        // a 120 km row of 30 m nodes, 60 km north of a 60° N origin (tan φ ≈ 1.8)
        let f = LocalFrame::new(60.0, 10.0);
        let (e0, ds, n, north) = (-60_000.0, 30.0, 4001, 60_000.0);
        let mut row = Vec::new();
        f.latlon_along_east(e0, ds, n, north, &mut row);
        assert_eq!(row.len(), n);
        let mut worst = 0.0f64;
        for (i, &(lat, lon)) in row.iter().enumerate() {
            let (la, lo) = f.latlon_from_en(e0 + i as f64 * ds, north);
            let d_m = ((lat - la).to_radians() * 6.37e6)
                .hypot((lon - lo).to_radians() * 6.37e6 * la.to_radians().cos());
            worst = worst.max(d_m);
        }
        assert!(worst < 0.01, "{worst} m");
        // anchors are exact, the last point included
        assert_eq!(
            row[n - 1],
            f.latlon_from_en(e0 + (n - 1) as f64 * ds, north)
        );
        f.latlon_along_east(0.0, 1.0, 1, 0.0, &mut row);
        assert_eq!(row.len(), 1);
    }

    #[test]
    fn local_frame_round_trip_and_scale() {
        let f = LocalFrame::new(34.2, -118.4);
        let (e, n) = f.en_from_latlon(34.3, -118.3);
        // One degree of latitude near 34° N is 110.9 km (WGS-84 meridian arc);
        // 0.1° is ≈ 11.09 km. One degree of longitude is 92.4 km, so 0.1° ≈ 9.24 km.
        assert!((n - 11_090.0).abs() < 30.0, "{n}");
        assert!((e - 9_230.0).abs() < 30.0, "{e}");
        let (lat, lon) = f.latlon_from_en(e, n);
        assert!(
            (lat - 34.3).abs() < 1e-6 && (lon + 118.3).abs() < 1e-6,
            "{lat} {lon}"
        );
    }

    /// The precomputed rotation agrees with map_3d's full ENU conversions.
    #[test]
    fn fast_path_matches_map_3d() {
        let f = LocalFrame::new(37.5, -122.2);
        for (e, n) in [(0.0, 0.0), (12_345.0, -40_000.0), (-90_000.0, 75_000.0)] {
            let (lat, lon) = f.latlon_from_en(e, n);
            let (la, lo, _) = map_3d::enu2geodetic(
                e,
                n,
                0.0,
                37.5f64.to_radians(),
                -122.2f64.to_radians(),
                0.0,
                map_3d::Ellipsoid::WGS84,
            );
            assert!((lat - la.to_degrees()).abs() < 1e-11 && (lon - lo.to_degrees()).abs() < 1e-11);
            let (e2, n2, _) = map_3d::geodetic2enu(
                la,
                lo,
                0.0,
                37.5f64.to_radians(),
                -122.2f64.to_radians(),
                0.0,
                map_3d::Ellipsoid::WGS84,
            );
            let (e3, n3) = f.en_from_latlon(lat, lon);
            assert!((e2 - e3).abs() < 1e-6 && (n2 - n3).abs() < 1e-6);
        }
    }

    #[test]
    fn geodesic_kvny_ktoa() {
        // KVNY (34.20981, -118.48998) to KTOA (33.80339, -118.33962): about 47 km, bearing ≈ 163°.
        let (d, brg) = geodesic_inverse(34.20981, -118.48998, 33.80339, -118.33962);
        assert!((d - 47_000.0).abs() < 1_000.0, "{d}");
        assert!((brg - 163.0).abs() < 2.0, "{brg}");
        let (lat, lon) = geodesic_direct(34.20981, -118.48998, brg, d);
        assert!((lat - 33.80339).abs() < 1e-7 && (lon + 118.33962).abs() < 1e-7);
    }

    #[test]
    fn wrap() {
        assert!((wrap_pi(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_pi(-0.5) + 0.5).abs() < 1e-12);
        assert_eq!(wrap_360(-10.0), 350.0);
    }
}
