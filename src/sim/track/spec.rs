//! The track input of a study as the document gives it (docs/model.md §3; docs/study.md):
//! a random irregularity, a harmonic, a bump or a measured profile. A plain serde type and
//! its OpenAPI schema; what its values may be is checked by the study's parse.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::sim::track::catalogue::SpectrumName;
use crate::sim::track::{PsdComponent, TrackPsd};

/// Track input (docs/model.md §3), tagged by `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrackSpec {
    /// Random irregularity of eq. 5 by sliding summation (eq. 6–7).
    Random {
        /// S², mm² (default 13.01).
        #[serde(default = "default_variance")]
        variance_mm2: f64,
        /// Components of eq. 5 (default Table 2).
        #[serde(default = "default_components")]
        components: Vec<PsdComponent>,
        /// Number of weights 2M (default 9600, the paper's).
        #[serde(default = "default_weights")]
        weights: usize,
        /// Coherence γ of the right rail with the left (default 0: independent).
        #[serde(default)]
        coherence: f64,
        /// Mean irregularity η̄, mm (default 0).
        #[serde(default)]
        mean_mm: f64,
        /// PSD the spectral method uses: `ideal` (eq. 5, default) or `truncated` (the
        /// sliding-summation filter's, which the time method sees).
        #[serde(default)]
        spectral_psd: SpectralPsd,
        /// `paper-table-2` (eq. 5 with `variance_mm2` and `components`, the default) or a
        /// standard spectrum of `GET /v1/track-spectra` (`fra-1` … `fra-6`, `ore-b176-low`,
        /// `ore-b176-high`), which states its own level and its cross level: then
        /// `variance_mm2`, `components` and `coherence` do not apply.
        #[serde(default)]
        #[schema(example = "fra-4")]
        spectrum: SpectrumName,
    },
    /// A harmonic irregularity on both rails (in phase unless a phase is given).
    Harmonic {
        amplitude_m: f64,
        wavelength_m: f64,
        #[serde(default)]
        right_phase_rad: f64,
    },
    /// An isolated 1 − cos bump on both rails.
    Bump {
        height_m: f64,
        length_m: f64,
        /// Where the bump starts, m along the track (default: under the leading wheelset at
        /// the start of the record).
        #[serde(default)]
        start_m: Option<f64>,
    },
    /// A measured profile: samples at `spacing_m`, linearly interpolated.
    Measured {
        spacing_m: f64,
        left_m: Vec<f64>,
        right_m: Vec<f64>,
        /// Position of the leading wheelset at the start of the warm-up, m from the first
        /// sample (default 2(l + a): the last wheelset on the first sample).
        #[serde(default)]
        start_m: Option<f64>,
    },
}

impl Default for TrackSpec {
    fn default() -> Self {
        TrackSpec::Random {
            variance_mm2: default_variance(),
            components: default_components(),
            weights: default_weights(),
            coherence: 0.0,
            mean_mm: 0.0,
            spectral_psd: SpectralPsd::Ideal,
            spectrum: SpectrumName::PaperTable2,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpectralPsd {
    #[default]
    Ideal,
    Truncated,
}

/// S² of eq. 5, mm² (the paper's 13.01).
pub fn default_variance() -> f64 {
    13.01
}

/// The components of eq. 5: Table 2.
pub fn default_components() -> Vec<PsdComponent> {
    TrackPsd::paper().components
}

fn default_weights() -> usize {
    9600
}
