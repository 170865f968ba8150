//! What a piece says beside its EN 12299 indicators (docs/model.md §5): the blocks they rest
//! on, the comfort class of the vertical term of N_MV once it rests on the standard's 60
//! blocks, and, as flags, why a class or the windowed terms are absent when they are.

use std::collections::BTreeMap;

use crate::sim::indicators::measures::Measures;
use crate::sim::indicators::registry::EN12299_WINDOWED;
use crate::sim::indicators::{BLOCK_S, Checked, NMV_MIN_BLOCKS, comfort_class};
use crate::sim::piece::result::{ComfortDetails, PieceDetails};
use crate::sim::study::{Method, StudyRequest};

/// The N_MV terms, which take their class only from enough blocks.
const NMV_TERMS: [&str; 2] = ["en12299_nmv_z1", "en12299_nmv_z2"];

/// Complete `details` with the EN 12299 details of a piece whose indicators are `indicators`.
pub fn describe(
    details: &mut PieceDetails,
    indicators: &BTreeMap<String, Checked>,
    ms: &[Measures],
    request: &StudyRequest,
) {
    // The blocks N_MV pools: every realization's.
    let blocks: usize = ms.iter().map(|m| m.en12299[0].block_rms.len()).sum();
    let class = |name: &str| {
        let value = indicators.get(name).filter(|_| blocks >= NMV_MIN_BLOCKS)?;
        Some(comfort_class(value.value).to_string())
    };
    details.en12299 = Some(ComfortDetails {
        block_s: BLOCK_S,
        blocks: ms.first().map_or(0, |m| m.en12299[0].block_rms.len()),
        nmv_blocks: Some(blocks),
        blocks_required: NMV_MIN_BLOCKS,
        nmv_vertical_class: NMV_TERMS.map(class).to_vec(),
        continuous_comfort: ms.first().and_then(|m| m.continuous_comfort.clone()),
    });
    if (1..NMV_MIN_BLOCKS).contains(&blocks) {
        details.flags.push(too_few_blocks(blocks, ms.len()));
    }
    let absent: Vec<&str> = EN12299_WINDOWED
        .into_iter()
        .filter(|n| !indicators.contains_key(*n))
        .collect();
    if absent.is_empty() {
        return;
    }
    let why = match request.method {
        Method::Spectral => {
            "they need the weighted time history (running 5 s windows, the 95th percentile of 5 s blocks): the time method gives them, the spectral method only en12299_awz1/2".to_string()
        }
        Method::Time => format!(
            "the record ({} s after warm-up) is shorter than one {BLOCK_S} s block; samples·dt_s ≥ {BLOCK_S} s gives them",
            request.samples as f64 * request.dt_s
        ),
    };
    details
        .flags
        .push(format!("{} absent: {why}", absent.join(", ")));
}

/// The flag of an N_MV term resting on fewer blocks than the standard takes: how many, and
/// what gives enough.
fn too_few_blocks(blocks: usize, realizations: usize) -> String {
    let per = blocks / realizations.max(1);
    format!(
        "{}: the 95th percentile of {blocks} blocks of {BLOCK_S} s ({per} per realization × \
         {realizations}); EN 12299 takes at least {NMV_MIN_BLOCKS} (5 min of running), so no \
         comfort class: {} realizations of this record, or a record of {} s, give one",
        NMV_TERMS.join(", "),
        NMV_MIN_BLOCKS.div_ceil(per),
        NMV_MIN_BLOCKS as f64 * BLOCK_S,
    )
}

#[cfg(test)]
mod tests {
    use crate::sim::indicators::en12299_wb;
    use crate::sim::{Plan, parse_study};

    /// A harmonic track at 72 km/h (20 m/s) whose wavelength puts the excitation on a bin of
    /// the 16.384 s record (k whole periods): after the 10 s warm-up the body response is a
    /// sine at that frequency, so the Wb-weighted r.m.s. over the unweighted one (S_q of the
    /// floor acceleration) is |Wb| there, both variants, both pivots.
    ///
    /// Tolerance 1e-5: the record is weighted with the 10 s warm-up before it and zeros after
    /// it (no wrap-around), so what is left is what the filter hears of the start-up transient
    /// in the warm-up (the spring car's body on its dampers decays slowest), the band-limited
    /// kernel's anticipation meeting the zeros after the record's end, and rounding; measured,
    /// at most 2.2e-7 (spring, 1.46 Hz) and 1.5e-8 (electromechanical). (Weighted circularly,
    /// as before, a periodic record on a bin was exact to 1.4e-11.) The windowed terms of
    /// a sine over 5 s windows that are not whole periods differ from its r.m.s. by at most
    /// 1/(2ωT) ≈ 1 % at 1.46 Hz: the continuous comfort and the N_MV term (over 6) within 2 %.
    #[test]
    fn weighted_over_unweighted_rms_of_a_harmonic_response_is_wb() {
        let record_s = 16.384;
        for k in [24.0, 100.0, 200.0] {
            let f = k / record_s;
            let doc = format!(
                r#"{{"speeds_kmh":[72],"samples":16384,"warmup_s":10,
                "track":{{"kind":"harmonic","amplitude_m":0.001,"wavelength_m":{}}}}}"#,
                20.0 / f
            );
            let plan = Plan::new(parse_study(doc.as_bytes()).unwrap());
            for index in 0..plan.pieces().len() {
                let piece = plan.run_piece(index).unwrap();
                for p in 1..=2 {
                    let awz = piece.indicators[&format!("en12299_awz{p}")].value;
                    let s_q = piece.details.processes[&format!("floor_acc_{p}")].s_q;
                    let ratio = awz / s_q;
                    let wb = en12299_wb(f);
                    assert!(
                        (ratio / wb - 1.0).abs() < 1e-5,
                        "{f} Hz, piece {index}, pivot {p}: {ratio} against |Wb| = {wb}"
                    );
                    let cc = piece.indicators[&format!("en12299_cc_z{p}_max")].value;
                    let nmv = piece.indicators[&format!("en12299_nmv_z{p}")].value;
                    assert!((cc / awz - 1.0).abs() < 0.02, "{cc} against {awz}");
                    assert!(
                        (nmv / (6.0 * awz) - 1.0).abs() < 0.02,
                        "{nmv} against {awz}"
                    );
                }
                let details = piece.details.en12299.as_ref().unwrap();
                assert_eq!(details.blocks, 3);
            }
        }
    }

    /// C_Cz(t) is kept of the first realization, every 0.5 s from the end of the first 5 s
    /// window: a second realization leaves it as it was, its largest value is at most the
    /// largest continuous comfort of that realization (which looks at every window), and
    /// neither the spectral method nor a record shorter than 5 s has one.
    #[test]
    fn the_continuous_comfort_is_the_first_realizations() {
        let series = |realizations: u32| {
            let doc = format!(
                r#"{{"speeds_kmh":[80],"variants":["spring"],"samples":7000,"warmup_s":1,"realizations":{realizations}}}"#
            );
            let plan = Plan::new(parse_study(doc.as_bytes()).unwrap());
            let piece = plan.run_piece(0).unwrap();
            let details = piece.details.en12299.unwrap();
            (details.continuous_comfort.unwrap(), piece.indicators)
        };
        let (one, indicators) = series(1);
        assert_eq!((one.start_s, one.step_s), (5.0, 0.5));
        assert_eq!((one.cc_z1.len(), one.cc_z2.len()), (5, 5), "5, 5.5, …, 7 s");
        for (cc, name) in [
            (&one.cc_z1, "en12299_cc_z1_max"),
            (&one.cc_z2, "en12299_cc_z2_max"),
        ] {
            let top = cc.iter().copied().fold(0.0, f64::max);
            let largest = indicators[name].value;
            assert!(
                top > 0.0 && top <= largest,
                "{name}: {top} against {largest}"
            );
        }
        let (two, _) = series(2);
        assert_eq!(two, one);
        for doc in [
            r#"{"speeds_kmh":[80],"method":"spectral"}"#,
            r#"{"speeds_kmh":[80],"samples":4096}"#,
        ] {
            let plan = Plan::new(parse_study(doc.as_bytes()).unwrap());
            let details = plan.run_piece(0).unwrap().details.en12299.unwrap();
            assert_eq!(details.continuous_comfort, None, "{doc}");
        }
    }

    /// A record shorter than one 5 s block has the Wb-weighted r.m.s. but no windowed terms,
    /// and a flag names them with the reason; the spectral method names its own reason.
    #[test]
    fn windowed_terms_are_absent_with_a_reason() {
        let cases = [
            (
                r#"{"speeds_kmh":[60],"samples":4096}"#,
                "shorter than one 5 s block",
            ),
            (
                r#"{"speeds_kmh":[60],"method":"spectral"}"#,
                "the spectral method only",
            ),
        ];
        for (doc, reason) in cases {
            let plan = Plan::new(parse_study(doc.as_bytes()).unwrap());
            let piece = plan.run_piece(0).unwrap();
            assert!(piece.indicators["en12299_awz1"].value > 0.0);
            for name in super::EN12299_WINDOWED {
                assert!(!piece.indicators.contains_key(name), "{doc}: {name}");
            }
            let flag = piece.details.flags.iter().find(|f| f.contains(reason));
            assert!(
                flag.is_some_and(|f| f.starts_with("en12299_cc_z1_max, ")),
                "{doc}"
            );
            let details = piece.details.en12299.unwrap();
            assert_eq!(
                (
                    details.blocks,
                    details.nmv_blocks,
                    details.nmv_vertical_class
                ),
                (0, Some(0), vec![None, None])
            );
        }
    }
}
