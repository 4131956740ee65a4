//! The baffle (docs/method.md 9): a plane of points at z = z_b that seals
//! the box's cross-section around the tube, so the periodic box becomes a
//! closed loop through the tube. Points on the half-spacing lattice
//! x = (i + 1/2) h/2, y = (j + 1/2) h/2 (i outer, j inner), kept outside the
//! tube's radius; each is tethered to its initial position with kappa_bf, and
//! has no other force term.

use super::terms::{Structure, Tethers};
use crate::scene::{BafflePart, Part, Scene};

/// Where the baffle's points are in the structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaffleGeometry {
    /// index of its first point (after the tube's)
    pub first: usize,
    pub count: usize,
    /// its plane, cm
    pub z_b: f64,
}

impl BaffleGeometry {
    pub fn range(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.count
    }
}

/// Appends the baffle's points, weights and tethers to a tube's structure.
pub fn append(structure: &mut Structure, s: &Scene, b: &BafflePart) -> BaffleGeometry {
    let radius = s.tube().map_or(0.0, |t| t.radius);
    let z_b = s.baffle_z().expect("a baffle needs a tube");
    let hh = 0.5 * s.spacing();
    let (cx, cy) = (0.5 * s.lx, 0.5 * s.ly);
    let first = structure.points.len();
    for i in 0..2 * s.nx {
        let x = (i as f64 + 0.5) * hh;
        for j in 0..2 * s.ny {
            let y = (j as f64 + 0.5) * hh;
            if (x - cx).powi(2) + (y - cy).powi(2) >= radius * radius {
                structure.points.push([x, y, z_b]);
            }
        }
    }
    let count = structure.points.len() - first;
    let x0 = structure.points[first..].to_vec();
    structure.initial.extend_from_slice(&x0);
    structure.weight.extend(std::iter::repeat_n(hh * hh, count));
    structure.tethers.push(Tethers {
        name: BafflePart::NAME.into(),
        stiffness: b.kappa_bf,
        points: (first as u32..(first + count) as u32).collect(),
        target: x0,
    });
    BaffleGeometry { first, count, z_b }
}

/// Mean, most negative and most positive z - z_b of the baffle's points, cm.
pub fn displacement(points: &[[f64; 3]], g: &BaffleGeometry) -> (f64, f64, f64) {
    let (mut sum, mut lo, mut hi) = (0.0, f64::INFINITY, f64::NEG_INFINITY);
    for p in &points[g.range()] {
        let dz = p[2] - g.z_b;
        sum += dz;
        lo = lo.min(dz);
        hi = hi.max(dz);
    }
    if g.count == 0 {
        return (0.0, 0.0, 0.0);
    }
    (sum / g.count as f64, lo, hi)
}
