//! The modal analysis that `metrodyn modes --json` prints, against eigenvalues computed here by
//! two other routes from the vehicle's parameters alone (docs/model.md §1–2 and §6):
//!
//! - **The first-order system.** M, K and C are assembled in this file from the element
//!   kinematics of docs/model.md §1 (point displacements of rigid bodies, not the crate's
//!   matrices), the state is x = [q, q̇, i] with the absorber circuits of §2, and
//!   A = [[0, I], [−M⁻¹K, −M⁻¹C]] (with the currents' rows and columns) is decomposed by
//!   nalgebra's general real Schur form. The damped modes must be its eigenvalues, one of each
//!   conjugate pair. The undamped natural frequencies must be the eigenvalues ±iω of the same
//!   matrix without C and without the absorbers: the analysis finds them with a symmetric
//!   eigen-solver of M^{-1/2}·K·M^{-1/2}, so the two agree only where both the matrices and the
//!   solvers do.
//! - **The determinant's roots.** At each reported damped eigenvalue λ the dynamic matrix of
//!   the second-order form, λ²M + λC + K + λ·k_e²/(λ·L_a + R)·Σ r·rᵀ (the absorbers as the
//!   frequency-dependent dampers they are), must be singular: its smallest singular value
//!   vanishes against its largest. No first-order matrix enters.
//!
//! Three cars: the preset, a car with every geometric and mass parameter moved and dampers in
//! both variants (so that nothing holds for the preset's numbers only), and absorbers without
//! inductance (L_a = 0: no current states, the absorber a damper k_e²/R). The only item of
//! the crate used is the preset's parameter set, for its numbers; the analysis is read from
//! the command line's output, the same overrides applied on both sides.

use std::f64::consts::PI;
use std::io::Write;
use std::process::{Command, Stdio};

use metrodyn::sim::car::vehicle::VehicleParams;
use nalgebra::{Complex, DMatrix, DVector, Schur};
use serde_json::{Value, json};

const N: usize = 17;

/// Relative agreement of eigenvalues from the two Schur decompositions (and of the undamped
/// frequencies with the symmetric solver). Both are backward stable: each eigenvalue is exact
/// for a matrix within about ε·‖A‖ of A, which moves λ by κ·ε·‖A‖ (κ its condition number).
/// ‖A‖ is about (2k3 + 2k1)/m_w ≈ 8·10⁴ s⁻² and the slowest mode |λ| ≈ 7 s⁻¹, so the floor is
/// ≈ 2.5·10⁻¹²·κ relative; 10⁻⁹ leaves room for κ up to 400 (the largest difference measured
/// over the three cars is 1.5·10⁻¹¹), while an element with a wrong lever arm or a misplaced
/// coupling moves some mode by orders of magnitude more (a centimetre on b2 moves the roll
/// modes by about 1 %, see the last test).
const EIGEN_TOLERANCE: f64 = 1e-9;

/// σ_min/σ_max of the dynamic matrix at a reported eigenvalue. At the reported eigenvalues it
/// is at most 3·10⁻¹² (rounding in a matrix whose entries span 10⁴ to 10¹¹); an eigenvalue off
/// by a relative δ leaves δ times 3·10⁻³ to 1 (measured over every mode of the three cars
/// with δ = 10⁻⁶). 10⁻¹⁰ sits between the two: it catches a λ off by 3·10⁻⁸ relative.
const ROOT_TOLERANCE: f64 = 1e-10;

/// The preset's parameters with `overrides` (dotted paths) applied.
fn vehicle(overrides: &Value) -> Value {
    let preset = VehicleParams::preset("metro-81-717").expect("the preset");
    let mut doc = serde_json::to_value(preset).expect("parameters serialize");
    for (path, value) in overrides.as_object().expect("an object") {
        let pointer = format!("/{}", path.replace('.', "/"));
        *doc.pointer_mut(&pointer).expect("an existing parameter") = value.clone();
    }
    doc
}

/// The three cars, as (name, overrides).
fn cars() -> Vec<(&'static str, Value)> {
    vec![
        ("the preset", json!({})),
        (
            "a car with everything moved",
            json!({"geometry.l": 5.8, "geometry.a": 1.2, "geometry.b1": 0.9, "geometry.b2": 1.15,
                   "geometry.s": 0.75, "body.mass": 27000.0, "body.pitch_inertia": 9.0e5,
                   "bogie.mass": 5500.0, "bogie.pitch_inertia": 9000.0,
                   "wheelset.roll_inertia": 900.0, "primary.k1": 3.1e6, "primary.c1": 22000.0,
                   "variants.spring.c2": 41000.0, "variants.electromechanical.c2": 3000.0,
                   "variants.electromechanical.l_a": 0.6, "variants.electromechanical.k_e": 1900.0}),
        ),
        (
            "absorbers without inductance",
            json!({"variants.electromechanical.l_a": 0.0}),
        ),
    ]
}

/// What `metrodyn modes --json` prints for a study of the preset with `overrides`.
fn modes(overrides: &Value) -> Value {
    let study = json!({"vehicle": {"preset": "metro-81-717", "overrides": overrides}});
    let mut child = Command::new(env!("CARGO_BIN_EXE_metrodyn"))
        .args(["modes", "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("start metrodyn modes");
    let mut stdin = child.stdin.take().expect("stdin");
    stdin.write_all(study.to_string().as_bytes()).unwrap();
    drop(stdin);
    let out = child.wait_with_output().expect("metrodyn modes");
    assert!(out.status.success(), "metrodyn modes failed");
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// The absorber of a central set: machine constant, inductance, total resistance.
struct Absorber {
    k_e: f64,
    l_a: f64,
    r: f64,
}

/// The car of one variant in the second-order form M·q̈ + C·q̇ + K·q = −Σ r·k_e·i.
struct Car {
    mass: DVector<f64>,
    k: DMatrix<f64>,
    c: DMatrix<f64>,
    /// Extension rows of the central sets 1L, 1R, 2L, 2R.
    central: Vec<DVector<f64>>,
    absorber: Option<Absorber>,
}

/// The vertical displacement of the point (dx, y) of a rigid body, dx ahead of its reference
/// point, as a row over the 17 coordinates: z + dx·φ + y·θ (docs/model.md §1). Wheelsets have
/// no pitch coordinate.
fn point(z: usize, pitch: Option<usize>, roll: usize, dx: f64, y: f64) -> DVector<f64> {
    let mut r = DVector::zeros(N);
    r[z] = 1.0;
    if let Some(pitch) = pitch {
        r[pitch] = dx;
    }
    r[roll] = y;
    r
}

fn body(dx: f64, y: f64) -> DVector<f64> {
    point(0, Some(1), 2, dx, y)
}

fn bogie(i: usize, dx: f64, y: f64) -> DVector<f64> {
    point(3 + 3 * i, Some(4 + 3 * i), 5 + 3 * i, dx, y)
}

fn wheelset(j: usize, y: f64) -> DVector<f64> {
    point(9 + 2 * j, None, 10 + 2 * j, 0.0, y)
}

fn num(v: &Value, path: &str) -> f64 {
    v.pointer(&format!("/{}", path.replace('.', "/")))
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no {path}"))
}

fn car(v: &Value, variant: &str) -> Car {
    let g = |name: &str| num(v, &format!("geometry.{name}"));
    let central_of = |name: &str| num(v, &format!("variants.{variant}.{name}"));
    let sides = [1.0, -1.0];
    let mut central = Vec::new();
    for (i, x) in [g("l"), -g("l")].into_iter().enumerate() {
        for sigma in sides {
            let y = sigma * g("b2");
            central.push(body(x, y) - bogie(i, 0.0, y));
        }
    }
    let (mut axle, mut wheel) = (Vec::new(), Vec::new());
    for j in 0..4 {
        let xi = if j % 2 == 0 { g("a") } else { -g("a") };
        for sigma in sides {
            let y = sigma * g("b1");
            axle.push(bogie(j / 2, xi, y) - wheelset(j, y));
            wheel.push(wheelset(j, sigma * g("s")));
        }
    }
    let mut k = DMatrix::zeros(N, N);
    let mut c = DMatrix::zeros(N, N);
    let elements = [
        (&central, central_of("k2"), central_of("c2")),
        (&axle, num(v, "primary.k1"), num(v, "primary.c1")),
        (
            &wheel,
            num(v, "track_support.k3"),
            num(v, "track_support.c3"),
        ),
    ];
    for (rows, stiffness, damping) in elements {
        for r in rows {
            k += r * r.transpose() * stiffness;
            c += r * r.transpose() * damping;
        }
    }
    let mut absorber = (variant == "electromechanical").then(|| Absorber {
        k_e: central_of("k_e"),
        l_a: central_of("l_a"),
        r: central_of("r_a") + central_of("r_n"),
    });
    if let Some(ab) = absorber.take_if(|ab| ab.l_a == 0.0) {
        // Without inductance the current follows the velocity: a damper k_e²/R.
        for r in &central {
            c += r * r.transpose() * (ab.k_e * ab.k_e / ab.r);
        }
    }
    let mut masses = vec!["body.mass", "body.pitch_inertia", "body.roll_inertia"];
    for _ in 0..2 {
        masses.extend(["bogie.mass", "bogie.pitch_inertia", "bogie.roll_inertia"]);
    }
    for _ in 0..4 {
        masses.extend(["wheelset.mass", "wheelset.roll_inertia"]);
    }
    let mass = DVector::from_iterator(N, masses.iter().map(|p| num(v, p)));
    Car {
        mass,
        k,
        c,
        central,
        absorber,
    }
}

/// A = [[0, I], [−M⁻¹K, −M⁻¹C]], with each absorber's current: its force −r·k_e·i on the
/// coordinates, and L_a·di/dt = k_e·(r·q̇) − R·i. `damped` false leaves out C and the absorbers.
fn first_order(car: &Car, damped: bool) -> DMatrix<f64> {
    let currents = match &car.absorber {
        Some(_) if damped => car.central.len(),
        _ => 0,
    };
    let n = 2 * N + currents;
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, N), (N, N)).fill_with_identity();
    let minv = DMatrix::from_diagonal(&car.mass.map(|m| 1.0 / m));
    a.view_mut((N, 0), (N, N)).copy_from(&(-&minv * &car.k));
    if damped {
        a.view_mut((N, N), (N, N)).copy_from(&(-&minv * &car.c));
    }
    if let (Some(ab), true) = (&car.absorber, currents > 0) {
        for (s, r) in car.central.iter().enumerate() {
            let col = 2 * N + s;
            a.view_mut((N, col), (N, 1))
                .copy_from(&(-&minv * r * ab.k_e));
            a.view_mut((col, N), (1, N))
                .copy_from(&(r.transpose() * (ab.k_e / ab.l_a)));
            a[(col, col)] = -ab.r / ab.l_a;
        }
    }
    a
}

fn eigenvalues(a: DMatrix<f64>) -> Vec<Complex<f64>> {
    let schur = Schur::try_new(a, 1e-15, 100_000).expect("the Schur iteration converges");
    schur.complex_eigenvalues().iter().copied().collect()
}

/// The dynamic matrix λ²M + λC + K + λ·k_e²/(λ·L_a + R)·Σ r·rᵀ.
fn dynamic_matrix(car: &Car, lambda: Complex<f64>) -> DMatrix<Complex<f64>> {
    let mut d = car.k.map(Complex::from) + car.c.map(|c| lambda * c);
    for i in 0..N {
        d[(i, i)] += lambda * lambda * car.mass[i];
    }
    if let Some(ab) = &car.absorber {
        let y = lambda * ab.k_e * ab.k_e / (lambda * ab.l_a + ab.r);
        for r in &car.central {
            d += (r * r.transpose()).map(|x| y * x);
        }
    }
    d
}

fn field(mode: &Value, name: &str) -> f64 {
    mode[name]
        .as_f64()
        .unwrap_or_else(|| panic!("no {name} in {mode}"))
}

/// The undamped natural frequencies: the positive ω/2π of A without damping, ascending.
fn assert_natural(car: &Car, table: &Value, what: &str) {
    let mut ours: Vec<f64> = eigenvalues(first_order(car, false))
        .into_iter()
        .filter(|l| l.im > 0.0)
        .map(|l| l.im / (2.0 * PI))
        .collect();
    ours.sort_by(f64::total_cmp);
    let reported: Vec<f64> = table["natural"]
        .as_array()
        .expect("natural modes")
        .iter()
        .map(|m| field(m, "frequency_hz"))
        .collect();
    assert_eq!(reported.len(), N, "{what}");
    assert_eq!(ours.len(), N, "{what}: {ours:?}");
    for (k, (o, r)) in ours.iter().zip(&reported).enumerate() {
        let error = (r / o - 1.0).abs();
        assert!(
            error <= EIGEN_TOLERANCE,
            "{what}, natural mode {k}: reported {r} Hz, the first-order system {o} Hz ({error:.1e})"
        );
    }
}

/// The damped modes: one eigenvalue of A per conjugate pair, ascending in |λ|, each with its
/// frequencies and damping ratio; and each a root of the dynamic matrix.
fn assert_damped(car: &Car, table: &Value, what: &str) {
    let mut ours: Vec<Complex<f64>> = eigenvalues(first_order(car, true))
        .into_iter()
        .filter(|l| l.im >= 0.0)
        .collect();
    ours.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let reported = table["damped"].as_array().expect("damped modes");
    let currents = if car.absorber.is_some() { 4 } else { 0 };
    assert_eq!(ours.len(), N + currents, "{what}: {ours:?}");
    assert_eq!(reported.len(), ours.len(), "{what}");
    for (k, (o, mode)) in ours.iter().zip(reported).enumerate() {
        let lambda = Complex::new(field(mode, "eigenvalue_re"), field(mode, "eigenvalue_im"));
        let scale = o.norm();
        let checks = [
            ("eigenvalue", (lambda - o).norm() / scale),
            (
                "natural_hz",
                (field(mode, "natural_hz") * 2.0 * PI / scale - 1.0).abs(),
            ),
            (
                "damping_ratio",
                (field(mode, "damping_ratio") + o.re / scale).abs(),
            ),
            (
                "frequency_hz",
                (field(mode, "frequency_hz") * 2.0 * PI - o.im).abs() / scale,
            ),
        ];
        for (name, error) in checks {
            assert!(
                error <= EIGEN_TOLERANCE,
                "{what}, damped mode {k}: {name} of {mode} against λ = {o} ({error:.1e})"
            );
        }
        let s = dynamic_matrix(car, lambda).singular_values();
        let ratio = s.min() / s.max();
        assert!(
            ratio <= ROOT_TOLERANCE,
            "{what}, damped mode {k}: λ = {lambda} leaves the dynamic matrix regular \
             (σ_min/σ_max = {ratio:.1e})"
        );
    }
}

#[test]
fn the_modes_are_the_eigenvalues_of_the_first_order_system_and_the_roots_of_its_determinant() {
    for (name, overrides) in cars() {
        let tables = modes(&overrides);
        let parameters = vehicle(&overrides);
        for variant in ["spring", "electromechanical"] {
            let what = format!("{name}, {variant}");
            let car = car(&parameters, variant);
            assert_natural(&car, &tables[variant], &what);
            assert_damped(&car, &tables[variant], &what);
        }
    }
}

/// The check can fail: the same comparisons against a car whose central sets stand a
/// centimetre further out than the analysed one's are refused.
#[test]
#[should_panic(expected = "natural mode")]
fn a_car_that_differs_from_the_analysed_one_is_caught() {
    let tables = modes(&json!({}));
    let moved = vehicle(&json!({"geometry.b2": 1.01}));
    assert_natural(
        &car(&moved, "spring"),
        &tables["spring"],
        "b2 moved by 1 cm",
    );
}
