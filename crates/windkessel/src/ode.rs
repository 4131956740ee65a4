//! The exact step of the Windkessel with the flow Q held over the step (the
//! co-simulation contract: canInterpolateInputs = false), so that the FMU itself
//! is never the unstable part of a coupling: any step size is exact.
//!
//! - C_v = 0: C dp_a/dt = Q - p_a/R, p_v = 0:
//!   p_a(t+h) = QR + (p_a - QR) exp(-h/(RC)).
//! - C_v > 0: C dp_a/dt = Q - d/R, C_v dp_v/dt = d/R - Q with d = p_a - p_v.
//!   The volume V = C p_a + C_v p_v is constant (a sealed loop) and
//!   dd/dt = (Q - d/R)/C_s, C_s = C C_v/(C + C_v) (the two compliances in series):
//!   d(t+h) = QR + (d - QR) exp(-h/(R C_s)); p_a = (V + C_v d)/(C + C_v),
//!   p_v = (V - C d)/(C + C_v).

/// The bed: compliances and resistance (CGS).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bed {
    pub c: f64,
    pub r: f64,
    /// 0 = no venous compliance
    pub c_v: f64,
}

/// The state: arterial and venous pressure, dyne/cm^2.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pressures {
    pub p_a: f64,
    pub p_v: f64,
}

impl Bed {
    /// The time constant of the bed's one mode: R C, or R C_s with a venous compliance.
    pub fn tau(&self) -> f64 {
        if self.c_v == 0.0 {
            self.r * self.c
        } else {
            self.r * self.c * self.c_v / (self.c + self.c_v)
        }
    }

    /// Advances by h with the flow q held.
    pub fn step(&self, s: Pressures, q: f64, h: f64) -> Pressures {
        // 1 - exp(-h/tau) without cancellation for short steps
        let relax = -(-h / self.tau()).exp_m1();
        let qr = q * self.r;
        if self.c_v == 0.0 {
            Pressures { p_a: s.p_a + (qr - s.p_a) * relax, p_v: 0.0 }
        } else {
            let v = self.c * s.p_a + self.c_v * s.p_v;
            let d0 = s.p_a - s.p_v;
            let d = d0 + (qr - d0) * relax;
            let sum = self.c + self.c_v;
            Pressures { p_a: (v + self.c_v * d) / sum, p_v: (v - self.c * d) / sum }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small explicit Euler steps of the ODE converge to the exact step.
    fn euler(bed: &Bed, mut s: Pressures, q: f64, h: f64, n: usize) -> Pressures {
        let dt = h / n as f64;
        for _ in 0..n {
            let flow_r = (s.p_a - s.p_v) / bed.r;
            s.p_a += dt * (q - flow_r) / bed.c;
            if bed.c_v > 0.0 {
                s.p_v += dt * (flow_r - q) / bed.c_v;
            }
        }
        s
    }

    #[test]
    fn exact_step_matches_the_ode() {
        for bed in [Bed { c: 0.05, r: 10.0, c_v: 0.0 }, Bed { c: 0.05, r: 10.0, c_v: 0.2 }] {
            let s0 = Pressures { p_a: 3.0, p_v: if bed.c_v > 0.0 { -1.0 } else { 0.0 } };
            let exact = bed.step(s0, 2.0, 0.7);
            let approx = euler(&bed, s0, 2.0, 0.7, 200_000);
            assert!((exact.p_a - approx.p_a).abs() < 1e-4, "{bed:?}: {exact:?} vs {approx:?}");
            assert!((exact.p_v - approx.p_v).abs() < 1e-4, "{bed:?}: {exact:?} vs {approx:?}");
        }
    }

    #[test]
    fn one_step_equals_many() {
        let bed = Bed { c: 1e-3, r: 1000.0, c_v: 0.01 };
        let s0 = Pressures { p_a: 100.0, p_v: 5.0 };
        let one = bed.step(s0, 1.5, 2.0);
        let mut many = s0;
        for _ in 0..1000 {
            many = bed.step(many, 1.5, 0.002);
        }
        assert!((one.p_a - many.p_a).abs() < 1e-9 * one.p_a.abs().max(1.0));
        assert!((one.p_v - many.p_v).abs() < 1e-9 * one.p_a.abs().max(1.0));
    }
}
