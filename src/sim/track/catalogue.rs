//! Standard track-irregularity spectra of the railway literature, beside the paper's Table 2
//! (docs/model.md §3): the FRA track classes 1–6 and the ORE B176 low and high levels.
//!
//! Each spectrum is the one-sided PSD of a spatial process along the track, as a function of
//! the spatial frequency Ω (rad/m), normalised so that its variance is `∫_0^∞ S(Ω) dΩ`; the
//! PSD in time at speed v is then `G(ω) = S(ω/v)/v` with `∫_0^∞ G dω` the same variance, the
//! convention of docs/model.md §3. Two processes describe the vertical geometry of a track:
//!
//! - the vertical profile z (the mean of the two rails), S_v in m²/(rad/m);
//! - the cross level, as the roll angle θ of the track, S_θ in rad²/(rad/m).
//!
//! The model's rails are then `η_L = z + s·θ`, `η_R = z − s·θ` with z and θ independent and s
//! the half contact-point spacing of the vehicle (`geometry.s`). Published cross-level spectra
//! give either the angle (ORE B176: S_θ = (A/b²)·…) or the height difference Δh of the two rails
//! (FRA, cm²/(rad/m)), both referred to standard-gauge track with rail centres 2b = 1.5 m apart;
//! the height difference becomes the angle θ = Δh/(2b), so a car with another spacing (1520 mm
//! gauge: 2s ≈ 1.6 m) sees the same track roll, and a height difference (s/b)·Δh.
//!
//! Sources, and how they are read here:
//!
//! - FRA classes 1–6: Hamid A, Yang T-L. *Analytical descriptions of track geometry
//!   variations.* Transportation Research Record 838 (1981) 19–26, as tabulated by Garg VK,
//!   Dukkipati RV, *Dynamics of Railway Vehicle Systems*, Academic Press 1984, §11:
//!   `S_v = k·A_v·Ω_c²/(Ω²(Ω² + Ω_c²))`, `S_c = 4k·A_v·Ω_c²/((Ω² + Ω_c²)(Ω² + Ω_s²))`,
//!   k = 0.25, Ω_c = 0.8245 rad/m, Ω_s = 0.6046 rad/m, A_v per class in cm²·rad/m. The tables
//!   state a validity band of wavelengths 1.524–304.8 m (5–1000 ft). S_v diverges like 1/Ω² at
//!   long wavelengths, so a low cut-off is needed for a finite variance: here the vertical
//!   profile is multiplied by the second-order high-pass `Ω⁴/(Ω⁴ + Ω_0⁴)` with
//!   Ω_0 = 2π/304.8 m (the long end of the band), which leaves S_v within 1 % for wavelengths
//!   below 91 m and halves it at 304.8 m; it is the kind of filter a track recording car
//!   applies. Short of 1.524 m the formula is extrapolated (its Ω⁻⁴ tail), since the
//!   wheelset and axle-box indicators need those wavelengths. The variance and the coupler
//!   displacement, which follow the longest waves quasi-statically, depend on Ω_0; the
//!   accelerations and dynamic coefficients hardly do.
//! - ORE B176 low and high: ORE Question B176, *Bogies with steered or steering wheelsets*,
//!   Report No. 1 (1989), in the form used by the later ERRI B176 reports and the simulation
//!   literature: `S_v = A·Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²))`,
//!   `S_θ = (A/b²)·Ω_c²·Ω²/((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²))`, Ω_c = 0.8246, Ω_r = 0.0206,
//!   Ω_s = 0.4380 rad/m, b = 0.75 m, A = 4.032e-7 (low) and 1.080e-6 (high) m·rad. The
//!   spectrum is finite at Ω = 0, so no cut-off is needed. A check: the GENSYS track manual
//!   (program TRC_IPSD) tabulates "ORE B176 high level" vertical as 8.2268e-3 m²/(1/m) at
//!   314.16 m waves and 4.0897e-4 at 50 m, which is 2π·S_v of this formula (one-sided, per
//!   cycle/m instead of per rad/m) to 0.01 %; the tests check this.
//!
//! Whether the FRA and ORE formulas are one- or two-sided is not stated uniformly in the
//! literature; both are read here as one-sided in Ω > 0 (the reading the GENSYS table confirms
//! for ORE B176, and the one under which FRA class 6 has a vertical r.m.s. of ≈ 6 mm over its
//! validity band, as recorded for high-quality track).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Names of the spectra a random track may take (`"track": {"spectrum": …}`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
pub enum SpectrumName {
    /// Eq. 5 with the paper's Table 2 and the request's `variance_mm2` and `components`.
    #[default]
    #[serde(rename = "paper-table-2")]
    PaperTable2,
    #[serde(rename = "fra-1")]
    Fra1,
    #[serde(rename = "fra-2")]
    Fra2,
    #[serde(rename = "fra-3")]
    Fra3,
    #[serde(rename = "fra-4")]
    Fra4,
    #[serde(rename = "fra-5")]
    Fra5,
    #[serde(rename = "fra-6")]
    Fra6,
    #[serde(rename = "ore-b176-low")]
    OreB176Low,
    #[serde(rename = "ore-b176-high")]
    OreB176High,
}

impl SpectrumName {
    pub const ALL: [SpectrumName; 9] = [
        SpectrumName::PaperTable2,
        SpectrumName::Fra1,
        SpectrumName::Fra2,
        SpectrumName::Fra3,
        SpectrumName::Fra4,
        SpectrumName::Fra5,
        SpectrumName::Fra6,
        SpectrumName::OreB176Low,
        SpectrumName::OreB176High,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            SpectrumName::PaperTable2 => "paper-table-2",
            SpectrumName::Fra1 => "fra-1",
            SpectrumName::Fra2 => "fra-2",
            SpectrumName::Fra3 => "fra-3",
            SpectrumName::Fra4 => "fra-4",
            SpectrumName::Fra5 => "fra-5",
            SpectrumName::Fra6 => "fra-6",
            SpectrumName::OreB176Low => "ore-b176-low",
            SpectrumName::OreB176High => "ore-b176-high",
        }
    }

    /// The literature spectrum of this name; `None` for the paper's eq. 5, which the request's
    /// own parameters define.
    pub fn standard(self) -> Option<StandardSpectrum> {
        let fra = |class: usize| {
            Some(StandardSpectrum::Fra {
                class,
                a_v_cm2: FRA_A_V_CM2[class - 1],
            })
        };
        match self {
            SpectrumName::PaperTable2 => None,
            SpectrumName::Fra1 => fra(1),
            SpectrumName::Fra2 => fra(2),
            SpectrumName::Fra3 => fra(3),
            SpectrumName::Fra4 => fra(4),
            SpectrumName::Fra5 => fra(5),
            SpectrumName::Fra6 => fra(6),
            SpectrumName::OreB176Low => Some(StandardSpectrum::OreB176 {
                level: "low",
                a_m_rad: ORE_A_LOW,
            }),
            SpectrumName::OreB176High => Some(StandardSpectrum::OreB176 {
                level: "high",
                a_m_rad: ORE_A_HIGH,
            }),
        }
    }
}

/// FRA: k, Ω_c, Ω_s (Hamid & Yang 1981; Garg & Dukkipati 1984).
pub const FRA_K: f64 = 0.25;
pub const FRA_OMEGA_C: f64 = 0.8245;
pub const FRA_OMEGA_S: f64 = 0.6046;
/// A_v of FRA classes 1..6, cm²·rad/m.
pub const FRA_A_V_CM2: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
/// The FRA validity band of wavelengths, m (5 ft – 1000 ft).
pub const FRA_WAVELENGTHS_M: [f64; 2] = [1.524, 304.8];
/// ORE B176: Ω_c, Ω_r, Ω_s (rad/m), b (m), A (m·rad).
pub const ORE_OMEGA_C: f64 = 0.8246;
pub const ORE_OMEGA_R: f64 = 0.0206;
pub const ORE_OMEGA_S: f64 = 0.4380;
pub const ORE_B_M: f64 = 0.75;
pub const ORE_A_LOW: f64 = 4.032e-7;
pub const ORE_A_HIGH: f64 = 1.080e-6;
/// Half the rail spacing the published cross levels refer to (standard gauge), m.
pub const REFERENCE_HALF_SPACING_M: f64 = 0.75;

const CM2_TO_M2: f64 = 1e-4;

/// Ω_0 of the FRA low cut-off, rad/m: the long end of the validity band.
pub fn fra_cutoff() -> f64 {
    2.0 * PI / FRA_WAVELENGTHS_M[1]
}

/// A spectrum of the literature with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StandardSpectrum {
    Fra { class: usize, a_v_cm2: f64 },
    OreB176 { level: &'static str, a_m_rad: f64 },
}

impl StandardSpectrum {
    /// Vertical profile z, one-sided, m²/(rad/m), at Ω (rad/m); the FRA with its low cut-off.
    pub fn vertical(&self, omega: f64) -> f64 {
        let o2 = omega * omega;
        match *self {
            StandardSpectrum::Fra { a_v_cm2, .. } => {
                let oc2 = FRA_OMEGA_C * FRA_OMEGA_C;
                let o04 = fra_cutoff().powi(4);
                // k·A·Ωc²/(Ω²(Ω²+Ωc²)) · Ω⁴/(Ω⁴+Ω0⁴), written without the 0/0 at Ω = 0.
                FRA_K * a_v_cm2 * CM2_TO_M2 * oc2 * o2 / ((o2 + oc2) * (o2 * o2 + o04))
            }
            StandardSpectrum::OreB176 { a_m_rad, .. } => {
                let oc2 = ORE_OMEGA_C * ORE_OMEGA_C;
                a_m_rad * oc2 / ((o2 + ORE_OMEGA_R * ORE_OMEGA_R) * (o2 + oc2))
            }
        }
    }

    /// The vertical profile as published, without a cut-off (FRA: diverges at Ω = 0).
    pub fn vertical_published(&self, omega: f64) -> f64 {
        match *self {
            StandardSpectrum::Fra { a_v_cm2, .. } => {
                let (o2, oc2) = (omega * omega, FRA_OMEGA_C * FRA_OMEGA_C);
                FRA_K * a_v_cm2 * CM2_TO_M2 * oc2 / (o2 * (o2 + oc2))
            }
            StandardSpectrum::OreB176 { .. } => self.vertical(omega),
        }
    }

    /// Cross level as the roll angle θ of the track, one-sided, rad²/(rad/m).
    pub fn cross_level_angle(&self, omega: f64) -> f64 {
        let o2 = omega * omega;
        match *self {
            StandardSpectrum::Fra { a_v_cm2, .. } => {
                let oc2 = FRA_OMEGA_C * FRA_OMEGA_C;
                let os2 = FRA_OMEGA_S * FRA_OMEGA_S;
                let height = 4.0 * FRA_K * a_v_cm2 * CM2_TO_M2 * oc2 / ((o2 + oc2) * (o2 + os2));
                height / (2.0 * REFERENCE_HALF_SPACING_M).powi(2)
            }
            StandardSpectrum::OreB176 { a_m_rad, .. } => {
                let oc2 = ORE_OMEGA_C * ORE_OMEGA_C;
                let den = (o2 + ORE_OMEGA_R * ORE_OMEGA_R)
                    * (o2 + oc2)
                    * (o2 + ORE_OMEGA_S * ORE_OMEGA_S);
                a_m_rad / (ORE_B_M * ORE_B_M) * oc2 * o2 / den
            }
        }
    }

    /// Rail PSDs in time at speed `v` (m/s) for a car with half contact spacing `s` (m):
    /// one-sided, m²·s/rad, at ω (rad/s).
    pub fn rails(&self, omega: f64, v: f64, s: f64) -> RailPsd {
        let big = omega.abs() / v;
        let z = self.vertical(big) / v;
        let half_difference = s * s * self.cross_level_angle(big) / v;
        RailPsd {
            direct: z + half_difference,
            cross: z - half_difference,
        }
    }

    /// ∫_0^∞ S_v dΩ, the variance of the vertical profile, m².
    pub fn vertical_variance(&self) -> f64 {
        self.variance_of(&|o| self.vertical(o))
    }

    /// ∫_0^∞ S_θ dΩ, the variance of the roll angle, rad².
    pub fn cross_level_variance(&self) -> f64 {
        self.variance_of(&|o| self.cross_level_angle(o))
    }

    /// Adaptive Gauss–Kronrod on geometric breaks around the pole scales, and the Ω⁻⁴ tail
    /// (both spectra fall as Ω⁻⁴) beyond 10⁴ times the largest scale in closed form.
    fn variance_of(&self, s: &dyn Fn(f64) -> f64) -> f64 {
        let scales = self.scales();
        let lo = scales.iter().copied().fold(f64::INFINITY, f64::min) * 1e-3;
        let end = scales.iter().copied().fold(0.0, f64::max) * 1e4;
        let mut breaks = vec![0.0];
        let mut x = lo;
        while x < end {
            breaks.push(x);
            x *= 1.5;
        }
        breaks.push(end);
        let tail = s(end) * end / 3.0;
        // The tolerance relative to a midpoint-rule estimate of the integral: 1e-13 of it is
        // well above the rounding of the running error sum, which no bisection removes.
        let rough: f64 = breaks
            .windows(2)
            .map(|w| s(0.5 * (w[0] + w[1])) * (w[1] - w[0]))
            .sum();
        let tol = 1e-13 * rough.max(f64::MIN_POSITIVE);
        crate::sim::numeric::quadrature::adaptive_gk15(&s, &breaks, tol, 1 << 14) + tail
    }

    /// Spatial frequencies (rad/m) of the poles of the spectrum: where a quadrature grid or a
    /// sampling of the spectrum must be fine.
    pub fn scales(&self) -> Vec<f64> {
        match self {
            StandardSpectrum::Fra { .. } => vec![fra_cutoff(), FRA_OMEGA_S, FRA_OMEGA_C],
            StandardSpectrum::OreB176 { .. } => vec![ORE_OMEGA_R, ORE_OMEGA_S, ORE_OMEGA_C],
        }
    }
}

/// The 2×2 PSD matrix of the rails, which is real and symmetric: S_LL = S_RR = `direct`,
/// S_LR = `cross` (z and θ independent: S_LL = S_z + s²S_θ, S_LR = S_z − s²S_θ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailPsd {
    pub direct: f64,
    pub cross: f64,
}

/// One entry of `GET /v1/track-spectra`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "name": "ore-b176-low",
    "title": "ORE B176, low level",
    "vertical": "S_v(Ω) = A·Ω_c²/((Ω²+Ω_r²)(Ω²+Ω_c²)), m²/(rad/m), one-sided",
    "cross_level": "S_θ(Ω) = (A/b²)·Ω_c²Ω²/((Ω²+Ω_r²)(Ω²+Ω_c²)(Ω²+Ω_s²)), rad²/(rad/m): the track roll angle",
    "parameters": {"a_m_rad": 4.032e-7, "omega_c_rad_m": 0.8246, "omega_r_rad_m": 0.0206,
                   "omega_s_rad_m": 0.438, "b_m": 0.75},
    "validity_wavelengths_m": null,
    "notes": "Finite at every wavelength, used as published at all of them; the car's rails differ by 2s·θ.",
    "source": "ORE B176 (ERRI B176) Report No. 1, Utrecht 1989, in the form of the ERRI B176 reports and the simulation literature"
}))]
pub struct SpectrumInfo {
    /// The name to give as `track.spectrum`.
    pub name: String,
    pub title: String,
    /// The published formula of the vertical profile, and of the cross level where given.
    pub vertical: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_level: Option<String>,
    /// Parameter values, with units in the keys.
    #[schema(value_type = Object)]
    pub parameters: serde_json::Map<String, serde_json::Value>,
    /// Wavelengths the source says the spectrum describes, m (`null`: not stated).
    pub validity_wavelengths_m: Option<[f64; 2]>,
    /// What this implementation does outside that band or where the formula is singular.
    pub notes: String,
    pub source: String,
}

const FRA_SOURCE: &str = "Hamid A, Yang T-L, Analytical descriptions of track geometry \
    variations, Transportation Research Record 838 (1981) 19-26; Garg VK, Dukkipati RV, \
    Dynamics of Railway Vehicle Systems, Academic Press 1984";
const ORE_SOURCE: &str = "ORE B176 (ERRI B176) Report No. 1, Utrecht 1989, in the form of the \
    ERRI B176 reports and the simulation literature";

/// The catalogue, for `GET /v1/track-spectra`.
pub fn catalogue() -> Vec<SpectrumInfo> {
    SpectrumName::ALL.iter().map(|&n| info(n)).collect()
}

fn info(name: SpectrumName) -> SpectrumInfo {
    let mut info = match name.standard() {
        None => paper_info(),
        Some(StandardSpectrum::Fra { class, a_v_cm2 }) => fra_info(class, a_v_cm2),
        Some(StandardSpectrum::OreB176 { level, a_m_rad }) => ore_info(level, a_m_rad),
    };
    info.name = name.as_str().into();
    info
}

/// The parameters of a spectrum, keyed with their units.
fn parameters(values: &[(&str, f64)]) -> serde_json::Map<String, serde_json::Value> {
    values
        .iter()
        .map(|&(k, v)| (k.to_string(), serde_json::json!(v)))
        .collect()
}

fn paper_info() -> SpectrumInfo {
    SpectrumInfo {
        name: String::new(),
        title: "The paper's eq. 5 with Table 2 (the default)".to_string(),
        vertical: "G(ω,v) = S²/(2√π)·Σ a_j/(α_j v)·{exp[-(ω+ω_j v)²/(4α_j²v²)] + exp[-(ω-ω_j v)²/(4α_j²v²)]}".into(),
        cross_level: None,
        parameters: parameters(&[("variance_mm2", 13.01)]),
        validity_wavelengths_m: None,
        notes: "Left and right rails independent, or coherent with `coherence`; `variance_mm2` \
                and `components` may be set (docs/model.md §3)."
            .to_string(),
        source: "Liubarskyi et al., Eksploatacja i Niezawodnosc 24(4) 2022, eq. 5 and Table 2".into(),
    }
}

fn fra_info(class: usize, a_v_cm2: f64) -> SpectrumInfo {
    SpectrumInfo {
        name: String::new(),
        title: format!("FRA track class {class}"),
        vertical: "S_v(Ω) = k·A_v·Ω_c²/(Ω²(Ω²+Ω_c²)), cm²/(rad/m), one-sided".into(),
        cross_level: Some("S_c(Ω) = 4k·A_v·Ω_c²/((Ω²+Ω_c²)(Ω²+Ω_s²)), cm²/(rad/m): the height difference of rails 1.5 m apart".into()),
        parameters: parameters(&[
            ("k", FRA_K),
            ("omega_c_rad_m", FRA_OMEGA_C),
            ("omega_s_rad_m", FRA_OMEGA_S),
            ("a_v_cm2_rad_m", a_v_cm2),
            ("cutoff_omega_0_rad_m", fra_cutoff()),
            ("reference_half_spacing_m", REFERENCE_HALF_SPACING_M),
        ]),
        validity_wavelengths_m: Some(FRA_WAVELENGTHS_M),
        notes: "S_v is multiplied by Ω⁴/(Ω⁴+Ω_0⁴), Ω_0 = 2π/304.8 m, for a finite variance (within 1 % \
                below 91 m wavelength); beyond 1.524 m the formula is extrapolated. The cross level \
                is taken as the track roll angle Δh/1.5 m, so the car's rails differ by 2s·θ."
            .to_string(),
        source: FRA_SOURCE.into(),
    }
}

fn ore_info(level: &str, a_m_rad: f64) -> SpectrumInfo {
    SpectrumInfo {
        name: String::new(),
        title: format!("ORE B176, {level} level"),
        vertical: "S_v(Ω) = A·Ω_c²/((Ω²+Ω_r²)(Ω²+Ω_c²)), m²/(rad/m), one-sided".into(),
        cross_level: Some("S_θ(Ω) = (A/b²)·Ω_c²Ω²/((Ω²+Ω_r²)(Ω²+Ω_c²)(Ω²+Ω_s²)), rad²/(rad/m): the track roll angle".into()),
        parameters: parameters(&[
            ("a_m_rad", a_m_rad),
            ("omega_c_rad_m", ORE_OMEGA_C),
            ("omega_r_rad_m", ORE_OMEGA_R),
            ("omega_s_rad_m", ORE_OMEGA_S),
            ("b_m", ORE_B_M),
        ]),
        validity_wavelengths_m: None,
        notes: "Finite at every wavelength, used as published at all of them; the car's rails differ \
                by 2s·θ."
            .to_string(),
        source: ORE_SOURCE.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(f64::MIN_POSITIVE)
    }

    /// Values worked by hand from the published formulas (a calculator, not this code).
    #[test]
    fn fra_class_4_vertical_and_cross_level_by_hand() {
        let fra4 = SpectrumName::Fra4.standard().unwrap();
        // Ω = 0.5: 0.25·0.5376·0.679800/(0.25·(0.25 + 0.679800)) = 0.0913651/0.232450
        //        = 0.393053 cm²/(rad/m) = 3.93053e-5 m²/(rad/m)
        assert!(close(fra4.vertical_published(0.5), 3.93053e-5, 1e-5));
        // Cross level at Ω = 0.5: 4·0.25·0.5376·0.67980/((0.92980)(0.25 + 0.365541))
        //        = 0.365460/0.572330 = 0.638548 cm²; as an angle over 1.5 m: /2.25
        let theta = fra4.cross_level_angle(0.5);
        assert!(close(theta, 0.638548e-4 / 2.25, 1e-5), "{theta}");
    }

    #[test]
    fn fra_classes_scale_with_a_v_and_the_cut_off_acts_only_at_long_waves() {
        let f = |n: SpectrumName| n.standard().unwrap();
        let ratio = f(SpectrumName::Fra1).vertical(1.0) / f(SpectrumName::Fra6).vertical(1.0);
        assert!(close(ratio, 1.2107 / 0.0339, 1e-12));
        let fra6 = f(SpectrumName::Fra6);
        let within = |lambda: f64| {
            let o = 2.0 * PI / lambda;
            fra6.vertical(o) / fra6.vertical_published(o)
        };
        assert!(within(91.0) > 0.99 && within(10.0) > 0.999_99);
        assert!(close(within(304.8), 0.5, 1e-12));
        assert!(fra6.vertical(0.0) == 0.0 && fra6.vertical(1e-9).is_finite());
    }

    #[test]
    fn ore_b176_by_hand_and_against_the_gensys_table() {
        let high = SpectrumName::OreB176High.standard().unwrap();
        let low = SpectrumName::OreB176Low.standard().unwrap();
        // Ω = 0: A/Ω_r² = 1.080e-6/4.2436e-4 = 2.545009e-3 m²/(rad/m).
        assert!(close(high.vertical(0.0), 2.545009e-3, 1e-6));
        assert!(close(
            low.vertical(0.7) / high.vertical(0.7),
            4.032e-7 / 1.080e-6,
            1e-12
        ));
        // GENSYS TRC_IPSD, "ORE B176 high level", PSD_VERT in m²/(1/m): 314.16 m → 8.2268e-3,
        // 50 m → 4.0897e-4, 10 m → 1.0863e-5, 5 m → 1.2931e-6.
        for (lambda, table) in [
            (314.16, 8.2268e-3),
            (50.0, 4.0897e-4),
            (10.0, 1.0863e-5),
            (5.0, 1.2931e-6),
        ] {
            let per_cycle = 2.0 * PI * high.vertical(2.0 * PI / lambda);
            assert!(
                close(per_cycle, table, 1e-4),
                "{lambda} m: {per_cycle} vs {table}"
            );
        }
        // Cross level at Ω = 0.3 by hand: (1.08e-6/0.5625)·0.679965·0.09
        //   /((0.0904244)(0.769965)(0.281844)) = 1.174980e-7/0.0196230 = 5.98777e-6 rad²/(rad/m)
        assert!(close(high.cross_level_angle(0.3), 5.98777e-6, 1e-5));
        assert_eq!(high.cross_level_angle(0.0), 0.0);
    }

    #[test]
    fn rail_psds_in_time_keep_the_variance_and_combine_z_and_theta() {
        let s = SpectrumName::OreB176Low.standard().unwrap();
        let (v, half) = (20.0, 0.8);
        let r = s.rails(3.0, v, half);
        let z = s.vertical(3.0 / v) / v;
        let c = half * half * s.cross_level_angle(3.0 / v) / v;
        assert!(close(r.direct, z + c, 1e-15) && close(r.cross, z - c, 1e-15));
        assert!(r.cross.abs() <= r.direct);
        // ∫G dω over ω equals ∫S dΩ: the same midpoint sum with ω = vΩ.
        let n = 200_000;
        let (top, h) = (40.0, 40.0 / n as f64);
        let spatial: f64 = (0..n).map(|k| s.vertical((k as f64 + 0.5) * h) * h).sum();
        let temporal: f64 = (0..n)
            .map(|k| {
                let w = (k as f64 + 0.5) * h * v;
                s.vertical(w / v) / v * h * v
            })
            .sum();
        assert!(close(temporal, spatial, 1e-12) && top > 0.0);
    }

    #[test]
    fn fra_class_6_rms_over_its_band_is_that_of_good_track() {
        // ∫_{Ω_min}^{Ω_max} S_v dΩ in closed form: k·A·[1/Ω − (1/Ω_c)·atan(Ω/Ω_c)] between the ends.
        let (lo, hi) = (2.0 * PI / 304.8, 2.0 * PI / 1.524);
        let prim = |o: f64| -(1.0 / o) - (1.0 / FRA_OMEGA_C) * (o / FRA_OMEGA_C).atan();
        let var_cm2 = FRA_K * 0.0339 * (prim(hi) - prim(lo));
        let rms_mm = 10.0 * var_cm2.sqrt();
        assert!((5.0..8.0).contains(&rms_mm), "{rms_mm} mm");
    }

    /// The FRA variances (the vertical profile with its cut-off, the roll angle) once sent the
    /// adaptive quadrature into an endless loop: they end, and agree with a midpoint sum on a
    /// fine geometric grid with the Ω⁻⁴ tail added.
    #[test]
    fn fra_variances_agree_with_a_fine_midpoint_sum() {
        for name in [SpectrumName::Fra1, SpectrumName::Fra4, SpectrumName::Fra6] {
            let fra = name.standard().unwrap();
            let sum = |s: &dyn Fn(f64) -> f64| {
                let (lo, hi, n) = (1e-7_f64, 1e4_f64, 400_000);
                let r = (hi / lo).powf(1.0 / n as f64);
                let body: f64 = (0..n)
                    .map(|k| {
                        let (a, b) = (lo * r.powi(k), lo * r.powi(k + 1));
                        s(0.5 * (a + b)) * (b - a)
                    })
                    .sum();
                body + s(hi) * hi / 3.0
            };
            let (v, c) = (fra.vertical_variance(), fra.cross_level_variance());
            let (want_v, want_c) = (
                sum(&|o| fra.vertical(o)),
                sum(&|o| fra.cross_level_angle(o)),
            );
            assert!(close(v, want_v, 1e-6), "{name:?} vertical: {v} vs {want_v}");
            assert!(close(c, want_c, 1e-6), "{name:?} roll: {c} vs {want_c}");
        }
    }

    #[test]
    fn ore_b176_variance_in_closed_form() {
        // ∫_0^∞ A·Ω_c²/((Ω²+Ω_r²)(Ω²+Ω_c²)) dΩ = A·π·Ω_c/(2·Ω_r·(Ω_r+Ω_c)).
        let high = SpectrumName::OreB176High.standard().unwrap();
        let closed =
            ORE_A_HIGH * PI * ORE_OMEGA_C / (2.0 * ORE_OMEGA_R * (ORE_OMEGA_R + ORE_OMEGA_C));
        assert!(
            close(high.vertical_variance(), closed, 1e-9),
            "{} vs {closed}",
            high.vertical_variance()
        );
        // By hand: 1.080e-6·π·0.8246/(2·0.0206·0.8452) = 2.797802e-6/0.03482224 = 8.03453e-5 m².
        assert!(close(closed, 8.03453e-5, 1e-5));
        assert!(high.cross_level_variance() > 0.0);
    }

    /// The OpenAPI example is the catalogue's own entry, so the document cannot drift from it.
    #[test]
    fn the_openapi_example_is_the_catalogue_entry() {
        use utoipa::PartialSchema;
        let schema = serde_json::to_value(SpectrumInfo::schema()).unwrap();
        let entry = serde_json::to_value(info(SpectrumName::OreB176Low)).unwrap();
        assert_eq!(schema["example"], entry);
    }

    #[test]
    fn the_catalogue_lists_every_name_once_and_parses_it_back() {
        let list = catalogue();
        assert_eq!(list.len(), SpectrumName::ALL.len());
        for (entry, name) in list.iter().zip(SpectrumName::ALL) {
            let parsed: SpectrumName =
                serde_json::from_value(serde_json::json!(entry.name)).unwrap();
            assert_eq!(parsed, name);
        }
        assert!(serde_json::from_value::<SpectrumName>(serde_json::json!("fra-7")).is_err());
    }
}
