//! A study's `route` (docs/routes.md): a metro line's run instead of `speeds_kmh`, either
//! generated from stations, line speeds, acceleration, braking and dwells, or given as a
//! recorder's speed profile. Read here into a [`Route`] (the speed profile of
//! [`crate::sim::route`]), each field checked with an error naming it.

use std::fmt;

use serde::de::{SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use utoipa::ToSchema;

use super::bounds::{DT_RANGE_S, MAX_SAMPLES, MAX_WARMUP_S, MIN_SAMPLES, SPEED_RANGE_KMH};
use super::check::validate_track;
use super::request::StudyRequest;
use crate::sim::error::{InputError, non_negative, positive};
use crate::sim::route::{SpeedProfile, trapezoidal};
use crate::sim::track::spec::TrackSpec;

/// Default acceleration out of a station, m/s² (docs/routes.md: metro cars start at about
/// 1.0–1.3 m/s²).
pub const DEFAULT_ACCELERATION_M_S2: f64 = 1.0;
/// Default service braking into a station, m/s².
pub const DEFAULT_BRAKING_M_S2: f64 = 1.0;
/// Default dwell at an intermediate station, s.
pub const DEFAULT_DWELL_S: f64 = 20.0;
/// Largest acceleration or braking rate, m/s² (an emergency brake is about 2.5–3).
pub const MAX_RATE_M_S2: f64 = 3.0;
/// Most stations, and most points of a given profile.
pub const MAX_STATIONS: usize = 200;
pub const MAX_PROFILE_POINTS: usize = 100_000;
/// Longest line, m.
pub const MAX_LINE_M: f64 = 200_000.0;
/// Longest dwell, s.
pub const MAX_DWELL_S: f64 = 3600.0;
/// Most sections of a line.
pub const MAX_SECTIONS: usize = 100;

/// `route` as a study writes it: the generated form (`stations_m` and what goes with it) or
/// the given one (`profile`), never both; `trips_per_day` with either.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"stations_m": [0, 1200, 2500, 4000], "line_speed_kmh": 80, "dwell_s": 25, "trips_per_day": 120}))]
pub struct RouteSpec {
    /// Station positions along the line, m: strictly increasing, at least two.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stations_m: Option<Vec<f64>>,
    /// Line speed, km/h: one for the whole line, or one per interstation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line_speed_kmh: Option<OneOrEach>,
    /// Acceleration out of each station, m/s² (default 1.0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_m_s2: Option<f64>,
    /// Service braking into each station, m/s² (default 1.0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub braking_m_s2: Option<f64>,
    /// Dwell at each intermediate station, s: one for all, or one per intermediate station
    /// (default 20). Not stepped: the car stands, its state carried over unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dwell_s: Option<OneOrEach>,
    /// A speed profile as a train's recorder gives it, linear between points: t strictly
    /// increasing, speeds ≥ 0. Instead of `stations_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<ProfilePoint>>,
    /// Trips a car makes in a day, for the energy per day (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trips_per_day: Option<f64>,
    /// Stretches of the line with a track of their own, in order and apart; elsewhere the
    /// study's `track`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sections: Option<Vec<SectionSpec>>,
}

/// A stretch of the line with a track of its own (e.g. a standard spectrum's class).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"from_m": 1200, "to_m": 2500, "track": {"kind": "random", "spectrum": "fra-4"}}))]
pub struct SectionSpec {
    /// Where it starts, m along the run from the line's start (the first station, or where
    /// a given profile starts).
    pub from_m: f64,
    /// Where it ends, m (past `from_m`, at most the line's length).
    pub to_m: f64,
    /// Its track: random (the paper's spectrum or a standard one), harmonic or bump (a bump's
    /// `start_m` defaults to the section's start).
    pub track: TrackSpec,
}

/// One point of a given speed profile.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ProfilePoint {
    pub t_s: f64,
    pub speed_kmh: f64,
}

/// One number for every interstation (or station), or one each.
#[derive(Clone, Debug, PartialEq, Serialize, ToSchema)]
#[serde(untagged)]
pub enum OneOrEach {
    One(f64),
    Each(Vec<f64>),
}

// A number or a list of numbers, read by the deserializer it is given so that an error keeps
// its path (serde's untagged enum names neither).
impl<'de> Deserialize<'de> for OneOrEach {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<OneOrEach, D::Error> {
        struct Entry;
        impl<'de> Visitor<'de> for Entry {
            type Value = OneOrEach;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or a list of numbers")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<OneOrEach, E> {
                Ok(OneOrEach::One(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<OneOrEach, E> {
                Ok(OneOrEach::One(v as f64))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<OneOrEach, E> {
                Ok(OneOrEach::One(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<OneOrEach, A::Error> {
                let mut out = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    out.push(v);
                }
                Ok(OneOrEach::Each(out))
            }
        }
        d.deserialize_any(Entry)
    }
}

impl OneOrEach {
    /// `n` values, each checked by `check` at its path (`field`, or `field[k]` in a list).
    fn spread(
        &self,
        field: &str,
        n: usize,
        check: impl Fn(&str, f64) -> Result<f64, InputError>,
    ) -> Result<Vec<f64>, InputError> {
        match self {
            OneOrEach::One(v) => Ok(vec![check(field, *v)?; n]),
            OneOrEach::Each(each) if each.len() != n => Err(InputError::new(
                field,
                format!("lists {} values; one, or one each of the {n}", each.len()),
            )),
            OneOrEach::Each(each) => each
                .iter()
                .enumerate()
                .map(|(k, &v)| check(&format!("{field}[{k}]"), v))
                .collect(),
        }
    }
}

/// A validated route: the trip's speed profile, its running part and the trips per day.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// The whole trip, dwells included.
    pub trip: SpeedProfile,
    /// The trip without its standstills: what a run steps through.
    pub running: SpeedProfile,
    pub trips_per_day: Option<f64>,
    /// The stretches of the line with a track of their own, in order.
    pub sections: Vec<SectionSpec>,
    /// The highest speed the document names, km/h (the line speed, or the profile's top):
    /// the random track is synthesized at its spacing, v·dt, fine enough for every speed.
    pub top_kmh: f64,
}

impl Route {
    /// The time steps the running part takes at `dt`: the last step reaches its end.
    pub fn steps(&self, dt: f64) -> usize {
        // A running time of a whole number of steps takes that many, not one more for the
        // rounding of its quotient.
        (self.running.trip_s() / dt * (1.0 - 1e-12)).ceil() as usize
    }
}

/// The route of `spec`, every field checked (errors name it under `route`), its defaults
/// written into `spec` (the request echoes them); `dt` the study's time step.
pub fn resolve(spec: &mut RouteSpec, dt: f64) -> Result<Route, InputError> {
    let trip = match (&spec.stations_m, &spec.profile) {
        (Some(_), Some(_)) => {
            return Err(InputError::new(
                "route.profile",
                "a route is generated from `stations_m` or given as a `profile`, not both",
            ));
        }
        (None, Some(points)) => {
            given_form_only(spec)?;
            given(points)?
        }
        (Some(_), None) => generated(spec)?,
        (None, None) => {
            return Err(InputError::new(
                "route",
                "needs `stations_m` (a generated run) or `profile` (a given one)",
            ));
        }
    };
    if let Some(n) = spec.trips_per_day {
        positive("route.trips_per_day", n)?;
        within("route.trips_per_day", n, 1e4)?;
    }
    let top_kmh = top_kmh(spec);
    if top_kmh < SPEED_RANGE_KMH.0 {
        return Err(InputError::new(
            "route",
            format!(
                "its top speed {top_kmh} km/h is below {} km/h",
                SPEED_RANGE_KMH.0
            ),
        ));
    }
    let running = trip.running();
    let sections = spec.sections.clone().unwrap_or_default();
    check_sections(&sections, running.distance_m())?;
    let route = Route {
        trip,
        running,
        trips_per_day: spec.trips_per_day,
        sections,
        top_kmh,
    };
    check_running(&route, dt)?;
    Ok(route)
}

/// The highest speed of a checked route document, km/h.
fn top_kmh(spec: &RouteSpec) -> f64 {
    let given = spec.profile.iter().flatten().map(|p| p.speed_kmh);
    let line = match &spec.line_speed_kmh {
        Some(OneOrEach::One(v)) => vec![*v],
        Some(OneOrEach::Each(each)) => each.clone(),
        None => Vec::new(),
    };
    given.chain(line).fold(0.0, f64::max)
}

/// A request's route, resolved (its defaults written into the request), and the request
/// made the route's: no speeds of its own, its record the running time after the warm-up.
pub(super) fn route_of(request: &mut StudyRequest) -> Result<Option<Route>, InputError> {
    let dt = request.dt_s;
    let Some(spec) = request.route.as_mut() else {
        return Ok(None);
    };
    if !(DT_RANGE_S.0..=DT_RANGE_S.1).contains(&dt) {
        // The step is checked with the rest; the route's steps wait for a usable one.
        return Ok(None);
    }
    let route = resolve(spec, dt)?;
    let steps = route.steps(dt);
    if steps + 1 < MIN_SAMPLES {
        return Err(InputError::new(
            "route",
            format!(
                "the car runs {:.3} s: {} samples at dt_s = {dt} s, fewer than the \
                 {MIN_SAMPLES} a record needs",
                route.running.trip_s(),
                steps + 1
            ),
        ));
    }
    let warmup = (request.warmup_s / dt).round();
    if !(0.0..=MAX_WARMUP_S / dt).contains(&warmup) || warmup as usize + MIN_SAMPLES > steps + 1 {
        return Err(InputError::new(
            "warmup_s",
            format!(
                "the route runs {:.1} s; its warm-up {} s must leave a record of at least \
                 {MIN_SAMPLES} steps (and be at most {MAX_WARMUP_S} s)",
                route.running.trip_s(),
                request.warmup_s
            ),
        ));
    }
    let samples = steps + 1 - warmup as usize;
    if let Some(given) = request.route_samples.filter(|&n| n != samples) {
        return Err(InputError::new(
            "samples",
            format!(
                "a route records its whole running time, {samples} samples here, not {given}: \
                 leave `samples` out"
            ),
        ));
    }
    request.speeds_kmh = Vec::new();
    request.samples = samples;
    Ok(Some(route))
}

/// Each section within the line, after the one before it, its track one a section can
/// have and checked as the study's is.
fn check_sections(sections: &[SectionSpec], length: f64) -> Result<(), InputError> {
    if sections.len() > MAX_SECTIONS {
        let why = format!("lists {} sections; at most {MAX_SECTIONS}", sections.len());
        return Err(InputError::new("route.sections", why));
    }
    for (k, s) in sections.iter().enumerate() {
        let at = |f: &str| format!("route.sections[{k}].{f}");
        non_negative(&at("from_m"), s.from_m)?;
        let fail = |f: &str, why: String| Err(InputError::new(at(f), why));
        if !(s.to_m.is_finite() && s.to_m > s.from_m) {
            return fail(
                "to_m",
                format!("{} m is not past from_m, {} m", s.to_m, s.from_m),
            );
        }
        if s.to_m > length {
            return fail(
                "to_m",
                format!("{} m is past the line's end at {length} m", s.to_m),
            );
        }
        if k > 0 && s.from_m < sections[k - 1].to_m {
            let before = sections[k - 1].to_m;
            let why = format!(
                "{} m is inside the section before (to {before} m): sections are in order and apart",
                s.from_m
            );
            return fail("from_m", why);
        }
        if matches!(s.track, TrackSpec::Measured { .. }) {
            let why = "a section's own track is random, harmonic or bump; a measured profile \
                       is the whole line's `track`";
            return fail("track", why.to_string());
        }
        validate_track(&s.track).map_err(|e| e.within(&at("track")))?;
    }
    Ok(())
}

/// The car must move, and its running time fit one record.
fn check_running(route: &Route, dt: f64) -> Result<(), InputError> {
    if route.running.distance_m() <= 0.0 {
        return Err(InputError::new("route", "the car never moves"));
    }
    let steps = route.steps(dt);
    if steps + 1 > MAX_SAMPLES {
        return Err(InputError::new(
            "route",
            format!(
                "the car runs {:.0} s: {} steps at dt_s = {dt} s, more than the {MAX_SAMPLES} \
                 samples a record holds; run the line in parts, or with a longer dt_s",
                route.running.trip_s(),
                steps + 1
            ),
        ));
    }
    Ok(())
}

/// The generated form's fields have no meaning beside a given profile.
fn given_form_only(spec: &RouteSpec) -> Result<(), InputError> {
    let generated = [
        ("line_speed_kmh", spec.line_speed_kmh.is_some()),
        ("acceleration_m_s2", spec.acceleration_m_s2.is_some()),
        ("braking_m_s2", spec.braking_m_s2.is_some()),
        ("dwell_s", spec.dwell_s.is_some()),
    ];
    match generated.iter().find(|(_, given)| *given) {
        Some((name, _)) => Err(InputError::new(
            format!("route.{name}"),
            "belongs to a generated route (`stations_m`); a given `profile` holds its own speeds",
        )),
        None => Ok(()),
    }
}

fn given(points: &[ProfilePoint]) -> Result<SpeedProfile, InputError> {
    if points.len() < 2 || points.len() > MAX_PROFILE_POINTS {
        return Err(InputError::new(
            "route.profile",
            format!("lists {} points; 2–{MAX_PROFILE_POINTS}", points.len()),
        ));
    }
    let mut knots = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        let at = |f: &str| format!("route.profile[{k}].{f}");
        non_negative(&at("t_s"), p.t_s)?;
        within(&at("t_s"), p.t_s, 1e6)?;
        non_negative(&at("speed_kmh"), p.speed_kmh)?;
        within(&at("speed_kmh"), p.speed_kmh, SPEED_RANGE_KMH.1)?;
        if k > 0 && p.t_s <= points[k - 1].t_s {
            return Err(InputError::new(
                at("t_s"),
                format!(
                    "{} s is not after the previous point's {} s: t must strictly increase",
                    p.t_s,
                    points[k - 1].t_s
                ),
            ));
        }
        knots.push((p.t_s, p.speed_kmh / 3.6));
    }
    Ok(SpeedProfile::new(&knots))
}

fn generated(spec: &mut RouteSpec) -> Result<SpeedProfile, InputError> {
    let stations = spec.stations_m.as_deref().unwrap_or_default();
    check_stations(stations)?;
    let stretches = stations.len() - 1;
    let line = spec.line_speed_kmh.as_ref().ok_or_else(|| {
        InputError::new(
            "route.line_speed_kmh",
            "a generated route needs its line speed (one, or one per interstation)",
        )
    })?;
    let speeds = line.spread("route.line_speed_kmh", stretches, |f, v| {
        positive(f, v)?;
        let (lo, hi) = SPEED_RANGE_KMH;
        match (lo..=hi).contains(&v) {
            true => Ok(v / 3.6),
            false => Err(InputError::new(
                f,
                format!("{v} km/h is outside {lo}–{hi} km/h"),
            )),
        }
    })?;
    let rate = |field: &str, v: f64| {
        positive(field, v)?;
        within(field, v, MAX_RATE_M_S2)
    };
    let accel = *spec
        .acceleration_m_s2
        .get_or_insert(DEFAULT_ACCELERATION_M_S2);
    let brake = *spec.braking_m_s2.get_or_insert(DEFAULT_BRAKING_M_S2);
    rate("route.acceleration_m_s2", accel)?;
    rate("route.braking_m_s2", brake)?;
    let dwell = spec.dwell_s.get_or_insert(OneOrEach::One(DEFAULT_DWELL_S));
    let dwell = dwell.spread("route.dwell_s", stretches - 1, |f, v| {
        non_negative(f, v)?;
        within(f, v, MAX_DWELL_S)
    })?;
    Ok(trapezoidal(stations, &speeds, (accel, brake), &dwell))
}

fn check_stations(stations: &[f64]) -> Result<(), InputError> {
    if stations.len() < 2 || stations.len() > MAX_STATIONS {
        return Err(InputError::new(
            "route.stations_m",
            format!("lists {} stations; 2–{MAX_STATIONS}", stations.len()),
        ));
    }
    for (k, &x) in stations.iter().enumerate() {
        let field = format!("route.stations_m[{k}]");
        non_negative(&field, x)?;
        within(&field, x, MAX_LINE_M)?;
        if k > 0 && x <= stations[k - 1] {
            return Err(InputError::new(
                field,
                format!(
                    "{x} m is not past the previous station's {} m: stations must strictly \
                     increase",
                    stations[k - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// `v` at most `hi` (its sign is checked before).
fn within(field: &str, v: f64, hi: f64) -> Result<f64, InputError> {
    match v <= hi {
        true => Ok(v),
        false => Err(InputError::new(field, format!("{v} is more than {hi}"))),
    }
}
