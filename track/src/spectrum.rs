//! The published spectra of vertical track irregularity, as one-sided power spectral densities in
//! the angular wavenumber Ω (rad/m): S(Ω) in m²/(rad/m), so that the variance of the profile is
//! ∫ S(Ω) dΩ over the band it is generated in.

use std::f64::consts::PI;

/// A family and class of irregularity spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spectrum {
    /// ISO 8608:2016 (road profiles, Table 1) class A..H as 0..7: G_d(n) = G_d(n₀) (n/n₀)⁻², n₀ = 0.1
    /// cycles/m, G_d(n₀) the class's geometric mean, 16·4^k × 10⁻⁶ m³ (A: 16e-6, B: 64e-6, …).
    Iso8608(u8),
    /// The US Federal Railroad Administration's track classes 1..6 (Hamid & Yang 1981, as tabulated in
    /// Zhai, Vehicle–Track Coupled Dynamics, 2020, Table 2.3): S(Ω) = k A_v Ω_c² / (Ω² (Ω² + Ω_c²)),
    /// k = 0.25, Ω_c = 0.8245 rad/m, A_v per class in cm² rad/m.
    Fra(u8),
    /// The German spectrum of low disturbance: S(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)), Ω_c =
    /// 0.8246 rad/m, Ω_r = 0.0206 rad/m, A_v = 4.032e-7 m² rad/m.
    GermanLow,
    /// The same, high disturbance: A_v = 1.080e-6 m² rad/m.
    GermanHigh,
}

/// ISO 8608's n₀, cycles/m.
pub const ISO_N0: f64 = 0.1;

/// The FRA classes' A_v, cm² rad/m, class 1 first.
pub const FRA_AV: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];

/// The FRA spectrum's Ω_c, rad/m.
pub const FRA_OMEGA_C: f64 = 0.8245;
/// The FRA spectrum's factor k.
pub const FRA_K: f64 = 0.25;

/// The German spectra's Ω_c and Ω_r, rad/m.
pub const GERMAN_OMEGA_C: f64 = 0.8246;
/// The German spectra's Ω_r, rad/m.
pub const GERMAN_OMEGA_R: f64 = 0.0206;
/// A_v of the low and the high disturbance German spectrum, m² rad/m.
pub const GERMAN_AV: [f64; 2] = [4.032e-7, 1.080e-6];

impl Spectrum {
    /// S(Ω), m²/(rad/m), one-sided, Ω > 0 in rad/m.
    pub fn density(self, omega: f64) -> f64 {
        let w2 = omega * omega;
        match self {
            Spectrum::Iso8608(class) if class < 8 => {
                // G_d(n) in m²/(cycles/m) at n = Ω / 2π; S(Ω) = G_d(n) / 2π.
                let g0 = 16e-6 * 4f64.powi(class as i32);
                let n = omega / (2.0 * PI);
                g0 * (n / ISO_N0).powi(-2) / (2.0 * PI)
            }
            Spectrum::Fra(class @ 1..=6) => {
                let av = FRA_AV[(class - 1) as usize] * 1e-4;
                let wc2 = FRA_OMEGA_C * FRA_OMEGA_C;
                FRA_K * av * wc2 / (w2 * (w2 + wc2))
            }
            Spectrum::GermanLow | Spectrum::GermanHigh => {
                let av = GERMAN_AV[usize::from(self == Spectrum::GermanHigh)];
                let (wc2, wr2) = (GERMAN_OMEGA_C * GERMAN_OMEGA_C, GERMAN_OMEGA_R * GERMAN_OMEGA_R);
                av * wc2 / ((w2 + wr2) * (w2 + wc2))
            }
            // A class outside ISO 8608's A..H or the FRA's 1..6 (`named` makes none).
            _ => f64::NAN,
        }
    }

    /// ∫ S(Ω) dΩ from Ω₀ to Ω₁, m² (composite Simpson on ln Ω, 512 panels per decade and at least 16:
    /// the densities are smooth power laws there, so the rule is exact to about 1e-11); NaN for a band
    /// that is not 0 < Ω₀ ≤ Ω₁ < ∞.
    pub fn variance(self, omega0: f64, omega1: f64) -> f64 {
        if !(omega0 > 0.0 && omega1 >= omega0 && omega1.is_finite()) {
            return f64::NAN;
        }
        let (a, b) = (omega0.ln(), omega1.ln());
        let panels = (((b - a) / std::f64::consts::LN_10 * 256.0).ceil() as usize).max(8) * 2;
        let h = (b - a) / panels as f64;
        let f = |u: f64| self.density(u.exp()) * u.exp();
        let mut sum = f(a) + f(b);
        for k in 1..panels {
            sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(a + k as f64 * h);
        }
        sum * h / 3.0
    }

    /// The name a scenario gives it (`iso8608-a`, `fra-6`, `german-low`).
    pub fn name(self) -> String {
        match self {
            Spectrum::Iso8608(class) => format!("iso8608-{}", (b'a'.saturating_add(class)) as char),
            Spectrum::Fra(class) => format!("fra-{class}"),
            Spectrum::GermanLow => "german-low".into(),
            Spectrum::GermanHigh => "german-high".into(),
        }
    }

    /// The spectrum a scenario names, if any.
    pub fn named(name: &str) -> Option<Spectrum> {
        match name {
            "german-low" => Some(Spectrum::GermanLow),
            "german-high" => Some(Spectrum::GermanHigh),
            _ => {
                if let Some(c) = name.strip_prefix("iso8608-") {
                    let c = c.as_bytes();
                    (c.len() == 1 && (b'a'..=b'h').contains(&c[0])).then(|| Spectrum::Iso8608(c[0] - b'a'))
                } else if let Some(c) = name.strip_prefix("fra-") {
                    c.parse::<u8>().ok().filter(|c| (1..=6).contains(c)).map(Spectrum::Fra)
                } else {
                    None
                }
            }
        }
    }

    /// Every spectrum, for listings and tests.
    pub fn all() -> Vec<Spectrum> {
        let mut all: Vec<Spectrum> = (0..8).map(Spectrum::Iso8608).collect();
        all.extend((1..=6).map(Spectrum::Fra));
        all.extend([Spectrum::GermanLow, Spectrum::GermanHigh]);
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 8608's class A at n₀ is 16e-6 m³ in cycles/m, and each class four times the one before;
    /// the FRA class 6 and the German high spectrum agree within a factor of two at 10 m (both
    /// describe good main-line track).
    #[test]
    fn published_values() {
        let at_n0 = Spectrum::Iso8608(0).density(2.0 * PI * ISO_N0) * 2.0 * PI;
        assert!((at_n0 - 16e-6).abs() < 1e-18);
        let ratio = Spectrum::Iso8608(3).density(1.0) / Spectrum::Iso8608(2).density(1.0);
        assert!((ratio - 4.0).abs() < 1e-12);
        let w = 2.0 * PI / 10.0;
        let r = Spectrum::Fra(6).density(w) / Spectrum::GermanHigh.density(w);
        assert!(r > 0.5 && r < 2.0, "{r}");
        for s in Spectrum::all() {
            assert_eq!(Spectrum::named(&s.name()), Some(s));
        }
        assert_eq!(Spectrum::named("fra-7"), None);
        assert_eq!(Spectrum::named("iso8608-i"), None);
    }

    /// The Simpson rule against the closed form of ISO 8608's ∫ C Ω⁻² dΩ = C (1/Ω₀ − 1/Ω₁).
    #[test]
    fn variance_against_a_closed_form() {
        let s = Spectrum::Iso8608(2);
        let c = s.density(1.0);
        let (w0, w1) = (2.0 * PI / 120.0, 2.0 * PI);
        let exact = c * (1.0 / w0 - 1.0 / w1);
        assert!((s.variance(w0, w1) / exact - 1.0).abs() < 1e-10);
    }
}
