//! Points, weights and force terms, each with its discrete energy; the force on
//! a point is minus the energy's gradient divided by the point's weight
//! (docs/method.md 4), so forces are the exact gradient by construction.

use serde::{Deserialize, Serialize};

/// How a spring's energy depends on its length.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SpringLaw {
    /// (kappa/2)(|Xa - Xb|/l0 - 1)^2 w, l0 the rest length.
    RestLength,
    /// (kappa/2)|Xa - Xb|^2 w / D^2: zero rest length, D the material spacing
    /// (the circle's kappa_c d2X/ds2).
    ZeroRest,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spring {
    pub a: u32,
    pub b: u32,
    /// rest length l0 (RestLength) or material spacing D (ZeroRest), cm
    pub length: f64,
    /// energy weight w (material area), cm^2
    pub w: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpringFamily {
    pub name: String,
    pub law: SpringLaw,
    /// kappa_s (g/s^2) or kappa_c
    pub stiffness: f64,
    pub springs: Vec<Spring>,
}

/// A bending triple a, b, c: energy (kappa_b/2)|Xa - 2Xb + Xc - B0|^2 w / D^4.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bend {
    pub a: u32,
    pub b: u32,
    pub c: u32,
    /// rest second difference, cm
    pub b0: [f64; 3],
    /// w / D^4, cm^-2
    pub w_over_d4: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BendingFamily {
    pub name: String,
    /// kappa_b, g cm^2/s^2
    pub stiffness: f64,
    pub bends: Vec<Bend>,
}

/// Tethers F = kappa (Z - X) of the listed points to targets Z (the tube's
/// move with the pumping; the baffle's stay at X0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tethers {
    /// which part they hold (`tube`, `baffle`)
    pub name: String,
    /// dyne/cm^3
    pub stiffness: f64,
    pub points: Vec<u32>,
    /// current target of each tethered point, cm
    pub target: Vec<[f64; 3]>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// current (unwrapped) positions X, cm
    pub points: Vec<[f64; 3]>,
    /// initial positions X0, cm
    pub initial: Vec<[f64; 3]>,
    /// material area of each point, w (cm^2; circle: ds h)
    pub weight: Vec<f64>,
    pub springs: Vec<SpringFamily>,
    pub bending: Vec<BendingFamily>,
    /// one family per part that tethers its points
    pub tethers: Vec<Tethers>,
}

#[inline]
fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

impl Structure {
    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The index in `tethers` of a part's tether family, by name.
    pub fn tether_family(&self, name: &str) -> Option<usize> {
        self.tethers.iter().position(|t| t.name == name)
    }

    /// Sets `force` (force density on the wall, dyne/cm^2) to minus the energy
    /// gradient of every term at positions `x`, divided by the point's weight.
    pub fn compute_forces(&self, x: &[[f64; 3]], force: &mut [[f64; 3]]) {
        for f in force.iter_mut() {
            *f = [0.0; 3];
        }
        // Accumulate -grad E first, then divide by w once.
        for fam in &self.springs {
            let k = fam.stiffness;
            if k == 0.0 {
                continue;
            }
            for s in &fam.springs {
                let (a, b) = (s.a as usize, s.b as usize);
                let d = sub(&x[a], &x[b]);
                // g = dE/dXa / d (a scalar times d), so grad_a = g d, grad_b = -g d
                let g = match fam.law {
                    SpringLaw::RestLength => {
                        let len = norm(&d);
                        k * (len / s.length - 1.0) / (s.length * len) * s.w
                    }
                    SpringLaw::ZeroRest => k * s.w / (s.length * s.length),
                };
                for q in 0..3 {
                    force[a][q] -= g * d[q];
                    force[b][q] += g * d[q];
                }
            }
        }
        for fam in &self.bending {
            let k = fam.stiffness;
            if k == 0.0 {
                continue;
            }
            for t in &fam.bends {
                let (a, b, c) = (t.a as usize, t.b as usize, t.c as usize);
                let mut s = [0.0; 3];
                for q in 0..3 {
                    s[q] = k * t.w_over_d4 * (x[a][q] - 2.0 * x[b][q] + x[c][q] - t.b0[q]);
                }
                for q in 0..3 {
                    force[a][q] -= s[q];
                    force[b][q] += 2.0 * s[q];
                    force[c][q] -= s[q];
                }
            }
        }
        for (f, w) in force.iter_mut().zip(&self.weight) {
            f.iter_mut().for_each(|v| *v /= w);
        }
        for t in &self.tethers {
            for (&p, z) in t.points.iter().zip(&t.target) {
                let p = p as usize;
                for q in 0..3 {
                    force[p][q] += t.stiffness * (z[q] - x[p][q]);
                }
            }
        }
    }

    /// The discrete energy of every term at positions `x`, erg (per unit length in 2-D).
    pub fn energy(&self, x: &[[f64; 3]]) -> f64 {
        let mut e = 0.0;
        for fam in &self.springs {
            for s in &fam.springs {
                let d = sub(&x[s.a as usize], &x[s.b as usize]);
                e += match fam.law {
                    SpringLaw::RestLength => 0.5 * fam.stiffness * (norm(&d) / s.length - 1.0).powi(2) * s.w,
                    SpringLaw::ZeroRest => {
                        0.5 * fam.stiffness * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * s.w / (s.length * s.length)
                    }
                };
            }
        }
        for fam in &self.bending {
            for t in &fam.bends {
                let (a, b, c) = (&x[t.a as usize], &x[t.b as usize], &x[t.c as usize]);
                let mut s2 = 0.0;
                for q in 0..3 {
                    let s = a[q] - 2.0 * b[q] + c[q] - t.b0[q];
                    s2 += s * s;
                }
                e += 0.5 * fam.stiffness * s2 * t.w_over_d4;
            }
        }
        for t in &self.tethers {
            for (&p, z) in t.points.iter().zip(&t.target) {
                let d = sub(z, &x[p as usize]);
                e += 0.5 * t.stiffness * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * self.weight[p as usize];
            }
        }
        e
    }
}
