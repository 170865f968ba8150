//! What a record learns of an element between two samples: the share of the interval it is
//! engaged and, for a wheel, the lifts that start in it (docs/nonlinear.md §2).

/// The share of an interval on whose ends an element's engagement is `a` and `b` that it is
/// engaged (engagement ≥ 0), the engagement linear in between.
pub(super) fn engaged_share(a: f64, b: f64) -> f64 {
    match (a >= 0.0, b >= 0.0) {
        (true, true) => 1.0,
        (false, false) => 0.0,
        (true, false) => a / (a - b),
        (false, true) => b / (b - a),
    }
}

/// Sub-intervals of an interval in which a wheel's lift is searched for its zeros.
const LIFT_PIECES: usize = 16;

/// The share of an interval of `h` that a wheel is off the rail and the lifts that start in
/// it, from its lift −δ and the lift's rate at both ends, (m, ṁ): the lift is the cubic
/// Hermite interpolant of both (of fourth order, where a straight line between the samples
/// misplaces the crossings of a curved lift by up to a step and misses lifts shorter than
/// one), its zeros found by bisection in each of [`LIFT_PIECES`] pieces that changes sign.
pub(super) fn lift_within((m0, r0): (f64, f64), (m1, r1): (f64, f64), h: f64) -> (f64, usize) {
    let (d0, d1) = (h * r0, h * r1);
    one_sided((m0, d0), (m1, d1)).unwrap_or_else(|| scan_for_lifts((m0, d0), (m1, d1)))
}

/// [`lift_within`] where the lift's cubic keeps one sign through the interval (a wheel on
/// the rail, nearly every interval): the cubic is the blend (1 − s)·m0 + s·m1 (s in [0, 1])
/// plus t·(1 − t)²·d0 − t²·(1 − t)·d1, whose weights stay under 4/27, so it keeps the sign of
/// both ends that are further than that from zero (with a margin for the rounding of its
/// evaluation), where [`scan_for_lifts`] would find no change of sign.
fn one_sided((m0, d0): (f64, f64), (m1, d1): (f64, f64)) -> Option<(f64, usize)> {
    let reach = 4.0 / 27.0 * (d0.abs() + d1.abs());
    let margin = reach * (1.0 + 1e-9) + 1e-12 * (m0.abs() + m1.abs());
    if m0.min(m1) > margin {
        Some((1.0, 0))
    } else if m0.max(m1) < -margin {
        Some((0.0, 0))
    } else {
        None
    }
}

/// [`lift_within`] by its scan: the share off the rail and the lifts of the cubic Hermite
/// interpolant of the lift m (its steps d = h·ṁ) at both ends.
fn scan_for_lifts((m0, d0): (f64, f64), (m1, d1): (f64, f64)) -> (f64, usize) {
    let at = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * m0
            + (t3 - 2.0 * t2 + t) * d0
            + (-2.0 * t3 + 3.0 * t2) * m1
            + (t3 - t2) * d1
    };
    let (mut share, mut lifts) = (0.0, 0);
    let mut start = if m0 >= 0.0 { Some(0.0) } else { None };
    let width = 1.0 / LIFT_PIECES as f64;
    for k in 0..LIFT_PIECES {
        let (lo, hi) = (k as f64 * width, (k + 1) as f64 * width);
        let (a, b) = (at(lo), if k + 1 == LIFT_PIECES { m1 } else { at(hi) });
        if (a >= 0.0) == (b >= 0.0) {
            continue;
        }
        let (mut x, mut y) = (lo, hi);
        for _ in 0..40 {
            let mid = 0.5 * (x + y);
            if (at(mid) >= 0.0) == (a >= 0.0) {
                x = mid;
            } else {
                y = mid;
            }
        }
        let zero = 0.5 * (x + y);
        match start.take() {
            Some(from) => share += zero - from,
            None => {
                start = Some(zero);
                lifts += 1;
            }
        }
    }
    if let Some(from) = start {
        share += 1.0 - from;
    }
    (share, lifts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::track::GaussianNoise;

    /// Where the lift's cubic keeps its sign the quick answer is the scan's, and it answers
    /// (so it is used) for a wheel on the rail or off it with a margin; near a crossing it
    /// leaves the scan to answer. The cases are drawn by the track's seeded normal noise:
    /// lifts of either sign, steps from far below the lift to several times it.
    #[test]
    fn the_one_sided_answer_is_the_scans() {
        let mut answered = [0; 2];
        let mut noise = GaussianNoise::new(29, 0);
        let mut next = || noise.next();
        for _ in 0..200_000 {
            let m = [3.5e-5 * next(), 3.5e-5 * next()];
            // Steps from 10⁻⁷ to 10⁻⁴ m, below and beyond the lifts' size.
            let scale = 10f64.powf(-7.0 + next().abs().min(3.0));
            let d = [scale * next(), scale * next()];
            let scan = scan_for_lifts((m[0], d[0]), (m[1], d[1]));
            if let Some(quick) = one_sided((m[0], d[0]), (m[1], d[1])) {
                answered[quick.0 as usize] += 1;
                assert_eq!(quick, scan, "lift {m:?}, steps {d:?}");
            }
        }
        assert!(
            answered.iter().all(|&n| n > 10_000),
            "{answered:?} answered"
        );
        assert_eq!(one_sided((-7e-5, 1e-7), (-7e-5, -1e-7)), Some((0.0, 0)));
        // A lift at both ends whose cubic dips below zero between them: the scan's.
        let (m0, m1, d0, d1) = (1e-6, 1e-6, -4e-5, 4e-5);
        assert_eq!(one_sided((m0, d0), (m1, d1)), None);
        assert_eq!(scan_for_lifts((m0, d0), (m1, d1)).1, 1);
    }
}
