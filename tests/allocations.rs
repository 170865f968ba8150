//! Issue 9, item 2: the loop over the realizations of a piece allocates nothing, nor does a
//! step. Every allocation of this thread is counted (a counting global allocator); the same
//! piece is run, through the public `sim` API, with R and with 2R realizations, each on a plan
//! that has run it once already (so the variant and speed are compiled and the worker's
//! buffers sized). The difference of the two counts is what the R extra realizations
//! allocate.
//!
//! What a realization must allocate is its own result, the `Measures` the piece's indicators
//! are computed from: one vector of process statistics, the floor PSD at each of the two
//! pivots, for the random track by the time method the PSD of the generated rail, and for a
//! record of a whole 5 s block or more the r.m.s. of each pivot's blocks (EN 12299). The
//! difference must be exactly R times that: one vector more per realization (a fresh rail
//! buffer, a copied curve, a growing vector) and the test fails.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use metrodyn::sim::{Plan, parse_study};

struct Counting;

thread_local! {
    /// Allocations made by this thread (a `const` cell: reading it allocates nothing).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn counted() {
    // A thread being torn down has no counter left; it is not one of ours.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a plain
// thread-local cell that itself never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        counted();
        // SAFETY: the caller's contract for `alloc` is passed on as it is.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        counted();
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        counted();
        // SAFETY: `ptr` and `layout` come from this allocator, i.e. from `System`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as for `realloc`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations_so_far() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// `flag` with each run of digits (a number) as one `#`.
fn masked(flag: &str) -> String {
    let mut out = String::new();
    for c in flag.chars() {
        if !c.is_ascii_digit() {
            out.push(c);
        } else if !out.ends_with('#') {
            out.push('#');
        }
    }
    out
}

/// Allocations of each piece of the study `doc` on a plan that has run that piece once; and
/// the flags of the pieces, their digits masked (they are formatted strings: flags equal but
/// for their numbers, such as the 5 s blocks pooled over R or 2R realizations, are formatted
/// from the same pieces into a string sized from those pieces, so with equal allocations).
fn allocations_per_piece(doc: &str) -> Vec<(u64, Vec<String>)> {
    let plan = Plan::new(parse_study(doc.as_bytes()).expect("a valid study"));
    (0..plan.pieces().len())
        .map(|index| {
            plan.run_piece(index).expect("the piece runs");
            let before = allocations_so_far();
            let result = plan.run_piece(index).expect("the piece runs again");
            let count = allocations_so_far() - before;
            (
                count,
                result.details.flags.iter().map(|f| masked(f)).collect(),
            )
        })
        .collect()
}

/// The allocations of 2R realizations less those of R, per piece, for the study `doc` with
/// `"realizations"` set to R and 2R.
fn extra_allocations(doc: &str, r: u32) -> Vec<u64> {
    let with = |n: u32| {
        let mut study: serde_json::Value = serde_json::from_str(doc).expect("JSON");
        study["realizations"] = n.into();
        allocations_per_piece(&study.to_string())
    };
    let (once, twice) = (with(r), with(2 * r));
    assert_eq!(once.len(), twice.len());
    once.into_iter()
        .zip(twice)
        .map(|((a, flags_a), (b, flags_b))| {
            assert_eq!(
                flags_a, flags_b,
                "the flags differ: the counts are not comparable"
            );
            b.checked_sub(a)
                .unwrap_or_else(|| panic!("2R realizations allocated less than R: {b} < {a}"))
        })
        .collect()
}

/// A short record keeps the test quick; the loops are those of the default study.
const SHORT: &str = r#""speeds_kmh":[70],"samples":4096,"warmup_s":1"#;

/// Vectors a realization's `Measures` owns: process statistics and two floor PSDs.
const MEASURES_VECTORS: u64 = 3;

/// And with a whole 5 s block in its record: the blocks' r.m.s. at each pivot (EN 12299).
const BLOCK_VECTORS: u64 = 2;

#[test]
fn a_time_piece_on_the_random_track_allocates_per_realization_only_its_measures() {
    let r = 3;
    let doc = format!("{{{SHORT}}}");
    let extra = extra_allocations(&doc, r);
    assert_eq!(extra.len(), 2, "both variants");
    // Plus the PSD of the generated rail.
    let per_realization = MEASURES_VECTORS + 1;
    assert_eq!(extra, vec![r as u64 * per_realization; 2]);
}

#[test]
fn a_time_piece_with_coherent_rails_and_a_mean_allocates_only_its_measures() {
    let r = 2;
    let doc = format!(
        r#"{{{SHORT},"variants":["electromechanical"],"track":{{"kind":"random","coherence":0.5,"mean_mm":0.3,"weights":2000}}}}"#
    );
    assert_eq!(
        extra_allocations(&doc, r),
        vec![r as u64 * (MEASURES_VECTORS + 1)]
    );
}

/// A standard spectrum draws two processes (vertical profile and roll angle) per realization,
/// each with its own kept convolver: no more allocations than the paper's track. Its record
/// (16.4 s) holds 3 whole 5 s blocks.
#[test]
fn a_time_piece_on_a_standard_spectrum_allocates_only_its_measures() {
    // A record long enough that the coupler's slow processes carry no flag either way.
    let r = 2;
    let doc = r#"{"speeds_kmh":[70],"samples":16384,"warmup_s":1,"variants":["electromechanical"],
        "track":{"kind":"random","spectrum":"ore-b176-low","weights":2000}}"#;
    assert_eq!(
        extra_allocations(doc, r),
        vec![r as u64 * (MEASURES_VECTORS + 1 + BLOCK_VECTORS)]
    );
}

#[test]
fn a_time_piece_on_deterministic_tracks_allocates_only_its_measures() {
    let r = 2;
    let run_m = 19.5 * 6.0 + 40.0;
    let spacing = 0.25;
    let points = (run_m / spacing) as usize;
    let rail: Vec<f64> = (0..points)
        .map(|i| 1e-3 * (0.07 * i as f64).sin())
        .collect();
    let rail = serde_json::to_string(&rail).expect("JSON");
    let tracks = [
        r#"{"kind":"harmonic","amplitude_m":0.001,"wavelength_m":12.0}"#.to_string(),
        r#"{"kind":"bump","height_m":0.002,"length_m":1.5}"#.to_string(),
        format!(r#"{{"kind":"measured","spacing_m":{spacing},"left_m":{rail},"right_m":{rail}}}"#),
    ];
    for track in tracks {
        let doc = format!(r#"{{{SHORT},"variants":["electromechanical"],"track":{track}}}"#);
        assert_eq!(
            extra_allocations(&doc, r),
            vec![r as u64 * MEASURES_VECTORS],
            "{track}"
        );
    }
}

#[test]
fn a_spectral_piece_allocates_the_same_whatever_the_realizations() {
    // The spectral method evaluates the expectation once: there is no loop to allocate in.
    let doc = format!(r#"{{{SHORT},"method":"spectral"}}"#);
    assert_eq!(extra_allocations(&doc, 2), vec![0, 0]);
}

/// What a longer record may allocate more than a shorter one: its lists' reallocations.
const SOME: u64 = 16;

/// The allocations of each piece of `doc` with `"samples"` set to `n` and to `2n`: a step
/// that allocated would add about one allocation per step (thousands) to the longer record.
fn allocations_by_length(doc: &str, n: u32) -> Vec<(u64, u64)> {
    let with = |samples: u32| {
        let mut study: serde_json::Value = serde_json::from_str(doc).expect("JSON");
        study["samples"] = samples.into();
        allocations_per_piece(&study.to_string())
    };
    let (short, long) = (with(n), with(2 * n));
    short
        .into_iter()
        .zip(long)
        .map(|((a, _), (b, _))| (a, b))
        .collect()
}

/// The nonlinear step (Hertz contacts in series with the track, Newton on each step)
/// allocates nothing per step: a record 6000 steps longer allocates at most a few times more
/// (the lists of a record's events, its lifts and flags, grow by doubling), not thousands.
#[test]
fn the_nonlinear_step_allocates_nothing_per_step() {
    let doc = r#"{"speeds_kmh":[70],"warmup_s":1,"variants":["electromechanical"],
        "vehicle":{"preset":"metro-81-717","overrides":{"contact.law":"hertz"}}}"#;
    for (piece, (short, long)) in allocations_by_length(doc, 6000).into_iter().enumerate() {
        assert!(
            long <= short + SOME,
            "piece {piece}: {short} allocations over 6000 samples, {long} over 12000"
        );
    }
}

/// The controlled steps allocate nothing per step either. Their power sums (one over whole
/// steps, one over half steps) are added 32 steps at a time by a matrix product whose packing
/// buffers the product allocates (matrixmultiply's, one per product): at most one allocation
/// per 32 steps and sum, and the few of the event lists.
#[test]
fn a_controlled_run_allocates_once_per_block_of_its_power_sums() {
    let doc = r#"{"speeds_kmh":[70],"warmup_s":1,"variants":["electromechanical"],"control_laws":
        [{"name":"on-off","law":"skyhook-on-off","r_min_ohm":1,"r_max_ohm":2000},
         {"name":"sky","law":"skyhook","c_sky_n_s_m":60000,"r_min_ohm":1,"r_max_ohm":2000}]}"#;
    let blocks = 2 * (6000 / 32 + 1);
    for (piece, (short, long)) in allocations_by_length(doc, 6000).into_iter().enumerate() {
        assert!(
            long <= short + blocks + SOME,
            "piece {piece}: {short} allocations over 6000 samples, {long} over 12000"
        );
    }
}
