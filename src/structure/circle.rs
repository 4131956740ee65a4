//! The 2-D circle of the paper's Fig. 2 (docs/method.md 8): N points on a ring
//! of radius R, joined by zero-rest-length springs, F = kappa_c d2X/ds2.

use super::terms::{Spring, SpringFamily, SpringLaw, Structure};
use crate::scene::{CirclePart, Scene};
use std::f64::consts::PI;

/// N = round(2 pi R/(h/2)) unless the scene fixes it.
pub fn point_count(s: &Scene, c: &CirclePart) -> usize {
    if c.n != 0 {
        c.n
    } else {
        (2.0 * PI * c.radius / (0.5 * s.spacing())).round() as usize
    }
}

pub fn build(s: &Scene, c: &CirclePart) -> Structure {
    let n = point_count(s, c);
    let r = c.radius;
    let ds = 2.0 * PI * r / n as f64;
    let w = ds * s.spacing();
    let x0: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            [r * t.cos() + s.lx / 2.0, r * t.sin() + s.ly / 2.0, 0.0]
        })
        .collect();
    let springs = vec![SpringFamily {
        name: "membrane".into(),
        law: SpringLaw::ZeroRest,
        stiffness: c.kappa_c,
        springs: (0..n).map(|k| Spring { a: k as u32, b: ((k + 1) % n) as u32, length: ds, w }).collect(),
    }];
    Structure { points: x0.clone(), initial: x0, weight: vec![w; n], springs, bending: Vec::new(), tethers: Vec::new() }
}

/// Enclosed area by the shoelace formula, cm^2.
pub fn area(points: &[[f64; 3]]) -> f64 {
    let n = points.len();
    let mut a = 0.0;
    for k in 0..n {
        let (p, q) = (&points[k], &points[(k + 1) % n]);
        a += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * a
}
