//! The open elastic tube (docs/method.md 4, paper section 2): M2 rings of M1
//! points, point (k1, k2) at index k1*M1 + k2, with four spring families, two
//! bending families and a tether on every point.

use super::terms::{Bend, BendingFamily, Spring, SpringFamily, SpringLaw, Structure, Tethers};
use crate::scene::{BendingRest, Part, Scene, TubePart};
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
    /// The tube of a scene's tube part (None: the scene has no tube).
    pub fn from_scene(s: &Scene) -> Option<TubeGeometry> {
        let t = s.tube()?;
        Some(TubeGeometry {
            m1: t.m1,
            m2: t.m2,
            radius: t.radius,
            length: t.length,
            axis: [s.lx / 2.0, s.ly / 2.0],
            z_start: (s.lz - t.length) / 2.0,
            ds: t.length / (t.m2 - 1) as f64,
            dr: 2.0 * PI * t.radius / t.m1 as f64,
        })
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
pub fn build(s: &Scene, t: &TubePart) -> (Structure, TubeGeometry) {
    let g = TubeGeometry::from_scene(s).expect("a scene with a tube part");
    let (m1, m2) = (g.m1, g.m2);
    let x0 = g.initial_points();
    let w = g.dr * g.ds;
    let mut springs = Vec::new();
    if t.kappa_s != 0.0 {
        let family = |name: &str, pairs: Vec<(usize, usize)>| SpringFamily {
            name: name.to_string(),
            law: SpringLaw::RestLength,
            stiffness: t.kappa_s,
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
    if t.kappa_b != 0.0 {
        let family = |name: &str, d: f64, triples: Vec<(usize, usize, usize)>| BendingFamily {
            name: name.to_string(),
            stiffness: t.kappa_b,
            bends: triples
                .into_iter()
                .map(|(a, b, c)| {
                    let b0 = match t.bending_rest {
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
    let tethers = (t.kappa_t != 0.0)
        .then(|| Tethers {
            name: TubePart::NAME.into(),
            stiffness: t.kappa_t,
            points: (0..x0.len() as u32).collect(),
            target: x0.clone(),
        })
        .into_iter()
        .collect();
    let structure = Structure { points: x0.clone(), initial: x0.clone(), weight: vec![w; x0.len()], springs, bending, tethers };
    (structure, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::circle;

    fn jiggle(x: &mut [[f64; 3]], amount: f64) {
        let mut s = 99u64;
        for p in x.iter_mut() {
            for v in p.iter_mut() {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                *v += amount * ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5);
            }
        }
    }

    /// F_k = -(dE/dX_k)/w_k by central differences, at a few points of every kind
    /// (both end rings, next to them, the interior).
    fn check_against_energy(st: &Structure, x: &[[f64; 3]], probe: &[usize]) {
        let mut force = vec![[0.0; 3]; x.len()];
        st.compute_forces(x, &mut force);
        let scale = force.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 1.0, "the test needs real forces ({scale})");
        let mut y = x.to_vec();
        let eps = 1e-6;
        for &k in probe {
            for q in 0..3 {
                let x0 = y[k][q];
                y[k][q] = x0 + eps;
                let ep = st.energy(&y);
                y[k][q] = x0 - eps;
                let em = st.energy(&y);
                y[k][q] = x0;
                let fd = -(ep - em) / (2.0 * eps) / st.weight[k];
                assert!(
                    (force[k][q] - fd).abs() <= 1e-6 * scale,
                    "point {k} component {q}: force {} vs -grad E/w {fd}",
                    force[k][q]
                );
            }
        }
    }

    #[test]
    fn forces_are_minus_the_energy_gradient() {
        for rest in [BendingRest::Initial, BendingRest::Straight] {
            let mut s = Scene::fast();
            s.tube_mut().unwrap().bending_rest = rest;
            let (mut st, g) = build(&s, s.tube().unwrap());
            // targets off X0 so the tethers pull too
            for t in &mut st.tethers {
                jiggle(&mut t.target, 0.05);
            }
            let mut x = st.initial.clone();
            jiggle(&mut x, 0.05);
            let m1 = g.m1;
            let probe: Vec<usize> = [0, 1, 2, g.m2 / 2, g.m2 - 2, g.m2 - 1]
                .iter()
                .flat_map(|&k1| [g.index(k1, 0), g.index(k1, m1 - 1), g.index(k1, m1 / 3)])
                .collect();
            check_against_energy(&st, &x, &probe);
        }
        let c = Scene::circle();
        let st = circle::build(&c, c.circle_part().unwrap());
        let mut x = st.initial.clone();
        jiggle(&mut x, 0.01);
        check_against_energy(&st, &x, &[0, 1, 200, 401]);
    }

    #[test]
    fn the_initial_tube_is_force_free() {
        let s = Scene::paper();
        let t = s.tube().unwrap().clone();
        let (st, _) = build(&s, &t);
        let mut force = vec![[0.0; 3]; st.len()];
        st.compute_forces(&st.initial, &mut force);
        let worst = force.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        // rounding of the rest lengths only: compare with one spring's scale kappa_s/l0
        assert!(worst < 1e-9 * t.kappa_s, "largest force at rest {worst} dyne/cm^2");
        // and the literal B0 = 0 squeezes the hoops inward by about kappa_b/R^3
        let (st, g) = build(&s, &TubePart { bending_rest: BendingRest::Straight, ..t.clone() });
        st.compute_forces(&st.initial, &mut force);
        let k = g.index(g.m2 / 2, 0); // at theta = 0 inward is -x
        let want = t.kappa_b / t.radius.powi(3);
        assert!(force[k][0] < 0.0 && (force[k][0].abs() - want).abs() < 0.05 * want, "{} vs {want}", force[k][0]);
    }

    #[test]
    fn circle_force_is_kappa_c_times_the_second_difference() {
        let s = Scene::circle();
        let st = circle::build(&s, s.circle_part().unwrap());
        assert_eq!(st.len(), 402);
        let n = st.len();
        let part = s.circle_part().unwrap();
        let ds = 2.0 * PI * part.radius / n as f64;
        let mut f = vec![[0.0; 3]; n];
        st.compute_forces(&st.initial, &mut f);
        for k in [0, 100, 401] {
            let (a, b, c) = (st.initial[(k + n - 1) % n], st.initial[k], st.initial[(k + 1) % n]);
            for q in 0..2 {
                let want = part.kappa_c * (a[q] - 2.0 * b[q] + c[q]) / (ds * ds);
                assert!((f[k][q] - want).abs() < 1e-9 * want.abs().max(1.0));
            }
        }
    }
}
