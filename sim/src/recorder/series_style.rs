//! How a recorded series is shown: its legend name with the unit spelled out, and a fixed
//! colour (issue 13). Viewer-independent; the Rerun recorder logs both once per series.

/// Units spelled at the end of our series names (`docs/entity-paths*.md`), longest first.
const UNIT_SUFFIXES: [(&str, &str); 19] = [
    ("_g_per_h", "g/h"),
    ("_deg_s", "deg/s"),
    ("_kwh", "kWh"),
    ("_mps", "m/s"),
    ("_fpm", "ft/min"),
    ("_rpm", "rpm"),
    ("_deg", "deg"),
    ("_kw", "kW"),
    ("_nm", "N·m"),
    ("_kg", "kg"),
    ("_ft", "ft"),
    ("_kt", "kt"),
    ("_w", "W"),
    ("_c", "°C"),
    ("_v", "V"),
    ("_a", "A"),
    ("_m", "m"),
    ("_n", "N"),
    ("_s", "s"),
];

/// The legend name of a series: its path after the strategy prefix, words for the leaf and
/// the unit in brackets (`strategy/ftca/rotor/1/power_kw` → `rotor 1 power [kW]`).
pub fn series_label(path: &str) -> String {
    let mut parts: Vec<&str> = path.split('/').collect();
    if parts.first() == Some(&"strategy") && parts.len() > 2 {
        parts.drain(..2);
    }
    let leaf = parts.pop().unwrap_or_default();
    let (stem, unit) = UNIT_SUFFIXES
        .iter()
        .find_map(|(suf, unit)| leaf.strip_suffix(suf).map(|s| (s, Some(*unit))))
        .filter(|(s, _)| !s.is_empty())
        .unwrap_or((leaf, None));
    let mut words: Vec<String> = parts.iter().map(|p| p.replace('_', " ")).collect();
    // `kias` and the like are their own unit
    words.push(stem.replace('_', " "));
    let name = words.join(" ");
    match unit {
        Some(u) => format!("{name} [{u}]"),
        None => name,
    }
}

/// A fixed colour per series: by the number in its path (the same rotor, motor or inverter
/// the same colour in every strategy and every plot), else by its leaf name.
pub fn series_color(path: &str) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 10] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ];
    let index = path
        .split('/')
        .find_map(|p| p.parse::<usize>().ok())
        .map(|n| n.saturating_sub(1))
        .unwrap_or_else(|| {
            let leaf = path.rsplit('/').next().unwrap_or_default();
            leaf.bytes()
                .fold(0usize, |h, b| h.wrapping_mul(31).wrapping_add(b as usize))
        });
    PALETTE[index % PALETTE.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_are_named_with_units_and_rotors_keep_their_colour() {
        assert_eq!(
            series_label("strategy/ftca/rotor/1/power_kw"),
            "rotor 1 power [kW]"
        );
        assert_eq!(series_label("flight/alt_msl_m"), "flight alt msl [m]");
        assert_eq!(
            series_label("motor/3/winding_temp_c"),
            "motor 3 winding temp [°C]"
        );
        assert_eq!(series_label("flight/kias"), "flight kias");
        assert_eq!(
            series_color("strategy/mirror/rotor/4/power_kw"),
            series_color("strategy/ftca/motor/4/winding_temp_c")
        );
        assert_ne!(
            series_color("strategy/ftca/rotor/4/power_kw"),
            series_color("strategy/ftca/rotor/5/power_kw")
        );
    }
}
