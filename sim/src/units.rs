//! Unit conversions, used only where a file or a user speaks in non-SI units
//! (`airspeed_kias`, `alt_ft`, `climb_rate_fpm`). Inside the code everything is SI. Also how a
//! value is written in an error message ([`number_text`]).

/// Standard gravity, m/s² (ISO 2533, exact).
pub const G0_MPS2: f64 = 9.806_65;
/// One international knot in m/s (1852 m / 3600 s, exact).
pub const MPS_PER_KT: f64 = 1852.0 / 3600.0;
/// One international foot in metres (exact).
pub const M_PER_FT: f64 = 0.3048;
/// One nautical mile in metres (exact).
pub const M_PER_NMI: f64 = 1852.0;
/// One avoirdupois pound in kilograms (exact).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// One pound-force in newtons.
pub const N_PER_LBF: f64 = KG_PER_LB * G0_MPS2;
/// One horsepower (mechanical, 550 ft·lbf/s) in watts.
pub const W_PER_HP: f64 = 745.699_871_582_270_2;
/// 0 °C in kelvin.
pub const ZERO_C_IN_K: f64 = 273.15;

pub fn kt_to_mps(kt: f64) -> f64 {
    kt * MPS_PER_KT
}
pub fn mps_to_kt(mps: f64) -> f64 {
    mps / MPS_PER_KT
}
pub fn ft_to_m(ft: f64) -> f64 {
    ft * M_PER_FT
}
pub fn m_to_ft(m: f64) -> f64 {
    m / M_PER_FT
}
/// Feet per minute to metres per second.
pub fn fpm_to_mps(fpm: f64) -> f64 {
    fpm * M_PER_FT / 60.0
}
pub fn mps_to_fpm(mps: f64) -> f64 {
    mps * 60.0 / M_PER_FT
}
pub fn nmi_to_m(nmi: f64) -> f64 {
    nmi * M_PER_NMI
}
pub fn c_to_k(temp_c: f64) -> f64 {
    temp_c + ZERO_C_IN_K
}
pub fn k_to_c(temp_k: f64) -> f64 {
    temp_k - ZERO_C_IN_K
}
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::TAU / 60.0
}
pub fn rad_s_to_rpm(rad_s: f64) -> f64 {
    rad_s * 60.0 / std::f64::consts::TAU
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_definitions() {
        // 1 kt = 1852/3600 m/s; 100 kt = 51.4444 m/s
        assert!((kt_to_mps(100.0) - 51.444_444_444).abs() < 1e-6);
        assert!((ft_to_m(10_000.0) - 3048.0).abs() < 1e-9);
        assert!((fpm_to_mps(1000.0) - 5.08).abs() < 1e-12);
        assert!((rpm_to_rad_s(2500.0) - 261.799_387_8).abs() < 1e-6);
        // 5800 lb = 2630.8 kg
        assert!((5800.0 * KG_PER_LB - 2630.836).abs() < 1e-3);
    }
}

/// A value as an error message shows it: plain for everyday magnitudes, in exponent form when
/// plain would run to dozens of digits (`1e308`, not 309 digits; `1e-20`, not 0.00000…).
pub fn number_text(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod number_text_tests {
    #[test]
    fn extreme_values_are_short() {
        use super::number_text;
        assert_eq!(number_text(1e308), "1e308");
        assert_eq!(number_text(-2.5e-20), "-2.5e-20");
        assert_eq!(number_text(4294967296.0), "4.294967296e9");
        assert_eq!(number_text(60000.0), "60000");
        assert_eq!(number_text(0.05), "0.05");
        assert_eq!(number_text(0.0), "0");
        assert_eq!(number_text(f64::NAN), "NaN");
    }
}
