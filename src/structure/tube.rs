//! The open elastic tube (METHOD.md section 4, paper section 2): M2 rings of M1
//! points, point (k1, k2) at index k1*M1 + k2, with four spring families, two
//! bending families and a tether on every point.

use super::terms::{Bend, BendingFamily, Spring, SpringFamily, SpringLaw, Structure, Tethers};
use crate::scene::{BendingRest, Scene};
use std::f64::consts::PI;

/// Where the tube's points sit, for the pumping and the diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct TubeGeometry {
    /// points around
    pub m1: usize,
    /// rings along the axis
    pub m2: usize,
    /// cm
    pub radius: f64,
    pub length: f64,
    /// the fixed initial axis (Lx/2, Ly/2), cm
    pub axis: [f64; 2],
    /// left end z_s = (Lz - L)/2, cm
    pub z_start: f64,
    /// axial spacing L/(M2 - 1), cm
    pub ds: f64,
    /// arc spacing 2 pi R/M1, cm
    pub dr: f64,
}

impl TubeGeometry {
    pub fn from_scene(s: &Scene) -> TubeGeometry {
        TubeGeometry {
            m1: s.m1,
            m2: s.m2,
            radius: s.radius,
            length: s.length,
            axis: [s.lx / 2.0, s.ly / 2.0],
            z_start: (s.lz - s.length) / 2.0,
            ds: s.length / (s.m2 - 1) as f64,
            dr: 2.0 * PI * s.radius / s.m1 as f64,
        }
    }

    #[inline]
    pub fn index(&self, k1: usize, k2: usize) -> usize {
        k1 * self.m1 + k2
    }

    /// Angle of the points k2 around, rad.
    #[inline]
    pub fn theta(&self, k2: usize) -> f64 {
        2.0 * PI * k2 as f64 / self.m1 as f64
    }

    /// Axial position of ring k1 at t = 0, cm.
    #[inline]
    pub fn z0(&self, k1: usize) -> f64 {
        self.z_start + k1 as f64 * self.ds
    }

    pub fn initial_points(&self) -> Vec<[f64; 3]> {
        let mut x = Vec::with_capacity(self.m1 * self.m2);
        for k1 in 0..self.m2 {
            for k2 in 0..self.m1 {
                let t = self.theta(k2);
                x.push([self.radius * t.cos() + self.axis[0], self.radius * t.sin() + self.axis[1], self.z0(k1)]);
            }
        }
        x
    }
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The tube's points and force terms; only the terms with non-zero stiffness.
pub fn build(s: &Scene) -> (Structure, TubeGeometry) {
    let g = TubeGeometry::from_scene(s);
    let (m1, m2) = (g.m1, g.m2);
    let x0 = g.initial_points();
    let w = g.dr * g.ds;
    let mut springs = Vec::new();
    if s.kappa_s != 0.0 {
        let family = |name: &str, pairs: Vec<(usize, usize)>| SpringFamily {
            name: name.to_string(),
            law: SpringLaw::RestLength,
            stiffness: s.kappa_s,
            // rest length = the initial length (hoop: the chord, not dr)
            springs: pairs
                .into_iter()
                .map(|(a, b)| Spring { a: a as u32, b: b as u32, length: dist(&x0[a], &x0[b]), w })
                .collect(),
        };
        let mut axial = Vec::new();
        let mut hoop = Vec::new();
        let mut helix_up = Vec::new();
        let mut helix_down = Vec::new();
        for k1 in 0..m2 {
            for k2 in 0..m1 {
                hoop.push((g.index(k1, k2), g.index(k1, (k2 + 1) % m1)));
                if k1 + 1 < m2 {
                    axial.push((g.index(k1, k2), g.index(k1 + 1, k2)));
                    helix_up.push((g.index(k1, k2), g.index(k1 + 1, (k2 + 1) % m1)));
                    helix_down.push((g.index(k1, k2), g.index(k1 + 1, (k2 + m1 - 1) % m1)));
                }
            }
        }
        springs.push(family("axial", axial));
        springs.push(family("hoop", hoop));
        springs.push(family("helical+", helix_up));
        springs.push(family("helical-", helix_down));
    }
    let mut bending = Vec::new();
    if s.kappa_b != 0.0 {
        let family = |name: &str, d: f64, triples: Vec<(usize, usize, usize)>| BendingFamily {
            name: name.to_string(),
            stiffness: s.kappa_b,
            bends: triples
                .into_iter()
                .map(|(a, b, c)| {
                    let b0 = match s.bending_rest {
                        BendingRest::Initial => std::array::from_fn(|q| x0[a][q] - 2.0 * x0[b][q] + x0[c][q]),
                        BendingRest::Straight => [0.0; 3],
                    };
                    Bend { a: a as u32, b: b as u32, c: c as u32, b0, w_over_d4: w / d.powi(4) }
                })
                .collect(),
        };
        let mut axial = Vec::new();
        let mut hoop = Vec::new();
        for k1 in 0..m2 {
            for k2 in 0..m1 {
                if k1 >= 1 && k1 + 1 < m2 {
                    axial.push((g.index(k1 - 1, k2), g.index(k1, k2), g.index(k1 + 1, k2)));
                }
                hoop.push((g.index(k1, (k2 + m1 - 1) % m1), g.index(k1, k2), g.index(k1, (k2 + 1) % m1)));
            }
        }
        bending.push(family("axial", g.ds, axial));
        bending.push(family("hoop", g.dr, hoop));
    }
    // Every point is tethered; non-pumping targets stay at X0, which holds the ends.
    let tethers = (s.kappa_t != 0.0).then(|| Tethers {
        stiffness: s.kappa_t,
        points: (0..x0.len() as u32).collect(),
        target: x0.clone(),
    });
    let structure = Structure {
        points: x0.clone(),
        initial: x0.clone(),
        weight: vec![w; x0.len()],
        springs,
        bending,
        tethers,
    };
    (structure, g)
}
