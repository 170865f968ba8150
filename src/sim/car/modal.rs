//! Modal analysis of the 17-DOF car (docs/model.md §6, the paper's Table 3 and eq. 14).
//!
//! Undamped natural frequencies of the coupled model, labelled by the kind of motion that
//! carries most of the modal kinetic energy; the mean per kind is what Table 3 is compared
//! with. Beside them: the partial frequencies sqrt(K_ii/M_ii)/2π (what the paper calls Table 3,
//! but which cannot match both variants with one car), the damped modes of the state matrix,
//! and the resonant speeds of the body modes against the peaks of the track spectrum.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::sim::car::model::{Model, N_DOF, dof};
use crate::sim::car::variant::ControlName;
use crate::sim::car::vehicle::Variant;
use crate::sim::error::{InputError, SimError};

/// Kind of motion a mode is labelled with. The eight mechanical labels are those of
/// Table 3 (and of `fit.table3_paper_hz` in the preset); "absorber circuit" marks the
/// current modes of the electromechanical variant.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, ToSchema,
)]
pub enum ModeKind {
    #[serde(rename = "body bounce")]
    BodyBounce,
    #[serde(rename = "body pitch")]
    BodyPitch,
    #[serde(rename = "body roll")]
    BodyRoll,
    #[serde(rename = "bogie bounce")]
    BogieBounce,
    #[serde(rename = "bogie pitch")]
    BogiePitch,
    #[serde(rename = "bogie roll")]
    BogieRoll,
    #[serde(rename = "wheelset bounce")]
    WheelsetBounce,
    #[serde(rename = "wheelset roll")]
    WheelsetRoll,
    #[serde(rename = "absorber circuit")]
    AbsorberCircuit,
}

impl ModeKind {
    /// The kinds of mechanical motion, in the order of Table 3.
    pub const MECHANICAL: [ModeKind; 8] = [
        ModeKind::BodyBounce,
        ModeKind::BodyPitch,
        ModeKind::BodyRoll,
        ModeKind::BogieBounce,
        ModeKind::BogiePitch,
        ModeKind::BogieRoll,
        ModeKind::WheelsetBounce,
        ModeKind::WheelsetRoll,
    ];
    /// The body motions whose resonant speeds eq. 14 asks for.
    pub const BODY: [ModeKind; 3] = [
        ModeKind::BodyBounce,
        ModeKind::BodyPitch,
        ModeKind::BodyRoll,
    ];

    /// The label as Table 3 and the preset's `fit` section spell it.
    pub fn label(self) -> &'static str {
        match self {
            ModeKind::BodyBounce => "body bounce",
            ModeKind::BodyPitch => "body pitch",
            ModeKind::BodyRoll => "body roll",
            ModeKind::BogieBounce => "bogie bounce",
            ModeKind::BogiePitch => "bogie pitch",
            ModeKind::BogieRoll => "bogie roll",
            ModeKind::WheelsetBounce => "wheelset bounce",
            ModeKind::WheelsetRoll => "wheelset roll",
            ModeKind::AbsorberCircuit => "absorber circuit",
        }
    }

    /// The kind of motion of coordinate `i` (docs/model.md §1 table).
    pub fn of_dof(i: usize) -> ModeKind {
        match i {
            dof::BODY_Z => ModeKind::BodyBounce,
            dof::BODY_PITCH => ModeKind::BodyPitch,
            dof::BODY_ROLL => ModeKind::BodyRoll,
            3..=8 => [
                ModeKind::BogieBounce,
                ModeKind::BogiePitch,
                ModeKind::BogieRoll,
            ][(i - 3) % 3],
            _ if (i - 9).is_multiple_of(2) => ModeKind::WheelsetBounce,
            _ => ModeKind::WheelsetRoll,
        }
    }
}

/// Names of the 17 coordinates (docs/model.md §1): φ is pitch, θ roll.
pub fn coordinate_name(i: usize) -> String {
    match i {
        0 => "z_b".into(),
        1 => "phi_b".into(),
        2 => "theta_b".into(),
        3..=8 => format!(
            "{}_t{}",
            ["z", "phi", "theta"][(i - 3) % 3],
            (i - 3) / 3 + 1
        ),
        _ => format!("{}_w{}", ["z", "theta"][(i - 9) % 2], (i - 9) / 2 + 1),
    }
}

/// One undamped natural mode of the coupled model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct NaturalMode {
    pub frequency_hz: f64,
    pub kind: ModeKind,
    /// Share of the modal kinetic energy in the coordinates of `kind` (0..1).
    pub share: f64,
}

/// Mean natural frequency of the modes of one kind: the number Table 3 is compared with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct KindFrequency {
    pub kind: ModeKind,
    pub mean_hz: f64,
    /// How many modes have this kind (1 per body motion, 2 per bogie motion, 4 per wheelset
    /// motion for a car like the preset).
    pub modes: usize,
}

/// Partial frequency sqrt(K_ii/M_ii)/2π of one coordinate, all others held.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PartialFrequency {
    pub coordinate: String,
    pub frequency_hz: f64,
}

/// One mode of the damped system: an eigenvalue λ of the state matrix A (one of each
/// conjugate pair).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DampedMode {
    /// Damped frequency |Im λ|/2π (0 for an overdamped or absorber-circuit mode).
    pub frequency_hz: f64,
    /// |λ|/2π, the undamped frequency of a single-degree-of-freedom mode with this λ.
    pub natural_hz: f64,
    /// −Re λ/|λ|.
    pub damping_ratio: f64,
    pub eigenvalue_re: f64,
    pub eigenvalue_im: f64,
    pub kind: ModeKind,
    /// Kinetic-energy share of `kind` in the displacement part of the eigenvector; for an
    /// absorber-circuit mode, the share of the inductances' magnetic energy in the mode's
    /// total energy.
    pub share: f64,
}

/// Resonant speed of a body mode against one peak of the track spectrum (eq. 14).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ResonantSpeed {
    pub kind: ModeKind,
    pub frequency_hz: f64,
    /// Spatial frequency ω_j of the spectral peak, rad/m.
    pub peak_rad_m: f64,
    /// V = 2π·f/ω_j, in km/h: the speed at which the peak's wavelength 2π/ω_j is passed
    /// f times a second.
    pub speed_kmh: f64,
    /// Eq. 14 as the paper prints it, V = 3.6·f/ω_j km/h. It lacks the 2π and is not
    /// dimensionally consistent (Hz over rad/m is not a speed); kept only to show that
    /// the paper's ranges (115–207 and 110–196 km/h) follow from neither form.
    pub speed_as_printed_kmh: f64,
}

/// The modal analysis of one variant (docs/model.md §6), or of one of the two passive cars
/// that bound a controlled variant (docs/control.md §3): then `variant` is
/// `electromechanical`, and `control_law`, `bound` and `r_n_ohm` say which.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ModalTable {
    /// The built-in variant of the car analysed (never a controlled one: a control law's
    /// resistance moves in time, so its car has no modes of its own).
    pub variant: Variant,
    /// The load resistance R_n of the car analysed, Ω (the cars with absorbers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_n_ohm: Option<f64>,
    /// A bounding car: the control law it bounds (its entry's `name` in `control_laws`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<ControlName>)]
    pub control_law: Option<ControlName>,
    /// A bounding car: the bound of the law's R_n range it holds R_n at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound: Option<RnBound>,
    /// The 17 undamped natural modes, ascending in frequency.
    pub natural: Vec<NaturalMode>,
    /// Mean frequency per mechanical kind, in the order of Table 3 (kinds without a mode
    /// are left out).
    pub by_kind: Vec<KindFrequency>,
    /// Partial frequencies of the 17 coordinates, in coordinate order.
    pub partial: Vec<PartialFrequency>,
    /// Damped modes, ascending in |λ|; the absorber-circuit modes are the real eigenvalues
    /// near −(R_a + R_n)/L_a.
    pub damped: Vec<DampedMode>,
    /// Every body mode against every spectral peak with ω_j > 0.
    pub resonant_speeds: Vec<ResonantSpeed>,
}

/// A bound of a control law's resistance range: R_n = `r_min_ohm` (the most damping the law
/// can give) or `r_max_ohm` (the least).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum RnBound {
    RMin,
    RMax,
}

impl RnBound {
    pub const BOTH: [RnBound; 2] = [RnBound::RMin, RnBound::RMax];

    /// The wire name, `r_min` or `r_max`.
    pub fn name(&self) -> &'static str {
        match self {
            RnBound::RMin => "r_min",
            RnBound::RMax => "r_max",
        }
    }
}

impl ModalTable {
    /// A bounding car's label, `sky at R_n = r_min = 1 Ω`; `None` for a variant's own table.
    pub fn bound_label(&self) -> Option<String> {
        let (name, bound, r_n) = (self.control_law?, self.bound?, self.r_n_ohm?);
        Some(format!(
            "{} at R_n = {} = {r_n} Ω",
            name.as_str(),
            bound.name()
        ))
    }

    /// Mean natural frequency of `kind`, if some mode has it.
    pub fn mean_hz(&self, kind: ModeKind) -> Option<f64> {
        self.by_kind
            .iter()
            .find(|k| k.kind == kind)
            .map(|k| k.mean_hz)
    }
}

/// Modal analysis of `model` (docs/model.md §6). `peaks_rad_m` are the spatial frequencies ω_j of
/// the track spectrum's components (Table 2); those that are 0 (the first component) have
/// no resonant speed and are skipped.
///
/// Resonant speeds use V = 2π·f/ω_j. Eq. 14 as printed, V = 3.6·f/ω_j km/h, lacks the 2π
/// and is not dimensionally consistent; the paper's ranges, 115–207 km/h (spring) and
/// 110–196 km/h (electromechanical), follow from neither form with its own Table 2 and 3.
pub fn modal_analysis(model: &Model, peaks_rad_m: &[f64]) -> Result<ModalTable, SimError> {
    for (j, w) in peaks_rad_m.iter().enumerate() {
        if !w.is_finite() || *w < 0.0 {
            return Err(InputError::new(
                format!("peaks_rad_m[{j}]"),
                format!("must be a finite number >= 0, got {w}"),
            )
            .into());
        }
    }
    let natural = natural_modes(model)?;
    let by_kind = kind_means(&natural);
    let resonant_speeds = resonant_speeds(&by_kind, peaks_rad_m);
    Ok(ModalTable {
        variant: model.variant.built_in(),
        r_n_ohm: model.central.absorber.map(|a| a.r_n),
        control_law: None,
        bound: None,
        natural,
        by_kind,
        partial: partial_frequencies(model),
        damped: damped_modes(model)?,
        resonant_speeds,
    })
}

/// K·v = ω²·M·v solved as the symmetric problem M^{-1/2}·K·M^{-1/2}·u = ω²·u. With the unit
/// vector u = M^{1/2}·v, u_i² is coordinate i's share of the modal kinetic energy.
fn natural_modes(model: &Model) -> Result<Vec<NaturalMode>, SimError> {
    let s = model.mass.map(|m| 1.0 / m.sqrt());
    let kt = DMatrix::from_fn(N_DOF, N_DOF, |i, j| s[i] * model.stiffness[(i, j)] * s[j]);
    let eig = SymmetricEigen::try_new(kt, 1e-15, 10_000).ok_or_else(|| SimError::NonFinite {
        what: "the undamped eigenproblem (symmetric eigen iteration did not converge)".into(),
    })?;
    let mut modes = Vec::with_capacity(N_DOF);
    for (m, &w2) in eig.eigenvalues.iter().enumerate() {
        if w2.is_nan() || w2 <= 0.0 {
            return Err(SimError::Singular {
                what: format!("the stiffness matrix (natural mode {m} has ω² = {w2:.3e})"),
            });
        }
        let energy: Vec<f64> = eig.eigenvectors.column(m).iter().map(|u| u * u).collect();
        let (kind, share) = dominant_kind(&energy);
        modes.push(NaturalMode {
            frequency_hz: w2.sqrt() / (2.0 * PI),
            kind,
            share,
        });
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

/// The mechanical kind with the largest summed share of `energy` (one entry per coordinate),
/// and that share of the total.
fn dominant_kind(energy: &[f64]) -> (ModeKind, f64) {
    let total: f64 = energy.iter().sum();
    let mut best = (ModeKind::BodyBounce, f64::NEG_INFINITY);
    for kind in ModeKind::MECHANICAL {
        let e: f64 = (0..N_DOF)
            .filter(|&i| ModeKind::of_dof(i) == kind)
            .map(|i| energy[i])
            .sum();
        if e > best.1 {
            best = (kind, e);
        }
    }
    (best.0, best.1 / total)
}

fn kind_means(modes: &[NaturalMode]) -> Vec<KindFrequency> {
    ModeKind::MECHANICAL
        .iter()
        .filter_map(|&kind| {
            let f: Vec<f64> = modes
                .iter()
                .filter(|m| m.kind == kind)
                .map(|m| m.frequency_hz)
                .collect();
            (!f.is_empty()).then(|| KindFrequency {
                kind,
                mean_hz: f.iter().sum::<f64>() / f.len() as f64,
                modes: f.len(),
            })
        })
        .collect()
}

fn partial_frequencies(model: &Model) -> Vec<PartialFrequency> {
    (0..N_DOF)
        .map(|i| PartialFrequency {
            coordinate: coordinate_name(i),
            frequency_hz: (model.stiffness[(i, i)] / model.mass[i]).sqrt() / (2.0 * PI),
        })
        .collect()
}

/// Eigenvalues of the state matrix A (docs/model.md §2), from its real Schur form.
pub fn state_eigenvalues(model: &Model) -> Result<Vec<Complex<f64>>, SimError> {
    let schur =
        nalgebra::linalg::Schur::try_new(model.ss.a.clone(), 1e-14, 10_000).ok_or_else(|| {
            SimError::NonFinite {
                what: "the eigenvalues of the system matrix (Schur iteration did not converge)"
                    .into(),
            }
        })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// One mode per conjugate pair (and every real eigenvalue), labelled from its eigenvector.
fn damped_modes(model: &Model) -> Result<Vec<DampedMode>, SimError> {
    let mut modes = Vec::new();
    for lambda in state_eigenvalues(model)?
        .into_iter()
        .filter(|l| l.im >= 0.0)
    {
        let x = eigenvector(&model.ss.a, lambda)?;
        let (kind, share) = label_state_vector(model, lambda, &x);
        let norm = lambda.norm();
        modes.push(DampedMode {
            frequency_hz: lambda.im.abs() / (2.0 * PI),
            natural_hz: norm / (2.0 * PI),
            damping_ratio: -lambda.re / norm,
            eigenvalue_re: lambda.re,
            eigenvalue_im: lambda.im,
            kind,
            share,
        });
    }
    modes.sort_by(|a, b| a.natural_hz.total_cmp(&b.natural_hz));
    Ok(modes)
}

/// Eigenvector of A for the (accurately known) eigenvalue λ by inverse iteration with a
/// complex LU of A − μI. nalgebra has no general eigenvectors; the shift μ sits a relative
/// 1e-9 off λ so that the factorization is not exactly singular, which makes each step
/// shrink the other eigen-components by |μ − λ|/|μ − λ'|.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> Result<DVector<Complex<f64>>, SimError> {
    let n = a.nrows();
    let mu = lambda + Complex::new(1.0, 1.0) * (1e-9 * lambda.norm().max(1e-6));
    let mut shifted = a.map(Complex::from);
    for i in 0..n {
        shifted[(i, i)] -= mu;
    }
    let lu = shifted.lu();
    // A fixed, non-special start vector keeps the result deterministic.
    let mut x = DVector::from_fn(n, |i, _| {
        Complex::new(1.0 + 0.37 * i as f64, 0.11 * i as f64)
    });
    for _ in 0..3 {
        x = lu.solve(&x).ok_or_else(|| SimError::Singular {
            what: format!("the inverse iteration for the eigenvalue {lambda}"),
        })?;
        let scale = x.norm();
        x /= Complex::from(scale);
    }
    Ok(x)
}

/// Label a state vector x = [q, q̇, i]: "absorber circuit" when the inductances hold more
/// energy than the mechanics (½·L·Σ|i|² against ½·|λ|²·qᴴMq + ½·qᴴKq), otherwise the kind
/// with the largest share of kinetic energy M_ii·|q_i|² (q̇ = λq, so the displacement part
/// alone decides).
fn label_state_vector(
    model: &Model,
    lambda: Complex<f64>,
    x: &DVector<Complex<f64>>,
) -> (ModeKind, f64) {
    let q = x.rows(0, N_DOF);
    let kinetic: Vec<f64> = (0..N_DOF)
        .map(|i| model.mass[i] * q[i].norm_sqr())
        .collect();
    if model.ss.n_current > 0 {
        let l_a = model.central.absorber.map_or(0.0, |ab| ab.l_a);
        let magnetic = l_a * x.rows(2 * N_DOF, model.ss.n_current).norm_squared();
        let potential: f64 = (0..N_DOF)
            .flat_map(|i| (0..N_DOF).map(move |j| (i, j)))
            .map(|(i, j)| (q[i].conj() * q[j]).re * model.stiffness[(i, j)])
            .sum();
        let mechanical = lambda.norm_sqr() * kinetic.iter().sum::<f64>() + potential;
        if magnetic > mechanical {
            return (
                ModeKind::AbsorberCircuit,
                magnetic / (magnetic + mechanical),
            );
        }
    }
    dominant_kind(&kinetic)
}

/// Eq. 14 with the 2π restored, for each body kind and each peak ω_j > 0.
fn resonant_speeds(by_kind: &[KindFrequency], peaks_rad_m: &[f64]) -> Vec<ResonantSpeed> {
    let mut out = Vec::new();
    for k in by_kind.iter().filter(|k| ModeKind::BODY.contains(&k.kind)) {
        for &w in peaks_rad_m.iter().filter(|w| **w > 0.0) {
            out.push(ResonantSpeed {
                kind: k.kind,
                frequency_hz: k.mean_hz,
                peak_rad_m: w,
                speed_kmh: 3.6 * 2.0 * PI * k.mean_hz / w,
                speed_as_printed_kmh: 3.6 * k.mean_hz / w,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::car::vehicle::{PRESET_81_717, VehicleParams};
    use serde_json::Value;

    fn table(variant: Variant) -> ModalTable {
        let p = VehicleParams::preset("metro-81-717").unwrap();
        let m = Model::new(&p, variant).unwrap();
        modal_analysis(&m, &[0.0, 0.20096, 0.25749, 0.314]).unwrap()
    }

    fn fit(section: &str, variant: Variant, kind: ModeKind) -> f64 {
        let doc: Value = serde_json::from_str(PRESET_81_717).unwrap();
        doc["fit"][section][variant.name()][kind.label()]
            .as_f64()
            .unwrap()
    }

    /// Compare our per-kind mean with the preset's `fit.<section>` for every kind and variant.
    fn compare_with_fit(section: &str, agree: impl Fn(f64, f64) -> bool) {
        for v in Variant::ALL {
            let t = table(v);
            for kind in ModeKind::MECHANICAL {
                let (ours, theirs) = (t.mean_hz(kind).unwrap(), fit(section, v, kind));
                assert!(
                    agree(ours, theirs),
                    "{v:?} {}: {ours} Hz vs {section} {theirs} Hz",
                    kind.label()
                );
            }
        }
    }

    #[test]
    fn table3_within_five_percent_for_both_variants() {
        compare_with_fit("table3_paper_hz", |ours, paper| {
            (ours / paper - 1.0).abs() < 0.05
        });
    }

    #[test]
    fn kind_means_match_the_fitters_printed_table() {
        // fit.model_hz are numbers the fitting program printed to 4 decimals (Hz), shown in
        // docs/reference-vehicle.md: this pins the model to that table (the largest
        // difference is 4.1e-5 Hz). A stored table, not a second computation: that is
        // tests/modal.rs (eigenvalues of the first-order system, roots of the determinant).
        compare_with_fit("model_hz", |ours, theirs| {
            (ours - theirs).abs() <= 0.5e-4 + 1e-12
        });
    }

    #[test]
    fn every_mode_is_labelled_and_the_kinds_count_one_two_four() {
        for v in Variant::ALL {
            let t = table(v);
            assert_eq!(t.natural.len(), N_DOF);
            let counts: Vec<usize> = t.by_kind.iter().map(|k| k.modes).collect();
            assert_eq!(counts, [1, 1, 1, 2, 2, 2, 4, 4], "{v:?}");
            for m in &t.natural {
                assert!(m.share > 0.5, "{v:?}: {m:?} is not dominated by one kind");
            }
            assert_eq!(t.partial.len(), N_DOF);
            assert_eq!(t.partial[10].coordinate, "theta_w1");
        }
    }

    #[test]
    fn damped_modes_pair_with_the_undamped_kinds() {
        for v in Variant::ALL {
            let t = table(v);
            let (mech, circuit): (Vec<&DampedMode>, Vec<&DampedMode>) = t
                .damped
                .iter()
                .partition(|m| m.kind != ModeKind::AbsorberCircuit);
            assert_eq!(mech.len(), N_DOF, "{v:?}: {:?}", t.damped);
            for m in &mech {
                assert!(
                    m.damping_ratio > 0.0 && m.damping_ratio < 1.0,
                    "{v:?}: {m:?}"
                );
                assert!(m.frequency_hz > 0.0);
            }
            for kind in ModeKind::MECHANICAL {
                let n = mech.iter().filter(|m| m.kind == kind).count();
                let expected = t.by_kind.iter().find(|k| k.kind == kind).unwrap().modes;
                assert_eq!(n, expected, "{v:?} {}", kind.label());
            }
            let expected_circuits = if v == Variant::Electromechanical {
                4
            } else {
                0
            };
            assert_eq!(circuit.len(), expected_circuits, "{v:?}");
            for m in circuit {
                // L_a/(R_a + R_n) = 0.5 ms: the circuit pole is near −2000 1/s.
                assert!(m.eigenvalue_im == 0.0 && m.share > 0.9, "{m:?}");
                assert!(
                    (m.natural_hz * 2.0 * PI / 2000.0 - 1.0).abs() < 0.05,
                    "{m:?}"
                );
            }
        }
    }

    #[test]
    fn electromechanical_body_modes_are_lower_than_spring_ones() {
        let (s, e) = (table(Variant::Spring), table(Variant::Electromechanical));
        for kind in ModeKind::BODY {
            assert!(
                e.mean_hz(kind).unwrap() < s.mean_hz(kind).unwrap(),
                "{kind:?}"
            );
        }
    }

    #[test]
    fn resonant_speeds_restore_the_two_pi_of_eq14() {
        let t = table(Variant::Spring);
        assert_eq!(t.resonant_speeds.len(), 3 * 3);
        let r = &t.resonant_speeds[0];
        assert_eq!(r.kind, ModeKind::BodyBounce);
        let v_m_s = r.speed_kmh / 3.6;
        // The peak's wavelength 2π/ω_j passes f times a second.
        assert!((v_m_s / (2.0 * PI / r.peak_rad_m) - r.frequency_hz).abs() < 1e-12);
        assert!((r.speed_kmh / r.speed_as_printed_kmh - 2.0 * PI).abs() < 1e-12);
        assert!(
            modal_analysis(
                &Model::new(
                    &VehicleParams::preset("metro-81-717").unwrap(),
                    Variant::Spring
                )
                .unwrap(),
                &[f64::NAN]
            )
            .is_err()
        );
    }
}
