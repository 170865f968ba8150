//! A metro trip's speed along time (docs/routes.md): v(t) piecewise linear between knots, so
//! x(t) is piecewise quadratic and both are exact at any instant. A standstill (v = 0 at both
//! ends of a stretch: a dwell) is not stepped: [`SpeedProfile::running`] drops it, and the
//! car's state is carried over it unchanged, so a run steps along the running time alone.
//!
//! [`trapezoidal`] builds the profile of a line from its stations, line speeds, acceleration,
//! braking and dwell times, as speed-profile tools build a timetable's run.

/// Speed against time, piecewise linear; knots strictly increasing in time, speeds ≥ 0.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedProfile {
    /// Knot times, s (strictly increasing).
    t: Vec<f64>,
    /// Speed at each knot, m/s.
    v: Vec<f64>,
    /// Distance run at each knot, m (x = 0 at the first).
    x: Vec<f64>,
}

impl SpeedProfile {
    /// The profile through `(t_s, v_m_s)` knots (at least two, t strictly increasing, v ≥ 0:
    /// the study's checks hold a document to that).
    pub fn new(knots: &[(f64, f64)]) -> SpeedProfile {
        assert!(knots.len() >= 2, "a profile needs two knots");
        let t: Vec<f64> = knots.iter().map(|k| k.0).collect();
        let v: Vec<f64> = knots.iter().map(|k| k.1).collect();
        let mut x = vec![0.0; knots.len()];
        for i in 1..knots.len() {
            // The exact integral of a linear speed over the segment: the trapezoid.
            x[i] = x[i - 1] + 0.5 * (v[i - 1] + v[i]) * (t[i] - t[i - 1]);
        }
        SpeedProfile { t, v, x }
    }

    /// From the first knot to the last, s (dwells included).
    pub fn trip_s(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// The distance run over the whole profile, m.
    pub fn distance_m(&self) -> f64 {
        self.x[self.x.len() - 1]
    }

    /// The highest speed, m/s.
    pub fn top_speed(&self) -> f64 {
        self.v.iter().copied().fold(0.0, f64::max)
    }

    /// The profile without its standstills (segments with v = 0 at both ends), the running
    /// segments joined end to end in running time τ from 0: at each join the car stands
    /// (v = 0), so v(τ) stays continuous and x(τ) runs on from where it stood.
    pub fn running(&self) -> SpeedProfile {
        let mut knots = vec![(0.0, self.v[0])];
        let mut tau = 0.0;
        for i in 1..self.t.len() {
            if self.v[i - 1] == 0.0 && self.v[i] == 0.0 {
                continue;
            }
            tau += self.t[i] - self.t[i - 1];
            knots.push((tau, self.v[i]));
        }
        if knots.len() == 1 {
            // A profile that never moves: one standing instant.
            return SpeedProfile {
                t: vec![0.0, 0.0],
                v: vec![0.0, 0.0],
                x: vec![0.0, 0.0],
            };
        }
        SpeedProfile::new(&knots)
    }

    /// The stretches between stops, (start, end) in time after the first knot: a stop is a
    /// knot inside the profile where the car stands (v = 0). In a running profile each is one
    /// interstation's run, from a station to the next.
    pub fn stretches(&self) -> Vec<(f64, f64)> {
        let last = self.t.len() - 1;
        let mut bounds = vec![0.0];
        bounds.extend(
            (1..last)
                .filter(|&i| self.v[i] == 0.0)
                .map(|i| self.t[i] - self.t[0]),
        );
        bounds.push(self.trip_s());
        bounds.windows(2).map(|w| (w[0], w[1])).collect()
    }

    /// The segment holding time t (clamped to the profile), searched from `hint` on: a run
    /// reads the profile in time order, so the walk is amortized O(1) per sample.
    fn segment(&self, t: f64, hint: usize) -> usize {
        let last = self.t.len() - 2;
        let mut i = hint.min(last);
        while i < last && t > self.t[i + 1] {
            i += 1;
        }
        while i > 0 && t < self.t[i] {
            i -= 1;
        }
        i
    }

    /// Distance and speed at time t after the first knot (clamped to the profile): on
    /// segment i, v = v_i + a·s and x = x_i + v_i·s + a·s²/2, s = t − t_i, exact.
    pub fn at(&self, t: f64) -> (f64, f64) {
        self.at_from(t + self.t[0], 0).1
    }

    fn at_from(&self, t: f64, hint: usize) -> (usize, (f64, f64)) {
        let i = self.segment(t, hint);
        let h = self.t[i + 1] - self.t[i];
        let s = (t - self.t[i]).clamp(0.0, h);
        let a = if h > 0.0 {
            (self.v[i + 1] - self.v[i]) / h
        } else {
            0.0
        };
        let x = self.x[i] + self.v[i] * s + 0.5 * a * s * s;
        (i, (x, self.v[i] + a * s))
    }

    /// Distance at t_k = k·dt after the first knot, k = 0..=steps, m.
    #[cfg(test)]
    pub fn positions(&self, dt: f64, steps: usize) -> Vec<f64> {
        self.on_grid(dt, steps).x_m
    }

    /// Distance and speed at t_k = k·dt after the first knot, k = 0..=steps (the time grid
    /// of a run), read in time order.
    pub fn on_grid(&self, dt: f64, steps: usize) -> OnGrid {
        let mut run = OnGrid {
            x_m: Vec::with_capacity(steps + 1),
            v_m_s: Vec::with_capacity(steps + 1),
        };
        let mut hint = 0;
        for k in 0..=steps {
            let (i, (x, v)) = self.at_from(self.t[0] + k as f64 * dt, hint);
            hint = i;
            run.x_m.push(x);
            run.v_m_s.push(v);
        }
        run
    }
}

/// A run on its time grid t_k = k·dt, k = 0..=steps: computed once for a route study's
/// plan, read by the rails, the harvested power's bins and the series.
#[derive(Debug)]
pub struct OnGrid {
    /// The distance run at each t_k, m.
    pub x_m: Vec<f64>,
    /// The speed at each t_k, m/s.
    pub v_m_s: Vec<f64>,
}

/// A line's run as speed-profile tools make it: from each station, accelerate at `accel`
/// to the interstation's line speed, hold it, brake at `brake` to stop at the next station
/// (a triangle where the interstation is too short to reach the line speed), dwell there
/// `dwell_s[k]` at intermediate station k + 1. Speeds m/s, accelerations m/s².
pub fn trapezoidal(
    stations_m: &[f64],
    line_speed: &[f64],
    (accel, brake): (f64, f64),
    dwell_s: &[f64],
) -> SpeedProfile {
    let mut knots = vec![(0.0, 0.0)];
    let mut t = 0.0;
    for (k, w) in stations_m.windows(2).enumerate() {
        let length = w[1] - w[0];
        let peak = reachable(length, line_speed[k], (accel, brake));
        let (t_accel, t_brake) = (peak / accel, peak / brake);
        let hold = (length - 0.5 * peak * (t_accel + t_brake)) / peak;
        t += t_accel;
        knots.push((t, peak));
        if hold > 0.0 {
            t += hold;
            knots.push((t, peak));
        }
        t += t_brake;
        knots.push((t, 0.0));
        if let Some(&dwell) = dwell_s.get(k).filter(|_| k + 2 < stations_m.len())
            && dwell > 0.0
        {
            t += dwell;
            knots.push((t, 0.0));
        }
    }
    SpeedProfile::new(&knots)
}

/// The highest speed a stretch of `length` m reaches, starting and ending at rest: the line
/// speed, or the triangle's peak sqrt(2·L·a·b/(a + b)) where the line speed is out of reach.
fn reachable(length: f64, line_speed: f64, (a, b): (f64, f64)) -> f64 {
    let peak = (2.0 * length * a * b / (a + b)).sqrt();
    line_speed.min(peak)
}

#[cfg(test)]
mod tests;
