//! The regularised 4-point delta function, its stencils, spreading and
//! interpolation (docs/method.md 2).

use crate::grid::Grid;
use crate::parallel::avx2_dispatch;
use rayon::prelude::*;

/// Peskin's 4-point kernel phi(r), r in units of h, as docs/method.md 2 writes it:
/// the reference the stencils' weights are tested against (they evaluate the
/// same function at four offsets with one square root, see `axis`).
#[inline]
pub fn phi(r: f64) -> f64 {
    let r = r.abs();
    if r <= 1.0 {
        (3.0 - 2.0 * r + (1.0 + 4.0 * r - 4.0 * r * r).sqrt()) / 8.0
    } else if r <= 2.0 {
        // both radicands are 2 - (2r - 1)^2 or 2 - (2r - 3)^2 >= 1 on their ranges
        (5.0 - 2.0 * r - (-7.0 + 12.0 * r - 4.0 * r * r).sqrt()) / 8.0
    } else {
        0.0
    }
}

/// The 4 x 4 x 4 nodes a point touches and the kernel's weights on them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stencil {
    /// wrapped node indices in x, y, z
    pub ix: [u32; 4],
    pub iy: [u32; 4],
    pub iz: [u32; 4],
    /// phi at the offsets, per direction (dimensionless; the product sums to 1)
    pub wx: [f64; 4],
    pub wy: [f64; 4],
    pub wz: [f64; 4],
}

avx2_dispatch! {
/// The four nodes and weights of one direction. With r = X/h - floor(X/h) in
/// [0, 1) the offsets are 1 + r, r, 1 - r, 2 - r, and both branches of phi
/// share one radicand there, 1 + 4r - 4r^2 = q^2:
///     phi(1 + r) = (3 - 2r - q)/8,  phi(r) = (3 - 2r + q)/8,
///     phi(1 - r) = (1 + 2r + q)/8,  phi(2 - r) = (1 + 2r - q)/8,
/// one square root instead of four (the algebra is exact; the rounding differs
/// from `phi` at each offset by an ulp or so, and the four still sum to 1 to
/// rounding: a test). One wrap (a division) instead of four.
fn axis(x: f64, h: f64, n: usize) -> ([u32; 4], [f64; 4]) {
    let s = x / h;
    let fl = s.floor();
    let r = s - fl;
    let q = (1.0 + 4.0 * r - 4.0 * r * r).sqrt();
    let w = [(3.0 - 2.0 * r - q) / 8.0, (3.0 - 2.0 * r + q) / 8.0, (1.0 + 2.0 * r + q) / 8.0, (1.0 + 2.0 * r - q) / 8.0];
    let f = fl as i64 - 1;
    let first = if f >= 0 && (f as usize) < n { f as usize } else { Grid::wrap(f, n) };
    let mut idx = [0u32; 4];
    if first + 4 <= n {
        // the common case: four nodes in a row
        for (q, i) in idx.iter_mut().enumerate() {
            *i = (first + q) as u32;
        }
    } else {
        for (q, i) in idx.iter_mut().enumerate() {
            // (n < 4, e.g. the one node of a 2-D grid's z, wraps more than once)
            let mut node = first + q;
            while node >= n {
                node -= n;
            }
            *i = node as u32;
        }
    }
    (idx, w)
}
}

impl Stencil {
    /// The stencil of a point at (unwrapped) position `x`: nodes floor(X/h)-1 .. floor(X/h)+2.
    #[inline]
    pub fn at(grid: &Grid, x: &[f64; 3]) -> Stencil {
        let (ix, wx) = axis(x[0], grid.h, grid.nx);
        let (iy, wy) = axis(x[1], grid.h, grid.ny);
        let (iz, wz) = axis(x[2], grid.h, grid.nz);
        Stencil { ix, iy, iz, wx, wy, wz }
    }
}

/// Fills `stencils` with the stencils of `points` (no allocation when sized).
pub fn compute_stencils(grid: &Grid, points: &[[f64; 3]], stencils: &mut Vec<Stencil>) {
    stencils.clear();
    stencils.extend(points.iter().map(|x| Stencil::at(grid, x)));
}

/// As [`compute_stencils`], split over `threads` parts (`stencils` keeps its
/// length between steps, so nothing is allocated).
pub fn compute_stencils_parallel(grid: &Grid, points: &[[f64; 3]], stencils: &mut Vec<Stencil>, threads: usize) {
    if threads <= 1 || points.len() < 256 {
        return compute_stencils(grid, points, stencils);
    }
    stencils.resize(points.len(), Stencil::default());
    let chunk = points.len().div_ceil(threads);
    stencils.par_chunks_mut(chunk).zip(points.par_chunks(chunk)).for_each(|(s, p)| {
        for (s, x) in s.iter_mut().zip(p) {
            *s = Stencil::at(grid, x);
        }
    });
}

mod interpolate;
mod spread;
#[cfg(test)]
mod tests;

pub use interpolate::*;
pub use spread::*;
