//! The 17-degree-of-freedom car (docs/model.md §1–2), assembled from its elements.
//!
//! Every spring-damper element is described once by its kinematic row `r` (the element's
//! extension is `d = r·q`, minus the rail for a wheel), so that K = Σ k·rrᵀ, C = Σ c·rrᵀ and
//! every force output come from the same rows: no matrix entry is typed in by hand.

use nalgebra::{Complex, DMatrix, DVector};

use crate::sim::car::vehicle::{Absorber, Central, Variant, VehicleParams};
use crate::sim::error::SimError;

/// Gravity, m/s² (docs/model.md §1).
pub const G: f64 = 9.81;
pub const N_DOF: usize = 17;
/// Rail inputs: wheel (j, σ) for j = 1..4, σ = left, right, in that interleaved order.
pub const N_RAIL: usize = 8;
const SIDES: [f64; 2] = [1.0, -1.0];

/// Coordinate indices (docs/model.md §1 table, 0-based).
pub mod dof {
    pub const BODY_Z: usize = 0;
    pub const BODY_PITCH: usize = 1;
    pub const BODY_ROLL: usize = 2;
    /// Bounce of bogie `i` (0 front, 1 rear); pitch and roll follow it.
    pub const fn bogie(i: usize) -> usize {
        3 + 3 * i
    }
    /// Bounce of wheelset `j` (0..4, front to rear); roll follows it.
    pub const fn wheelset(j: usize) -> usize {
        9 + 2 * j
    }
}

/// What an output measures, for labelling and for the indicators that read it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    FloorAcceleration,
    CouplerDisplacement,
    CentralForce,
    AxleBoxForce,
    WheelForce,
    Current,
    CentralVelocity,
}

/// One output as a linear functional of displacements, velocities, accelerations, absorber
/// currents and rail inputs. Defined kinematically once; the state-space and the
/// frequency-domain forms are both derived from it.
#[derive(Clone, Debug)]
pub struct OutputDef {
    pub name: String,
    pub kind: OutputKind,
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub acc: DVector<f64>,
    pub current: [f64; 4],
    pub eta: [f64; N_RAIL],
    pub deta: [f64; N_RAIL],
}

impl OutputDef {
    fn new(name: String, kind: OutputKind) -> Self {
        Self {
            name,
            kind,
            q: DVector::zeros(N_DOF),
            v: DVector::zeros(N_DOF),
            acc: DVector::zeros(N_DOF),
            current: [0.0; 4],
            eta: [0.0; N_RAIL],
            deta: [0.0; N_RAIL],
        }
    }
}

/// `ẋ = A·x + B_η·η + B_η̇·η̇`, `y = C·x + D_η·η + D_η̇·η̇`, x = [q, q̇, i] (docs/model.md §2).
#[derive(Clone, Debug)]
pub struct StateSpace {
    pub a: DMatrix<f64>,
    pub b_eta: DMatrix<f64>,
    pub b_deta: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d_eta: DMatrix<f64>,
    pub d_deta: DMatrix<f64>,
    /// Number of current states (4 with an inductive absorber, else 0).
    pub n_current: usize,
}

impl StateSpace {
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
}

/// The assembled car of one variant.
#[derive(Clone, Debug)]
pub struct Model {
    pub variant: Variant,
    pub params: VehicleParams,
    pub central: Central,
    /// Diagonal of the mass matrix.
    pub mass: DVector<f64>,
    pub stiffness: DMatrix<f64>,
    /// Mechanical dampers only (c1, c2, c3); the absorbers enter through their currents.
    pub damping: DMatrix<f64>,
    /// Kinematic rows: central sets 1L, 1R, 2L, 2R; axle-box sets and wheels 1L, 1R, …, 4R.
    pub central_rows: Vec<DVector<f64>>,
    pub axle_rows: Vec<DVector<f64>>,
    pub wheel_rows: Vec<DVector<f64>>,
    /// Wheelset positions x (m), front to rear.
    pub wheelset_x: [f64; 4],
    pub outputs: Vec<OutputDef>,
    pub ss: StateSpace,
}

/// Static loads (N) per central set, axle-box set and wheel (docs/model.md §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticLoads {
    pub central: f64,
    pub axle_box: f64,
    pub wheel: f64,
}

impl Model {
    pub fn new(params: &VehicleParams, variant: Variant) -> Result<Model, SimError> {
        params.validate()?;
        let central = params.central(variant);
        let rows = ElementRows::new(params);
        let mass = mass_diagonal(params);
        let (stiffness, damping) = assemble_kc(&rows, params, &central);
        let outputs = output_defs(&rows, params, &central);
        let ss = state_space(
            &mass, &stiffness, &damping, &rows, params, &central, &outputs,
        )?;
        let g = &params.geometry;
        Ok(Model {
            variant,
            params: params.clone(),
            central,
            mass,
            stiffness,
            damping,
            central_rows: rows.central,
            axle_rows: rows.axle,
            wheel_rows: rows.wheel,
            wheelset_x: [g.l + g.a, g.l - g.a, -g.l + g.a, -g.l - g.a],
            outputs,
            ss,
        })
    }

    pub fn static_loads(&self) -> StaticLoads {
        let p = &self.params;
        let (mb, mt, mw) = (p.body.mass, p.bogie.mass, p.wheelset.mass);
        StaticLoads {
            central: mb * G / 4.0,
            axle_box: (mb + 2.0 * mt) * G / 8.0,
            wheel: (mb + 2.0 * mt + 4.0 * mw) * G / 8.0,
        }
    }

    /// Delay τ_j = (x_w1 − x_wj)/v of each wheelset after the leading one (docs/model.md §1).
    pub fn wheel_delays(&self, v: f64) -> [f64; 4] {
        self.wheelset_x.map(|x| (self.wheelset_x[0] - x) / v)
    }

    /// Indices of the outputs of one kind, in element order.
    pub fn outputs_of(&self, kind: OutputKind) -> Vec<usize> {
        self.output_indices(kind).collect()
    }

    /// [`Model::outputs_of`] without a vector: what the loops over realizations use.
    pub fn output_indices(&self, kind: OutputKind) -> impl Iterator<Item = usize> + '_ {
        (0..self.outputs.len()).filter(move |&k| self.outputs[k].kind == kind)
    }

    /// The `n`-th output of a kind, in element order.
    pub fn output_of(&self, kind: OutputKind, n: usize) -> Option<usize> {
        self.output_indices(kind).nth(n)
    }

    /// Static equilibrium on rails standing at `eta` (docs/model.md §2: the run starts there).
    pub fn static_state(&self, eta: &[f64; N_RAIL]) -> Result<DVector<f64>, SimError> {
        let mut x = DVector::zeros(self.ss.n_states());
        StaticSolver::new(self).solve(eta, x.as_mut_slice())?;
        Ok(x)
    }

    /// Complex amplitudes of every output for harmonic rail inputs `u·e^{iωt}` (8 rails),
    /// solved in the second-order form `(K − ω²M + iωC + absorbers)·Q = F`: independent of
    /// the state-space matrices, which is what makes it a check on them (docs/model.md §8.2).
    pub fn frequency_response(
        &self,
        omega: f64,
        u: &[Complex<f64>; N_RAIL],
    ) -> Result<Vec<Complex<f64>>, SimError> {
        let jw = Complex::new(0.0, omega);
        let dyn_stiffness = self.dynamic_stiffness(omega);
        let ts = &self.params.track_support;
        let mut f = DVector::<Complex<f64>>::zeros(N_DOF);
        for (w, row) in self.wheel_rows.iter().enumerate() {
            let fw = (Complex::from(ts.k3) + jw * ts.c3) * u[w];
            for (fi, ri) in f.iter_mut().zip(row.iter()) {
                *fi += fw * *ri;
            }
        }
        let q = dyn_stiffness
            .lu()
            .solve(&f)
            .ok_or_else(|| SimError::Singular {
                what: format!("the dynamic stiffness at {omega} rad/s"),
            })?;
        let currents = self.currents_for(omega, &q);
        Ok(self
            .outputs
            .iter()
            .map(|o| output_amplitude(o, omega, &q, &currents, u))
            .collect())
    }

    /// K − ω²M + iω(C + absorber admittance) for the 17 coordinates.
    fn dynamic_stiffness(&self, omega: f64) -> DMatrix<Complex<f64>> {
        let jw = Complex::new(0.0, omega);
        let mut d = DMatrix::<Complex<f64>>::from_fn(N_DOF, N_DOF, |i, j| {
            Complex::from(self.stiffness[(i, j)]) + jw * self.damping[(i, j)]
        });
        for i in 0..N_DOF {
            d[(i, i)] -= Complex::from(omega * omega * self.mass[i]);
        }
        if let Some(ab) = self.central.absorber {
            // F = k_e·i with (R + iωL)·i = k_e·iω·d: a frequency-dependent damper.
            let c = Complex::from(ab.k_e * ab.k_e) * jw
                / (Complex::new(ab.resistance(), omega * ab.l_a));
            for r in &self.central_rows {
                let rr = r * r.transpose();
                d.zip_apply(&rr, |dij, rij| *dij += c * rij);
            }
        }
        d
    }

    fn currents_for(&self, omega: f64, q: &DVector<Complex<f64>>) -> [Complex<f64>; 4] {
        let mut out = [Complex::from(0.0); 4];
        if let Some(ab) = self.central.absorber {
            let jw = Complex::new(0.0, omega);
            for (k, r) in self.central_rows.iter().enumerate() {
                let d: Complex<f64> = r.iter().zip(q.iter()).map(|(ri, qi)| *qi * *ri).sum();
                out[k] =
                    Complex::from(ab.k_e) * jw * d / Complex::new(ab.resistance(), omega * ab.l_a);
            }
        }
        out
    }
}

/// The static equilibrium of [`Model::static_state`] with the stiffness factorized once: every
/// realization of a piece starts from the equilibrium on its own rails at t = 0.
#[derive(Clone, Debug)]
pub struct StaticSolver {
    k3: f64,
    wheel_rows: Vec<DVector<f64>>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl StaticSolver {
    pub fn new(model: &Model) -> StaticSolver {
        StaticSolver {
            k3: model.params.track_support.k3,
            wheel_rows: model.wheel_rows.clone(),
            lu: model.stiffness.clone().lu(),
        }
    }

    /// The state of static equilibrium on rails at `eta` into `x` (a whole state: the
    /// displacements, then zero velocities and currents). The load vector is formed and
    /// solved in place, in `x`'s first N_DOF entries.
    pub fn solve(&self, eta: &[f64; N_RAIL], x: &mut [f64]) -> Result<(), SimError> {
        x.fill(0.0);
        let mut q = nalgebra::DVectorViewMut::from_slice(&mut x[..N_DOF], N_DOF);
        for (w, row) in self.wheel_rows.iter().enumerate() {
            q.axpy(self.k3 * eta[w], row, 1.0);
        }
        if !self.lu.solve_mut(&mut q) {
            return Err(SimError::Singular {
                what: "the stiffness matrix".into(),
            });
        }
        Ok(())
    }
}

fn output_amplitude(
    o: &OutputDef,
    omega: f64,
    q: &DVector<Complex<f64>>,
    currents: &[Complex<f64>; 4],
    u: &[Complex<f64>; N_RAIL],
) -> Complex<f64> {
    let jw = Complex::new(0.0, omega);
    let mut y = Complex::from(0.0);
    for i in 0..N_DOF {
        y += q[i] * (Complex::from(o.q[i]) + jw * o.v[i] - Complex::from(omega * omega * o.acc[i]));
    }
    for (i, c) in currents.iter().zip(o.current) {
        y += *i * c;
    }
    for (w, uw) in u.iter().enumerate() {
        y += *uw * (Complex::from(o.eta[w]) + jw * o.deta[w]);
    }
    y
}

/// The kinematic rows of all elements (docs/model.md §1).
struct ElementRows {
    central: Vec<DVector<f64>>,
    axle: Vec<DVector<f64>>,
    wheel: Vec<DVector<f64>>,
}

impl ElementRows {
    fn new(p: &VehicleParams) -> Self {
        let g = &p.geometry;
        let mut central = Vec::new();
        for (i, x_i) in [g.l, -g.l].into_iter().enumerate() {
            for sigma in SIDES {
                let mut r = DVector::zeros(N_DOF);
                r[dof::BODY_Z] = 1.0;
                r[dof::BODY_PITCH] = x_i;
                r[dof::BODY_ROLL] = sigma * g.b2;
                r[dof::bogie(i)] = -1.0;
                r[dof::bogie(i) + 2] = -sigma * g.b2;
                central.push(r);
            }
        }
        let mut axle = Vec::new();
        let mut wheel = Vec::new();
        for j in 0..4 {
            let (i, xi) = (j / 2, if j % 2 == 0 { g.a } else { -g.a });
            for sigma in SIDES {
                let mut r = DVector::zeros(N_DOF);
                r[dof::bogie(i)] = 1.0;
                r[dof::bogie(i) + 1] = xi;
                r[dof::bogie(i) + 2] = sigma * g.b1;
                r[dof::wheelset(j)] = -1.0;
                r[dof::wheelset(j) + 1] = -sigma * g.b1;
                axle.push(r);
                let mut w = DVector::zeros(N_DOF);
                w[dof::wheelset(j)] = 1.0;
                w[dof::wheelset(j) + 1] = sigma * g.s;
                wheel.push(w);
            }
        }
        Self {
            central,
            axle,
            wheel,
        }
    }
}

fn mass_diagonal(p: &VehicleParams) -> DVector<f64> {
    let mut m = DVector::zeros(N_DOF);
    m[dof::BODY_Z] = p.body.mass;
    m[dof::BODY_PITCH] = p.body.pitch_inertia;
    m[dof::BODY_ROLL] = p.body.roll_inertia;
    for i in 0..2 {
        m[dof::bogie(i)] = p.bogie.mass;
        m[dof::bogie(i) + 1] = p.bogie.pitch_inertia;
        m[dof::bogie(i) + 2] = p.bogie.roll_inertia;
    }
    for j in 0..4 {
        m[dof::wheelset(j)] = p.wheelset.mass;
        m[dof::wheelset(j) + 1] = p.wheelset.roll_inertia;
    }
    m
}

fn add_element(matrix: &mut DMatrix<f64>, row: &DVector<f64>, coefficient: f64) {
    matrix.ger(coefficient, row, row, 1.0);
}

fn assemble_kc(
    rows: &ElementRows,
    p: &VehicleParams,
    central: &Central,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut k = DMatrix::zeros(N_DOF, N_DOF);
    let mut c = DMatrix::zeros(N_DOF, N_DOF);
    let groups = [
        (&rows.central, central.k2, central.c2),
        (&rows.axle, p.primary.k1, p.primary.c1),
        (&rows.wheel, p.track_support.k3, p.track_support.c3),
    ];
    for (group, kk, cc) in groups {
        for r in group {
            add_element(&mut k, r, kk);
            add_element(&mut c, r, cc);
        }
    }
    (k, c)
}

const SIDE_NAMES: [&str; 2] = ["L", "R"];

/// The outputs the indicators need (docs/model.md §5), in a fixed order.
fn output_defs(rows: &ElementRows, p: &VehicleParams, central: &Central) -> Vec<OutputDef> {
    let g = &p.geometry;
    let mut out = Vec::new();
    for (n, x) in [g.l, -g.l].into_iter().enumerate() {
        let mut o = OutputDef::new(
            format!("floor_acc_{}", n + 1),
            OutputKind::FloorAcceleration,
        );
        o.acc[dof::BODY_Z] = 1.0;
        o.acc[dof::BODY_PITCH] = x;
        out.push(o);
    }
    for (name, x) in [("front", g.l_c), ("rear", -g.l_c)] {
        let mut o = OutputDef::new(format!("coupler_{name}"), OutputKind::CouplerDisplacement);
        o.q[dof::BODY_Z] = 1.0;
        o.q[dof::BODY_PITCH] = x;
        out.push(o);
    }
    let label = |k: usize| format!("{}{}", k / 2 + 1, SIDE_NAMES[k % 2]);
    for (k, r) in rows.central.iter().enumerate() {
        let mut o = OutputDef::new(
            format!("central_force_{}", label(k)),
            OutputKind::CentralForce,
        );
        o.q = r * central.k2;
        o.v = r * central.c2;
        if let Some(ab) = central.absorber {
            o.current[k] = ab.k_e;
        }
        out.push(o);
    }
    for (k, r) in rows.axle.iter().enumerate() {
        let mut o = OutputDef::new(format!("axle_force_{}", label(k)), OutputKind::AxleBoxForce);
        o.q = r * p.primary.k1;
        o.v = r * p.primary.c1;
        out.push(o);
    }
    for (k, r) in rows.wheel.iter().enumerate() {
        // Dynamic force in the support under the wheel: k3·d3 + c3·ḋ3, d3 = r·q − η.
        let ts = &p.track_support;
        let mut o = OutputDef::new(format!("wheel_force_{}", label(k)), OutputKind::WheelForce);
        o.q = r * ts.k3;
        o.v = r * ts.c3;
        o.eta[k] = -ts.k3;
        o.deta[k] = -ts.c3;
        out.push(o);
    }
    for (k, r) in rows.central.iter().enumerate() {
        let mut o = OutputDef::new(format!("current_{}", label(k)), OutputKind::Current);
        if central.absorber.is_some() {
            o.current[k] = 1.0;
        }
        out.push(o);
        let mut w = OutputDef::new(
            format!("central_velocity_{}", label(k)),
            OutputKind::CentralVelocity,
        );
        w.v = r.clone();
        out.push(w);
    }
    out
}

/// Build the state-space form, with currents as states when L_a > 0 and as algebraic
/// functions of the velocity (a damper k_e²/R) when L_a = 0.
fn state_space(
    mass: &DVector<f64>,
    k: &DMatrix<f64>,
    c: &DMatrix<f64>,
    rows: &ElementRows,
    p: &VehicleParams,
    central: &Central,
    outputs: &[OutputDef],
) -> Result<StateSpace, SimError> {
    let n = N_DOF;
    let dynamic = central.absorber.filter(|ab| ab.l_a > 0.0);
    let n_cur = if dynamic.is_some() { 4 } else { 0 };
    let ns = 2 * n + n_cur;
    let mut c_tot = c.clone();
    if let Some(ab) = central.absorber.filter(|ab| ab.l_a == 0.0) {
        for r in &rows.central {
            add_element(&mut c_tot, r, ab.damping());
        }
    }
    let minv = mass.map(|m| 1.0 / m);
    let mut a = DMatrix::zeros(ns, ns);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -minv[i] * k[(i, j)];
            a[(n + i, n + j)] = -minv[i] * c_tot[(i, j)];
        }
    }
    if let Some(ab) = dynamic {
        fill_current_states(&mut a, &minv, rows, &ab);
    }
    let mut b_eta = DMatrix::zeros(ns, N_RAIL);
    let mut b_deta = DMatrix::zeros(ns, N_RAIL);
    let ts = &p.track_support;
    for (w, r) in rows.wheel.iter().enumerate() {
        for i in 0..n {
            b_eta[(n + i, w)] = minv[i] * ts.k3 * r[i];
            b_deta[(n + i, w)] = minv[i] * ts.c3 * r[i];
        }
    }
    let mut ss = StateSpace {
        a,
        b_eta,
        b_deta,
        c: DMatrix::zeros(outputs.len(), ns),
        d_eta: DMatrix::zeros(outputs.len(), N_RAIL),
        d_deta: DMatrix::zeros(outputs.len(), N_RAIL),
        n_current: n_cur,
    };
    let algebraic_gain = central
        .absorber
        .filter(|ab| ab.l_a == 0.0)
        .map(|ab| ab.k_e / ab.resistance());
    for (y, o) in outputs.iter().enumerate() {
        output_row(&mut ss, y, o, rows, algebraic_gain);
    }
    if ss.a.iter().any(|x| !x.is_finite()) {
        return Err(SimError::NonFinite {
            what: "the system matrix".into(),
        });
    }
    Ok(ss)
}

fn fill_current_states(
    a: &mut DMatrix<f64>,
    minv: &DVector<f64>,
    rows: &ElementRows,
    ab: &Absorber,
) {
    let n = N_DOF;
    for (k, r) in rows.central.iter().enumerate() {
        let ik = 2 * n + k;
        // Force k_e·i acts like the spring: −rᵀ·k_e·i on the coordinates.
        for i in 0..n {
            a[(n + i, ik)] = -minv[i] * ab.k_e * r[i];
            // L·di/dt = k_e·ḋ − R·i
            a[(ik, n + i)] = ab.k_e / ab.l_a * r[i];
        }
        a[(ik, ik)] = -ab.resistance() / ab.l_a;
    }
}

/// Row `y` of C, D_η, D_η̇: accelerations are replaced by the equation of motion.
fn output_row(
    ss: &mut StateSpace,
    y: usize,
    o: &OutputDef,
    rows: &ElementRows,
    algebraic_gain: Option<f64>,
) {
    let n = N_DOF;
    let ns = ss.n_states();
    let mut row = DVector::<f64>::zeros(ns);
    row.rows_mut(0, n).axpy(1.0, &o.q, 1.0);
    row.rows_mut(n, n).axpy(1.0, &o.v, 1.0);
    for (k, ck) in o.current.iter().enumerate() {
        if *ck == 0.0 {
            continue;
        }
        match algebraic_gain {
            Some(gain) => row.rows_mut(n, n).axpy(ck * gain, &rows.central[k], 1.0),
            None if ss.n_current > 0 => row[2 * n + k] += ck,
            None => {}
        }
    }
    // acc·q̈ = acc·(rows n..2n of A)·x + acc·(rows n..2n of B)·u
    for i in 0..n {
        if o.acc[i] != 0.0 {
            for s in 0..ns {
                row[s] += o.acc[i] * ss.a[(n + i, s)];
            }
            for w in 0..N_RAIL {
                ss.d_eta[(y, w)] += o.acc[i] * ss.b_eta[(n + i, w)];
                ss.d_deta[(y, w)] += o.acc[i] * ss.b_deta[(n + i, w)];
            }
        }
    }
    for w in 0..N_RAIL {
        ss.d_eta[(y, w)] += o.eta[w];
        ss.d_deta[(y, w)] += o.deta[w];
    }
    ss.c.row_mut(y).copy_from(&row.transpose());
}

/// Largest real part of the eigenvalues of A; > 0 means a growing mode.
pub fn max_real_eigenvalue(a: &DMatrix<f64>) -> Result<f64, SimError> {
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), 1e-14, 10_000).ok_or_else(|| {
        SimError::NonFinite {
            what: "the eigenvalues of the system matrix (Schur iteration did not converge)".into(),
        }
    })?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset() -> VehicleParams {
        VehicleParams::preset("metro-81-717").unwrap()
    }

    #[test]
    fn stiffness_is_symmetric_and_carries_the_static_load() {
        let m = Model::new(&preset(), Variant::Spring).unwrap();
        assert!((&m.stiffness - m.stiffness.transpose()).abs().max() < 1e-6);
        // Raising both rails under every wheel by 1 mm lifts the whole car rigidly by 1 mm.
        let x = m.static_state(&[1e-3; N_RAIL]).unwrap();
        for i in [dof::BODY_Z, dof::bogie(0), dof::bogie(1), dof::wheelset(3)] {
            assert!((x[i] - 1e-3).abs() < 1e-12, "coordinate {i}: {}", x[i]);
        }
        assert!(x[dof::BODY_PITCH].abs() < 1e-12);
    }

    #[test]
    fn state_space_sizes_follow_the_absorber_inductance() {
        let p = preset();
        assert_eq!(Model::new(&p, Variant::Spring).unwrap().ss.n_states(), 34);
        assert_eq!(
            Model::new(&p, Variant::Electromechanical)
                .unwrap()
                .ss
                .n_states(),
            38
        );
        let mut p0 = p.clone();
        p0.variants.electromechanical.l_a = 0.0;
        assert_eq!(
            Model::new(&p0, Variant::Electromechanical)
                .unwrap()
                .ss
                .n_states(),
            34
        );
    }

    #[test]
    fn both_variants_are_stable() {
        for v in Variant::ALL {
            let m = Model::new(&preset(), v).unwrap();
            let re = max_real_eigenvalue(&m.ss.a).unwrap();
            assert!(re < -0.1, "{v:?}: {re}");
        }
    }

    #[test]
    fn state_space_outputs_match_the_second_order_response() {
        // Harmonic input on one rail: C(iω − A)⁻¹B + D against the independent 17-DOF solve.
        for v in Variant::ALL {
            let m = Model::new(&preset(), v).unwrap();
            let omega = 2.0 * std::f64::consts::PI * 3.0;
            let mut u = [Complex::from(0.0); N_RAIL];
            u[2] = Complex::from(1e-3);
            let direct = m.frequency_response(omega, &u).unwrap();
            let ns = m.ss.n_states();
            let jw = Complex::new(0.0, omega);
            let a = m.ss.a.map(Complex::from);
            let lhs = DMatrix::<Complex<f64>>::identity(ns, ns) * jw - a;
            let b = (m.ss.b_eta.map(Complex::from) + m.ss.b_deta.map(Complex::from) * jw)
                * DVector::from_row_slice(&u);
            let x = lhs.lu().solve(&b).unwrap();
            let y = m.ss.c.map(Complex::from) * x
                + (m.ss.d_eta.map(Complex::from) + m.ss.d_deta.map(Complex::from) * jw)
                    * DVector::from_row_slice(&u);
            for (k, o) in m.outputs.iter().enumerate() {
                let err = (y[k] - direct[k]).norm();
                assert!(
                    err <= 1e-8 * direct[k].norm() + 1e-15,
                    "{v:?} {}: {} vs {}",
                    o.name,
                    y[k],
                    direct[k]
                );
            }
        }
    }
}
