//! Benchmarks of the simulator (issue 2 "Speed"). Run with `cargo bench --bench sim`.
//!
//! Each fast path is measured beside its baseline in the same run, so the figures can be read
//! as ratios on a noisy machine: FFT sliding summation against the direct 2M+1-tap loop, exact
//! discretization against a plain Runge–Kutta integration of the same model.

use metrodyn::sim::Cancel;
use metrodyn::sim::car::model::{Model, N_RAIL};
use metrodyn::sim::car::vehicle::{Variant, VehicleParams};
use metrodyn::sim::run::batch;
use metrodyn::sim::step::contract::Window;
use metrodyn::sim::step::discretization::Discretization;
use metrodyn::sim::step::rails::RailSamples;
use metrodyn::sim::step::reference::states_rk4;
use metrodyn::sim::step::simulator::{RunBuffers, Simulator, simulate};
use metrodyn::sim::track::{
    GaussianNoise, TrackPsd, convolve_direct, convolve_fft, random_rails, sliding_weights,
};
use metrodyn::sim::{self, parse_study};
use nalgebra::DMatrix;

fn main() {
    divan::main();
}

const DT: f64 = 1e-3;
const V: f64 = 70.0 / 3.6;
const STEPS: usize = 5000 + 32768;
/// The record of a default piece: 32768 samples after a 5 s warm-up.
const RECORD: Window = Window {
    first: 5000,
    count: 32768,
};

fn model(v: Variant) -> Model {
    Model::new(&VehicleParams::preset("metro-81-717").unwrap(), v).unwrap()
}

fn random_input(steps: usize) -> RailSamples {
    let c = sliding_weights(&TrackPsd::paper(), V, DT, 4800);
    let pair = random_rails(&c, steps + 1, 0.0, 0.0, 1, 0);
    let eta = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        if w % 2 == 0 {
            pair.left[k]
        } else {
            pair.right[k]
        }
    });
    RailSamples::new(eta, DT)
}

/// Weights of eq. 7 for one speed (2M = 9600) and the synthesis of both rails.
#[divan::bench]
fn track_weights_and_synthesis() {
    let c = sliding_weights(&TrackPsd::paper(), divan::black_box(V), DT, 4800);
    divan::black_box(random_rails(&c, STEPS + 1500, 0.0, 0.0, 1, 0));
}

/// Baseline for the synthesis: the sliding sum of eq. 6 as a direct 9601-tap loop.
#[divan::bench(sample_count = 10)]
fn synthesis_direct_baseline(b: divan::Bencher) {
    let c = sliding_weights(&TrackPsd::paper(), V, DT, 4800);
    let mut eps = vec![0.0; STEPS + 9600];
    GaussianNoise::new(1, 0).fill(&mut eps);
    b.bench(|| divan::black_box(convolve_direct(&c, &eps)));
}

/// The same sum by FFT convolution, on the same noise.
#[divan::bench]
fn synthesis_fft(b: divan::Bencher) {
    let c = sliding_weights(&TrackPsd::paper(), V, DT, 4800);
    let mut eps = vec![0.0; STEPS + 9600];
    GaussianNoise::new(1, 0).fill(&mut eps);
    b.bench(|| divan::black_box(convolve_fft(&c, &eps)));
}

/// One time-domain run: one variant, one speed, warm-up + 32768 steps, all outputs.
#[divan::bench(args = [Variant::Spring, Variant::Electromechanical])]
fn time_domain_run(b: divan::Bencher, variant: Variant) {
    let m = model(variant);
    let rails = random_input(STEPS);
    b.bench(|| divan::black_box(simulate(&m, &rails, RECORD).unwrap()));
}

/// The same run as a worker does it: the simulator compiled once with the plan, the run's
/// buffers kept between realizations (`time_domain_run` compiles and allocates each time).
#[divan::bench(args = [Variant::Spring, Variant::Electromechanical])]
fn time_domain_run_on_kept_buffers(b: divan::Bencher, variant: Variant) {
    let m = model(variant);
    let simulator = Simulator::new(&m, DT).unwrap();
    let rails = random_input(STEPS);
    let mut buffers = RunBuffers::default();
    b.bench_local(|| {
        let y = simulator.run(&rails, RECORD, &mut buffers, Cancel::never());
        divan::black_box(y.unwrap().row(0).len());
    });
}

/// Baseline of the one above: the same run stepping the whole car (38 or 34 states at once)
/// rather than its two mirror halves.
#[divan::bench(args = [Variant::Spring, Variant::Electromechanical])]
fn time_domain_run_whole_car_baseline(b: divan::Bencher, variant: Variant) {
    let m = model(variant);
    let disc = Discretization::new(&m.ss, DT).unwrap();
    let simulator = Simulator::whole(&m, &disc);
    assert_eq!(simulator.stepper(), "whole");
    assert_eq!(Simulator::new(&m, DT).unwrap().stepper(), "halves");
    let rails = random_input(STEPS);
    let mut buffers = RunBuffers::default();
    b.bench_local(|| {
        let y = simulator.run(&rails, RECORD, &mut buffers, Cancel::never());
        divan::black_box(y.unwrap().row(0).len());
    });
}

/// One controlled run (the whole car, the four resistances set by a law after every step)
/// beside one passive run of the same car on the same rails and kept buffers: the passive
/// electromechanical variant is the baseline (docs/control.md §4; issue 18 asks ≤ 3×).
#[divan::bench(args = ["electromechanical", "sky", "on-off"])]
fn controlled_run_beside_passive(b: divan::Bencher, variant: &str) {
    let study = parse_study(
        br#"{"speeds_kmh":[70],"variants":["electromechanical"],"control_laws":[
        {"name":"sky","law":"skyhook","c_sky_n_s_m":60000,"r_min_ohm":1,"r_max_ohm":2000},
        {"name":"on-off","law":"skyhook-on-off","r_min_ohm":1,"r_max_ohm":2000}]}"#,
    )
    .unwrap();
    let plan = sim::Plan::new(study);
    let compiled = plan.variant(Variant::parse(variant).unwrap()).unwrap();
    let simulator = compiled.simulator.as_ref().unwrap();
    let rails = random_input(STEPS);
    let mut buffers = RunBuffers::default();
    b.bench_local(|| {
        let y = simulator.run(&rails, RECORD, &mut buffers, Cancel::never());
        divan::black_box(y.unwrap().row(0).len());
    });
}

/// Baseline: classical RK4 (one substep per sample) of the same model and input.
#[divan::bench(args = [Variant::Electromechanical], sample_count = 10)]
fn runge_kutta_baseline(b: divan::Bencher, variant: Variant) {
    let m = model(variant);
    let rails = random_input(STEPS);
    let x0 = m.static_state(&[0.0; N_RAIL]).unwrap();
    b.bench(|| divan::black_box(states_rk4(&m.ss, &x0, &rails, 1)));
}

/// One whole piece by the time method (weights, synthesis, run, indicators).
#[divan::bench]
fn time_piece(b: divan::Bencher) {
    let study = parse_study(br#"{"speeds_kmh":[70],"variants":["electromechanical"]}"#).unwrap();
    b.bench(|| divan::black_box(sim::run_piece(&study, 0).unwrap()));
}

/// The same piece on a plan compiled before (what a worker runs once the study's variant and
/// speed are compiled): `time_piece` is its baseline.
#[divan::bench]
fn time_piece_on_a_compiled_plan(b: divan::Bencher) {
    let study = parse_study(br#"{"speeds_kmh":[70],"variants":["electromechanical"]}"#).unwrap();
    let plan = sim::Plan::new(study);
    plan.run_piece(0).unwrap();
    b.bench(|| divan::black_box(plan.run_piece(0).unwrap()));
}

/// One whole piece by the spectral method.
#[divan::bench]
fn spectral_piece(b: divan::Bencher) {
    let study =
        parse_study(br#"{"speeds_kmh":[70],"variants":["electromechanical"],"method":"spectral"}"#)
            .unwrap();
    b.bench(|| divan::black_box(sim::run_piece(&study, 0).unwrap()));
}

/// The same spectral piece on a plan compiled before (model, stability check and track
/// weights done once, as a worker runs the pieces of a study): `spectral_piece` is its
/// baseline.
#[divan::bench]
fn spectral_piece_on_a_compiled_plan(b: divan::Bencher) {
    let study =
        parse_study(br#"{"speeds_kmh":[70],"variants":["electromechanical"],"method":"spectral"}"#)
            .unwrap();
    let plan = sim::Plan::new(study);
    plan.run_piece(0).unwrap();
    b.bench(|| divan::black_box(plan.run_piece(0).unwrap()));
}

/// The default study with 8 realizations per piece, one thread (`full_default_study` with
/// one thread is its baseline: 8 realizations cost less than 8 studies).
#[divan::bench(sample_count = 3)]
fn default_study_8_realizations() {
    let study = parse_study(br#"{"realizations":8}"#).unwrap();
    let plan = sim::Plan::new(study);
    divan::black_box(batch::run_all(&plan, 1, &|_, _, _| {}).unwrap());
}

/// The paper's full study `{}` (2 variants × 7 speeds), single-threaded and on all cores.
#[divan::bench(args = [1, 0], sample_count = 5)]
fn full_default_study(b: divan::Bencher, threads: usize) {
    let study = parse_study(b"{}").unwrap();
    let threads = if threads == 0 {
        batch::default_threads()
    } else {
        threads
    };
    b.bench(|| {
        let plan = sim::Plan::new(study.clone());
        divan::black_box(batch::run_all(&plan, threads, &|_, _, _| {}).unwrap())
    });
}

/// A route (docs/routes.md, issue 28 item 2 (e)): the electromechanical car over a 4 km line
/// of four stations at 80 km/h (246.7 s of running, 20 s dwells not stepped), the paper's
/// track, one whole piece. `route_default_piece` is its baseline, the default piece of the
/// same car (a 32.768 s record after 5 s of warm-up): the route is asked to cost at most
/// 1.2 × (246.7 / 32.768) = 9.0 × that piece.
#[divan::bench(sample_count = 5)]
fn route_4_km_four_stations(b: divan::Bencher) {
    let study = parse_study(
        br#"{"variants":["electromechanical"],"route":{"stations_m":[0,1300,2700,4000],
            "line_speed_kmh":80}}"#,
    )
    .unwrap();
    b.bench(|| divan::black_box(sim::run_piece(&study, 0).unwrap()));
}

/// The baseline of `route_4_km_four_stations`: the default piece of the same car at 80 km/h.
#[divan::bench(sample_count = 5)]
fn route_default_piece(b: divan::Bencher) {
    let study = parse_study(br#"{"speeds_kmh":[80],"variants":["electromechanical"]}"#).unwrap();
    b.bench(|| divan::black_box(sim::run_piece(&study, 0).unwrap()));
}

/// One nonlinear run (docs/nonlinear.md §4) beside the linear run of the same car on the
/// same rails and kept buffers: `linear` steps the mirror halves, `linear-whole` the whole car
/// (what the nonlinear step is built on), `hertz` adds Hertz contact (Newton on the eight
/// wheels every step), `stops` bump stops on both stages with the linear contact that can
/// lift (solved only for what is engaged).
#[divan::bench(args = ["linear", "linear-whole", "hertz", "stops"])]
fn nonlinear_run_beside_linear(b: divan::Bencher, car: &str) {
    let mut params = VehicleParams::preset("metro-81-717").unwrap();
    let stop = |clearance: f64| metrodyn::sim::car::nonlinear::Stop {
        clearance_up_m: Some(clearance),
        clearance_down_m: Some(clearance),
        k_n_m: Some(2e7),
        k3_n_m3: None,
    };
    let law = match car {
        "hertz" => Some(metrodyn::sim::car::nonlinear::ContactLaw::Hertz),
        "stops" => Some(metrodyn::sim::car::nonlinear::ContactLaw::Linear),
        _ => None,
    };
    params.contact = law.map(|law| metrodyn::sim::car::nonlinear::Contact {
        law,
        c_h: None,
        wheel_radius_m: None,
        rail_head_radius_m: None,
    });
    if car == "stops" {
        params.stops = Some(metrodyn::sim::car::nonlinear::Stops {
            central: Some(stop(0.01)),
            primary: Some(stop(0.004)),
        });
    }
    let m = Model::new(&params, Variant::Electromechanical).unwrap();
    let simulator = if car == "linear-whole" {
        Simulator::whole(&m, &Discretization::new(&m.ss, DT).unwrap())
    } else {
        Simulator::new(&m, DT).unwrap()
    };
    assert_eq!(simulator.is_nonlinear(), matches!(car, "hertz" | "stops"));
    let rails = random_input(STEPS);
    let mut buffers = RunBuffers::default();
    b.bench_local(|| {
        let y = simulator.run(&rails, RECORD, &mut buffers, Cancel::never());
        divan::black_box(y.unwrap().row(0).len());
    });
}

/// The mirror halves' step kernels alone (the electromechanical car: 22 and 16 states, 8
/// rail inputs each) over a default run's 37 768 steps, `runs` independent states stepped in
/// turn at each step, counted per run (divan's items): what stepping runs together can gain
/// in the kernel at most. One run leaves the core waiting on each step's chain of dependent
/// multiply-adds where it does not already issue them at full rate; several runs in turn give
/// it independent chains to overlap (issue 29; docs/performance.md, "Where a study's time
/// goes").
#[divan::bench(args = [1, 2, 4, 8])]
fn step_kernels_per_run(b: divan::Bencher, runs: usize) {
    let m = model(Variant::Electromechanical);
    let split = metrodyn::sim::step::halves::MirrorSplit::new(&m.ss, DT).unwrap();
    let [even, odd] = split.kernels();
    let mut z: Vec<[Vec<f64>; 2]> = (0..runs)
        .map(|_| [vec![0.0; even.ns + even.n_in], vec![0.0; odd.ns + odd.n_in]])
        .collect();
    // A rail input that changes every step, as a track's does (the values do not matter to
    // the kernel's time, only that they are ordinary numbers).
    let rail: Vec<f64> = (0..STEPS).map(|k| 1e-3 * (k as f64 * 0.01).sin()).collect();
    b.counter(divan::counter::ItemsCount::new(runs))
        .bench_local(|| {
            for &u in &rail {
                for [e, o] in z.iter_mut() {
                    e[even.ns..].fill(u);
                    o[odd.ns..].fill(u);
                    even.step(e);
                    odd.step(o);
                }
            }
            divan::black_box(z[0][0][0]);
        });
}

/// Rounds of the multiply-add chains of [`fma_peak`].
const FMA_ROUNDS: usize = 1 << 20;
/// Independent chains: enough to cover a multiply-add's latency on two pipes (4 cycles × 2),
/// few enough that they and their two constants stay in AVX2's 16 registers.
const FMA_CHAINS: usize = 12;

/// The core's rate of fused multiply-adds, measured (divan's items are flops): 12 independent
/// chains of multiply-adds on the widest vectors the step kernels use here (8 lanes where
/// AVX-512F is present, else AVX2's 4), so that the rate is the pipes' alone: the peak the step
/// kernels are read against (docs/performance.md, "The step against the machine's peak").
#[divan::bench]
fn fma_peak(b: divan::Bencher) {
    #[cfg(target_arch = "x86_64")]
    {
        let wide = std::arch::is_x86_feature_detected!("avx512f");
        if !wide && !std::arch::is_x86_feature_detected!("fma") {
            return;
        }
        let lanes = if wide { 8 } else { 4 };
        b.counter(divan::counter::ItemsCount::new(
            FMA_CHAINS * lanes * 2 * FMA_ROUNDS,
        ))
        .bench(|| {
            // SAFETY: the features each kernel needs were detected just above.
            divan::black_box(unsafe {
                if wide {
                    fma_chains_avx512()
                } else {
                    fma_chains_avx2()
                }
            })
        });
    }
}

/// The chains of [`fma_peak`] on one width of vectors: each chain x ← fma(x, m, a), the sum
/// of their lanes last (so that nothing is optimized away).
macro_rules! fma_chains {
    ($name:ident, $features:literal, $set1:ident, $fma:ident, $add:ident, $lanes:ty) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name() -> f64 {
            use std::arch::x86_64::*;
            let (m, a) = ($set1(0.999_999), $set1(1e-9));
            let mut acc = [$set1(1.0); FMA_CHAINS];
            for _ in 0..FMA_ROUNDS {
                for c in &mut acc {
                    *c = $fma(*c, m, a);
                }
            }
            let sum = acc.iter().fold(a, |s, c| $add(s, *c));
            // SAFETY: a vector of f64 lanes is that many f64s.
            let lanes: $lanes = unsafe { std::mem::transmute(sum) };
            lanes.iter().sum()
        }
    };
}

fma_chains!(
    fma_chains_avx2,
    "avx2,fma",
    _mm256_set1_pd,
    _mm256_fmadd_pd,
    _mm256_add_pd,
    [f64; 4]
);
fma_chains!(
    fma_chains_avx512,
    "avx512f",
    _mm512_set1_pd,
    _mm512_fmadd_pd,
    _mm512_add_pd,
    [f64; 8]
);
