//! Optimisation and calibration as studies (issue 10 §2–3).
//!
//! How a sequential search becomes pieces of a job. An optimiser needs each evaluation's result
//! before it picks the next point, so its evaluations cannot be spread over workers one by one
//! without a coordinator. Instead a design study is split into `starts` independent searches
//! (multistart): with one parameter, start k searches the k-th of `starts` equal sub-intervals
//! (scan, then golden section); with more, start k runs Nelder–Mead (or Levenberg–Marquardt)
//! from the k-th point of a Halton sequence, the first from the centre of the box. Each start is
//! one piece with its share of `max_evaluations`, so the queue, leases, progress (pieces done of
//! `starts`), cancellation (looked at inside every evaluation) and the work limits hold
//! unchanged, the starts run in parallel on several workers, and the result, the best of all starts by Deb's rules, is
//! more robust against local optima than a single search. An evaluation is the case's pieces at
//! `speeds_kmh` for one variant, by the spectral method unless the study names the method.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::sim::cancel::Cancel;
use crate::sim::error::{InputError, SimError};
use crate::sim::numeric::least_squares;
use crate::sim::numeric::optimize::{self, Bounds, Outcome, Settings, Trial};
use crate::sim::piece::plan::Plan;
use crate::sim::piece::result::{BoundHit, DesignRun, Evaluation, PieceResult, Residual};
use crate::sim::study::Study;
use crate::sim::study::design::spec::{Design, DesignKind, Objective, Target};

/// The plain study one evaluation runs: the point's car and control laws at the design
/// speeds, one variant.
fn evaluation_study(study: &Study, design: &Design, x: &[f64]) -> Result<Study, InputError> {
    let values = design
        .paths
        .iter()
        .map(String::as_str)
        .zip(x.iter().copied());
    let point = study.base_point().with(values)?;
    Ok(study.evaluation_study(design, point))
}

/// The pieces of one point, on a plan that shares the study's track weights.
/// The pieces of the point `x` at every design speed, or why the point cannot be simulated
/// (an evaluation that failed, recorded in the trace); `Err` only when the study was
/// cancelled, which ends the whole search.
fn run_point(
    plan: &Plan,
    design: &Design,
    x: &[f64],
    cancel: &Cancel,
) -> Result<Result<Vec<PieceResult>, String>, SimError> {
    let plain = match evaluation_study(&plan.study, design, x) {
        Ok(plain) => plain,
        Err(e) => return Ok(Err(e.reason)),
    };
    let point = plan.child(plain);
    let mut pieces = Vec::with_capacity(design.speeds_kmh.len());
    for k in 0..design.speeds_kmh.len() {
        match point.run_piece_until(k, cancel) {
            Ok(piece) => pieces.push(piece),
            Err(SimError::Cancelled) => return Err(SimError::Cancelled),
            Err(e) => return Ok(Err(e.to_string())),
        }
    }
    Ok(Ok(pieces))
}

fn parameters_json(design: &Design, x: &[f64]) -> serde_json::Map<String, Value> {
    design
        .paths
        .iter()
        .zip(x)
        .map(|(p, v)| (p.clone(), serde_json::json!(v)))
        .collect()
}

/// Objective and violation of the pieces of one point.
fn judge(
    objective: &Objective,
    constraints: &Option<Vec<String>>,
    pieces: &[PieceResult],
) -> Outcome {
    let name = objective.indicator();
    let mean = pieces.iter().map(|p| p.indicators[name].value).sum::<f64>() / pieces.len() as f64;
    let mut violation = 0.0;
    for p in pieces {
        for (n, c) in &p.indicators {
            let constrained = match constraints {
                None => crate::sim::indicators::registry::governs_speed(n),
                Some(list) => list.contains(n),
            };
            if let (true, Some(r)) = (constrained, c.ratio()) {
                violation += (r - 1.0).max(0.0);
            }
        }
    }
    Outcome {
        objective: objective.minimised(mean),
        violation,
    }
}

/// The sub-box and start point of start `k` (see the module docs).
fn start_of(design: &Design, k: usize) -> (Bounds, Option<Vec<f64>>) {
    let b = &design.bounds;
    if b.dim() == 1 {
        let w = (b.hi[0] - b.lo[0]) / design.starts as f64;
        let lo = b.lo[0] + w * k as f64;
        let hi = if k + 1 == design.starts {
            b.hi[0]
        } else {
            lo + w
        };
        return (
            Bounds {
                lo: vec![lo],
                hi: vec![hi],
            },
            None,
        );
    }
    let start = (k > 0).then(|| {
        (0..b.dim())
            .map(|i| b.lo[i] + halton(k, [2, 3, 5, 7][i]) * (b.hi[i] - b.lo[i]))
            .collect()
    });
    (b.clone(), start)
}

fn halton(mut k: usize, base: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= base as f64;
        r += f * (k % base) as f64;
        k /= base;
    }
    r
}

/// Budget of start `k`: `max_evaluations` shared out, the first starts taking the remainder.
fn budget(design: &Design, k: usize) -> usize {
    design.max_evaluations / design.starts + usize::from(k < design.max_evaluations % design.starts)
}

/// Runs start `k` of a design study: the piece of an optimisation or a calibration.
/// Stops with [`SimError::Cancelled`] soon after `cancel` is set (it is looked at inside
/// every evaluation's pieces).
pub fn run_start(
    plan: &Plan,
    design: &Design,
    k: usize,
    cancel: &Cancel,
) -> Result<DesignRun, SimError> {
    match &design.kind {
        DesignKind::Optimize {
            objective,
            constraints,
        } => optimize_start(
            &Start {
                plan,
                design,
                k,
                cancel,
            },
            objective,
            constraints,
        ),
        DesignKind::Calibrate { targets } => calibrate_start(
            &Start {
                plan,
                design,
                k,
                cancel,
            },
            targets,
        ),
    }
}

fn evaluation(
    design: &Design,
    k: usize,
    x: &[f64],
    o: Option<Outcome>,
    error: Option<String>,
    kind: &DesignKind,
) -> Evaluation {
    let sign = match kind {
        DesignKind::Optimize {
            objective: Objective::Maximize(_),
            ..
        } => -1.0,
        _ => 1.0,
    };
    Evaluation {
        start: k,
        parameters: parameters_json(design, x),
        objective: o.map(|o| sign * o.objective).filter(|v| v.is_finite()),
        violation: o.map(|o| o.violation).filter(|v| v.is_finite()),
        feasible: o.is_some_and(|o| o.violation <= 0.0 && o.objective.is_finite()),
        error,
    }
}

/// One start of a design study: what its search and its final point run on.
struct Start<'a> {
    plan: &'a Plan,
    design: &'a Design,
    k: usize,
    cancel: &'a Cancel,
}

fn optimize_start(
    start: &Start,
    objective: &Objective,
    constraints: &Option<Vec<String>>,
) -> Result<DesignRun, SimError> {
    let Start {
        plan,
        design,
        k,
        cancel,
    } = *start;
    let mut evaluations = Vec::new();
    let mut f = |x: &[f64]| -> Result<Outcome, SimError> {
        let (o, error) = match run_point(plan, design, x, cancel)? {
            Ok(pieces) => (judge(objective, constraints, &pieces), None),
            Err(e) => (
                Outcome {
                    objective: f64::NAN,
                    violation: f64::NAN,
                },
                Some(e),
            ),
        };
        evaluations.push(evaluation(design, k, x, Some(o), error, &design.kind));
        Ok(o)
    };
    let (bounds, from) = start_of(design, k);
    let settings = Settings {
        max_evaluations: budget(design, k),
        x_tol: 1e-6,
        scan_points: 5,
    };
    let search = optimize::minimize(&mut f, &bounds, from.as_deref(), &settings)?;
    finish(start, &search.best, evaluations, Vec::new(), Vec::new())
}

fn finish(
    start: &Start,
    best: &Trial,
    evaluations: Vec<Evaluation>,
    residuals: Vec<Residual>,
    at_bound: Vec<BoundHit>,
) -> Result<DesignRun, SimError> {
    let Start {
        plan,
        design,
        k,
        cancel,
    } = *start;
    let point = parameters_json(design, &best.x);
    let mut pieces = run_point(plan, design, &best.x, cancel)?.unwrap_or_default();
    for p in &mut pieces {
        p.parameters = Some(point.clone());
    }
    let best = evaluations
        .iter()
        .find(|e| e.parameters == point)
        .cloned()
        .unwrap_or_else(|| evaluation(design, k, &best.x, Some(best.outcome), None, &design.kind));
    Ok(DesignRun {
        start: k,
        evaluations,
        best,
        pieces,
        residuals,
        at_bound,
    })
}

fn calibrate_start(start: &Start, targets: &[Target]) -> Result<DesignRun, SimError> {
    let Start {
        plan,
        design,
        k,
        cancel,
    } = *start;
    let mut evaluations = Vec::new();
    let residuals_of = |pieces: &[PieceResult]| -> Vec<f64> {
        targets
            .iter()
            .map(|t| {
                let p = pieces
                    .iter()
                    .find(|p| p.speed_kmh == t.speed_kmh)
                    .expect("a piece per target speed");
                (p.indicators[&t.indicator].value - t.value) / t.value
            })
            .collect()
    };
    let mut f = |x: &[f64]| -> Result<Vec<f64>, SimError> {
        let (r, error) = match run_point(plan, design, x, cancel)? {
            Ok(pieces) => (residuals_of(&pieces), None),
            Err(e) => (vec![f64::NAN; targets.len()], Some(e)),
        };
        let cost: f64 = r.iter().map(|v| v * v).sum();
        let o = Outcome {
            objective: cost,
            violation: 0.0,
        };
        evaluations.push(evaluation(design, k, x, Some(o), error, &design.kind));
        Ok(r)
    };
    let (bounds, from) = start_of(design, k);
    let fit = least_squares::fit(
        &mut f,
        &bounds.lo,
        &bounds.hi,
        from.as_deref(),
        budget(design, k),
    )?;
    let residuals = residuals_at_fit(targets, &fit.residuals);
    let at_bound = bounds_hit(design, &fit.x);
    let best = Trial {
        x: fit.x.clone(),
        outcome: Outcome {
            objective: fit.cost,
            violation: 0.0,
        },
    };
    finish(start, &best, evaluations, residuals, at_bound)
}

/// Each target beside the model's value at the fit (`relative` is the fit's residual).
fn residuals_at_fit(targets: &[Target], relative: &[f64]) -> Vec<Residual> {
    targets
        .iter()
        .zip(relative)
        .map(|(t, r)| Residual {
            indicator: t.indicator.clone(),
            speed_kmh: t.speed_kmh,
            target: t.value,
            model: t.value * (1.0 + r),
            relative: *r,
        })
        .collect()
}

/// The parameters that end on a bound of the problem. A bound of a sub-interval (1-D
/// starts) is not a bound of the problem, so the design's own bounds are compared.
fn bounds_hit(design: &Design, x: &[f64]) -> Vec<BoundHit> {
    design
        .paths
        .iter()
        .zip(x)
        .enumerate()
        .filter_map(|(i, (p, &x))| {
            let b = if x <= design.bounds.lo[i] {
                "lower"
            } else if x >= design.bounds.hi[i] {
                "upper"
            } else {
                return None;
            };
            Some(BoundHit {
                path: p.clone(),
                bound: b.into(),
            })
        })
        .collect()
}

/// The optimum of a design study over the starts done so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Optimum {
    #[schema(value_type = Object)]
    pub parameters: serde_json::Map<String, Value>,
    /// The objective indicator's mean over the design speeds (calibration: Σ r²).
    pub objective: Option<f64>,
    /// Every constrained indicator within its limit at every design speed. When no evaluated
    /// point is feasible this is the least infeasible one, marked `false`.
    pub feasible: bool,
    pub violation: Option<f64>,
    /// The full indicator table of the optimum at every design speed (pieces as in
    /// `StudyResult.pieces`).
    #[schema(value_type = Vec<Object>)]
    pub pieces: Vec<PieceResult>,
}

/// The calibration: fitted values, every target's residual, parameters that ended at a bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Calibration {
    #[schema(value_type = Object)]
    pub fitted: serde_json::Map<String, Value>,
    /// Σ ((model − target)/target)².
    pub cost: Option<f64>,
    pub residuals: Vec<Residual>,
    pub at_bound: Vec<BoundHit>,
}

/// Deb's order on reported evaluations (the sign of a maximised objective undone).
fn rank(design: &Design, e: &Evaluation) -> (u8, f64) {
    let min = match &design.kind {
        DesignKind::Optimize {
            objective: Objective::Maximize(_),
            ..
        } => e.objective.map(|v| -v),
        _ => e.objective,
    };
    match (e.feasible, min, e.violation) {
        (true, Some(v), _) => (0, v),
        (false, _, Some(v)) if e.error.is_none() => (1, v),
        _ => (2, 0.0),
    }
}

/// The optimum (and for a calibration its fit) from the runs of the starts done.
pub fn assemble(
    design: &Design,
    runs: &[&DesignRun],
) -> (Option<Optimum>, Option<Calibration>, Vec<Evaluation>) {
    let evaluations: Vec<Evaluation> = runs
        .iter()
        .flat_map(|r| r.evaluations.iter().cloned())
        .collect();
    let best = runs.iter().min_by(|a, b| {
        rank(design, &a.best)
            .partial_cmp(&rank(design, &b.best))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let Some(best) = best else {
        return (None, None, evaluations);
    };
    let optimum = Optimum {
        parameters: best.best.parameters.clone(),
        objective: best.best.objective,
        feasible: best.best.feasible,
        violation: best.best.violation,
        pieces: best.pieces.clone(),
    };
    let calibration = matches!(design.kind, DesignKind::Calibrate { .. }).then(|| Calibration {
        fitted: best.best.parameters.clone(),
        cost: best.best.objective,
        residuals: best.residuals.clone(),
        at_bound: best.at_bound.clone(),
    });
    (Some(optimum), calibration, evaluations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::car::vehicle::Variant;
    use crate::sim::study::design::spec::indicator_names;
    use crate::sim::{PieceResult, Plan, StudyResult, assemble, parse_study};
    use serde_json::json;

    fn run(doc: Value) -> StudyResult {
        let plan = Plan::new(parse_study(doc.to_string().as_bytes()).unwrap());
        let pieces: Vec<PieceResult> = (0..plan.pieces().len())
            .map(|k| plan.run_piece(k).unwrap())
            .collect();
        assemble(&plan.study, &pieces)
    }

    /// (r_n, power_total, kdc1) of a fine sweep of r_n at 60 km/h, spectral method.
    fn fine_sweep() -> Vec<(f64, f64, f64)> {
        let r = run(
            json!({"speeds_kmh": [60], "variants": ["electromechanical"], "method": "spectral",
            "sweep": {"parameters": [{"path": "variants.electromechanical.r_n", "from": 20, "to": 400, "steps": 40}]}}),
        );
        r.pieces
            .iter()
            .map(|p| {
                let rn = p.parameters.as_ref().unwrap()["variants.electromechanical.r_n"]
                    .as_f64()
                    .unwrap();
                (
                    rn,
                    p.indicators["power_total"].value,
                    p.indicators["kdc1"].value,
                )
            })
            .collect()
    }

    #[test]
    fn indicator_names_are_what_a_piece_reports() {
        for v in Variant::ALL {
            let r = run(json!({"speeds_kmh": [60], "variants": [v], "method": "spectral"}));
            let reported: Vec<String> = r.pieces[0].indicators.keys().cloned().collect();
            assert_eq!(indicator_names(v), reported, "{v:?}");
        }
        // A controlled variant runs by the time method; 4096 samples are under 5 s, so the
        // windowed EN 12299 terms are absent as they are from a spectral piece.
        let r = run(
            json!({"speeds_kmh": [60], "variants": ["spring"], "samples": 4096,
            "warmup_s": 1, "control_laws": [{"name": "sky", "law": "skyhook",
            "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000}]}),
        );
        let sky = Variant::parse("sky").unwrap();
        let piece = r.pieces.iter().find(|p| p.variant == sky).unwrap();
        let reported: Vec<String> = piece.indicators.keys().cloned().collect();
        assert_eq!(indicator_names(sky), reported);
    }

    #[test]
    fn one_parameter_optimum_beats_a_fine_sweep_and_honours_the_constraint() {
        let sweep = fine_sweep();
        // A kdc limit that excludes part of the range, so the constraint binds.
        let mut kdc: Vec<f64> = sweep.iter().map(|s| s.2).collect();
        kdc.sort_by(f64::total_cmp);
        let limit = kdc[kdc.len() / 2];
        let best_feasible = sweep
            .iter()
            .filter(|s| s.2 <= limit)
            .map(|s| s.1)
            .fold(f64::NEG_INFINITY, f64::max);
        let r = run(json!({"speeds_kmh": [60], "limits": {"kdc": limit},
            "optimize": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 400}],
                "objective": {"maximize": "power_total"}, "subject_to": ["kdc1"], "max_evaluations": 120}}));
        let o = r.optimum.unwrap();
        assert!(o.feasible);
        let top = &o.pieces[0];
        assert!(top.indicators["kdc1"].value <= limit * (1.0 + 1e-12));
        assert!(
            o.objective.unwrap() >= best_feasible,
            "{:?} vs {best_feasible}",
            o.objective
        );
        assert_eq!(o.objective.unwrap(), top.indicators["power_total"].value);
        assert_eq!(r.evaluations.len(), 120);
        assert_eq!(r.pieces.len(), 4, "four starts");
        assert!(r.evaluations.iter().all(|e| e.error.is_none()));
    }

    #[test]
    fn a_law_gain_and_a_vehicle_parameter_are_optimised_together() {
        let sky = json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000,
            "r_min_ohm": 1, "r_max_ohm": 2000});
        let base = json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1,
            "control_laws": [sky]});
        let mut doc = base.clone();
        doc["optimize"] = json!({"parameters": [
                {"path": "control_laws.sky.c_sky_n_s_m", "min": 0, "max": 300000},
                {"path": "variants.electromechanical.k_e", "min": 1600, "max": 3400}],
            "objective": {"maximize": "power_total"}, "subject_to": "none",
            "max_evaluations": 16, "starts": 2});
        let s = parse_study(doc.to_string().as_bytes()).unwrap();
        let o = &s.request().optimize.as_ref().unwrap();
        assert_eq!(
            o.control_law.as_deref(),
            Some("sky"),
            "the law the path names"
        );
        assert_eq!(s.request().method, crate::sim::study::Method::Time);
        let r = run(doc);
        let optimum = r.optimum.unwrap();
        let at = |path: &str| optimum.parameters[path].as_f64().unwrap();
        let (gain, k_e) = (
            at("control_laws.sky.c_sky_n_s_m"),
            at("variants.electromechanical.k_e"),
        );
        // The optimum's piece is the plain study's sky piece with both values written in.
        let mut plain = base;
        plain["control_laws"][0]["c_sky_n_s_m"] = json!(gain);
        plain["vehicle"] = json!({"preset": "metro-81-717",
            "overrides": {"variants.electromechanical.k_e": k_e}});
        let p = run(plain);
        let piece = &optimum.pieces[0];
        assert_eq!(piece.variant, Variant::parse("sky").unwrap());
        let same = p
            .pieces
            .iter()
            .find(|q| q.variant == piece.variant)
            .unwrap();
        assert_eq!(piece.indicators, same.indicators);
        let start = r.evaluations[0].objective.unwrap();
        assert!(
            optimum.objective.unwrap() > start,
            "{optimum:?} against {start}"
        );
    }

    #[test]
    fn with_every_limit_failing_the_least_infeasible_point_is_marked() {
        // Table 2 as printed makes k_db fail everywhere (docs/model.md §7).
        let r = run(json!({"speeds_kmh": [80],
            "optimize": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 400},
                {"path": "variants.electromechanical.k_e", "min": 1600, "max": 3400}],
                "objective": {"minimize": "C1"}, "max_evaluations": 40, "starts": 2}}));
        let o = r.optimum.unwrap();
        assert!(!o.feasible && o.violation.unwrap() > 0.0);
        let least = r
            .evaluations
            .iter()
            .map(|e| e.violation.unwrap())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(o.violation.unwrap(), least);
    }

    #[test]
    fn calibration_recovers_a_known_parameter_and_reports_residuals() {
        // Targets made by the model itself at r_n = 150: the fit must find it.
        let truth = run(
            json!({"speeds_kmh": [60, 100], "variants": ["electromechanical"], "method": "spectral",
            "vehicle": {"preset": "metro-81-717", "overrides": {"variants.electromechanical.r_n": 150}}}),
        );
        let p = |k: usize| truth.pieces[k].indicators["power_total"].value;
        let r = run(json!({"speeds_kmh": [60, 100],
            "calibrate": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 1000}],
                "targets": [{"indicator": "power_total", "speed_kmh": 60, "value": p(0)},
                            {"indicator": "power_total", "speed_kmh": 100, "value": p(1)}],
                "max_evaluations": 60, "starts": 2}}));
        let c = r.calibration.unwrap();
        let rn = c.fitted["variants.electromechanical.r_n"].as_f64().unwrap();
        assert!((rn - 150.0).abs() < 1e-3, "{rn}");
        assert!(
            c.residuals.iter().all(|x| x.relative.abs() < 1e-6),
            "{:?}",
            c.residuals
        );
        assert!(c.at_bound.is_empty());
    }

    #[test]
    fn bad_designs_name_the_field() {
        let cases = [
            (
                json!({"optimize": {"parameters": [], "objective": {"maximize": "power_total"}}}),
                "optimize.parameters",
            ),
            (
                json!({"optimize": {"parameters": [{"path": "body.mass", "min": 3e4, "max": 2e4}], "objective": {"maximize": "power_total"}}}),
                "optimize.parameters[0].max",
            ),
            (
                json!({"optimize": {"parameters": [{"path": "body.mas", "min": 2e4, "max": 3e4}], "objective": {"maximize": "power_total"}}}),
                "optimize.parameters[0].path",
            ),
            (
                json!({"optimize": {"parameters": [{"path": "body.mass", "min": -1, "max": 3e4}], "objective": {"maximize": "power_total"}}}),
                "optimize.parameters[0].min",
            ),
            (
                json!({"optimize": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "objective": {"maximize": "power"}}}),
                "optimize.objective",
            ),
            (
                json!({"optimize": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "objective": {"minimize": "C1"}, "subject_to": ["C9"]}}),
                "optimize.subject_to[0]",
            ),
            (
                json!({"optimize": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "objective": {"minimize": "C1"}, "starts": 0}}),
                "optimize.starts",
            ),
            (
                json!({"calibrate": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "targets": [{"indicator": "C1", "speed_kmh": 60, "value": 0}]}}),
                "calibrate.targets[0].value",
            ),
            (
                json!({"calibrate": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "targets": []}}),
                "calibrate.targets",
            ),
            (
                json!({"sweep": {"parameters": [{"path": "body.mass", "values": [3e4]}]},
                "optimize": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "objective": {"minimize": "C1"}}}),
                "optimize",
            ),
        ];
        for (doc, field) in cases {
            let err = parse_study(doc.to_string().as_bytes()).expect_err(&doc.to_string());
            assert!(err.field.starts_with(field), "{doc}: {err:?}");
        }
        let s = parse_study(br#"{"optimize": {"parameters": [{"path": "body.mass", "min": 2e4, "max": 3e4}], "objective": {"minimize": "C1"}}}"#).unwrap();
        assert_eq!(s.request().method, crate::sim::study::Method::Spectral);
        assert_eq!(s.pieces().len(), 4);
    }
}
