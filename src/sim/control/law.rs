//! What a law sets the load resistance to (docs/control.md §2). Velocities are upward, at the
//! absorber's point: v_body of the body, v_bogie of the bogie, v_rel = v_body − v_bogie the
//! rate of extension. The absorber resists extension with the force f = c·v_rel on the body
//! (downward for v_rel > 0), c = k_e²/(R_a + R_n) quasi-statically, so it can give a wanted
//! force f only when f·v_rel > 0, and then by c = f/v_rel within [c_min, c_max].

use crate::sim::car::vehicle::Absorber;

/// A law with its gains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// R_n = r_min when v_body·v_rel > d², r_max when it is below −d², else as it was (d the
    /// deadband, m/s; with d = 0: r_min when the product is positive, else r_max).
    SkyhookOnOff { deadband: f64 },
    /// R_n = r, held.
    Constant { r: f64 },
    /// The wanted force f = α·c_sky·v_body − (1 − α)·c_ground·v_bogie: skyhook (α = 1; a
    /// damper to the sky, −c_sky·v_body on the body), groundhook (α = 0; −c_ground·v_bogie on
    /// the bogie, which the absorber pushes with −f) and their blend, the hybrid law.
    Blend { sky: f64, ground: f64, alpha: f64 },
}

/// The range a law works in: R_n in [r_min, r_max], and the machine that turns it into damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawBounds {
    pub k_e: f64,
    pub r_a: f64,
    pub r_min: f64,
    pub r_max: f64,
    /// The damping at r_max and at r_min, once (a law reads them at every step).
    c_min: f64,
    c_max: f64,
}

impl LawBounds {
    pub fn new(ab: &Absorber, r_min: f64, r_max: f64) -> LawBounds {
        LawBounds::of(ab.k_e, ab.r_a, r_min, r_max)
    }

    fn of(k_e: f64, r_a: f64, r_min: f64, r_max: f64) -> LawBounds {
        let damping = |r: f64| k_e * k_e / (r_a + r);
        LawBounds {
            k_e,
            r_a,
            r_min,
            r_max,
            c_min: damping(r_max),
            c_max: damping(r_min),
        }
    }

    /// Quasi-static damping at load resistance r.
    pub fn damping(&self, r: f64) -> f64 {
        self.k_e * self.k_e / (self.r_a + r)
    }
}

/// What a law measures at one absorber (after the sensor lag).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sensed {
    pub v_body: f64,
    pub v_bogie: f64,
}

impl Sensed {
    pub fn v_rel(&self) -> f64 {
        self.v_body - self.v_bogie
    }
}

impl Law {
    /// The load resistance until the next control instant, `was` the one held until now.
    pub fn resistance(&self, s: &Sensed, b: &LawBounds, was: f64) -> f64 {
        let v_rel = s.v_rel();
        match *self {
            Law::SkyhookOnOff { deadband } => {
                let (product, band) = (s.v_body * v_rel, deadband * deadband);
                if product > band {
                    b.r_min
                } else if product < -band || band == 0.0 {
                    b.r_max
                } else {
                    was
                }
            }
            Law::Constant { r } => r,
            Law::Blend { sky, ground, alpha } => {
                let wanted = alpha * sky * s.v_body - (1.0 - alpha) * ground * s.v_bogie;
                // v_rel = 0 (also the start from rest) makes the product 0: the least damping.
                if wanted * v_rel <= 0.0 {
                    return b.r_max;
                }
                let c = (wanted / v_rel).clamp(b.c_min, b.c_max);
                (b.k_e * b.k_e / c - b.r_a).clamp(b.r_min, b.r_max)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const B: LawBounds = LawBounds {
        k_e: 2000.0,
        r_a: 10.0,
        r_min: 10.0,
        r_max: 1000.0,
        c_min: 2000.0 * 2000.0 / 1010.0,
        c_max: 2000.0 * 2000.0 / 20.0,
    };

    fn sensed(v_body: f64, v_bogie: f64) -> Sensed {
        Sensed { v_body, v_bogie }
    }

    #[test]
    fn on_off_switches_on_the_sign_of_the_body_and_relative_velocities() {
        let law = Law::SkyhookOnOff { deadband: 0.0 };
        for was in [B.r_min, B.r_max] {
            assert_eq!(law.resistance(&sensed(0.1, 0.0), &B, was), B.r_min);
            assert_eq!(law.resistance(&sensed(0.1, 0.3), &B, was), B.r_max);
            assert_eq!(law.resistance(&sensed(-0.1, -0.3), &B, was), B.r_max);
            assert_eq!(law.resistance(&sensed(-0.1, 0.2), &B, was), B.r_min);
            assert_eq!(law.resistance(&sensed(0.0, 0.2), &B, was), B.r_max);
        }
    }

    /// With a deadband d the product v_body·v_rel must pass ±d² to switch; within the band
    /// R_n stays where it was.
    #[test]
    fn a_deadband_keeps_the_resistance_inside_the_band() {
        let law = Law::SkyhookOnOff { deadband: 0.1 };
        // The product 0.1·0.05 = 0.005 lies inside ±0.01.
        let inside = sensed(0.1, 0.05);
        assert_eq!(law.resistance(&inside, &B, B.r_min), B.r_min);
        assert_eq!(law.resistance(&inside, &B, B.r_max), B.r_max);
        // 0.2·0.2 = 0.04 > 0.01 and −0.2·0.2 < −0.01 switch whatever was held.
        assert_eq!(law.resistance(&sensed(0.2, 0.0), &B, B.r_max), B.r_min);
        assert_eq!(law.resistance(&sensed(0.2, 0.4), &B, B.r_min), B.r_max);
    }

    #[test]
    fn skyhook_gives_the_wanted_force_inside_the_range_and_clips_outside() {
        let sky = 20_000.0;
        let law = Law::Blend {
            sky,
            ground: 0.0,
            alpha: 1.0,
        };
        // v_body = 0.1, v_rel = 0.2: c = 10 000 N·s/m, inside [c_min, c_max] = [3960, 200 000].
        let r = law.resistance(&sensed(0.1, -0.1), &B, B.r_max);
        assert!((B.damping(r) * 0.2 - sky * 0.1).abs() < 1e-6, "{r}");
        // A tiny relative velocity asks for more than c_max: r_min.
        assert_eq!(
            law.resistance(&sensed(0.1, 0.099_999), &B, B.r_max),
            B.r_min
        );
        // Opposite signs: the absorber cannot push, the least damping.
        assert_eq!(law.resistance(&sensed(0.1, 0.2), &B, B.r_min), B.r_max);
        assert_eq!(law.resistance(&sensed(0.0, 0.0), &B, B.r_min), B.r_max);
    }

    #[test]
    fn groundhook_damps_the_bogie_when_the_absorber_can_push_against_it() {
        let law = Law::Blend {
            sky: 0.0,
            ground: 20_000.0,
            alpha: 0.0,
        };
        // Bogie moving up (0.1) while the gap closes (v_rel < 0): the absorber pulls it down.
        let r = law.resistance(&sensed(-0.1, 0.1), &B, B.r_max);
        // The force on the bogie is −c·v_rel... wanted −c_ground·v_bogie: c·0.2 = 2000 N.
        assert!((B.damping(r) * 0.2 - 20_000.0 * 0.1).abs() < 1e-6, "{r}");
        // Bogie moving up while the gap opens: pushing would speed it up.
        assert_eq!(law.resistance(&sensed(0.3, 0.1), &B, B.r_min), B.r_max);
    }

    #[test]
    fn hybrid_is_skyhook_at_one_and_groundhook_at_zero() {
        let hybrid = |alpha| Law::Blend {
            sky: 20_000.0,
            ground: 15_000.0,
            alpha,
        };
        let sky = Law::Blend {
            sky: 20_000.0,
            ground: 0.0,
            alpha: 1.0,
        };
        let ground = Law::Blend {
            sky: 0.0,
            ground: 15_000.0,
            alpha: 0.0,
        };
        for s in [sensed(0.1, -0.1), sensed(-0.1, 0.1), sensed(0.05, 0.3)] {
            assert_eq!(
                hybrid(1.0).resistance(&s, &B, 0.0),
                sky.resistance(&s, &B, 0.0)
            );
            assert_eq!(
                hybrid(0.0).resistance(&s, &B, 0.0),
                ground.resistance(&s, &B, 0.0)
            );
        }
    }
}
