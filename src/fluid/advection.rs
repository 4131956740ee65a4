//! First-order upwind advection A(u), explicit (METHOD.md section 3).
//!
//! For component c and direction j: u_j (u_c(x) - u_c(x - h e_j))/h when
//! u_j(x) > 0, else u_j (u_c(x + h e_j) - u_c(x))/h; u_j at the node itself, and
//! the forward branch at u_j = 0 (section 6).

use crate::grid::Grid;

/// One upwind term u_j * (one-sided difference of u_c) * (1/h).
#[inline(always)]
pub fn upwind(uj: f64, back: f64, here: f64, fwd: f64, inv_h: f64) -> f64 {
    if uj > 0.0 {
        uj * (here - back) * inv_h
    } else {
        uj * (fwd - here) * inv_h
    }
}

/// Offsets of the six neighbour lines of line (i, j) (line = fixed i, j; z runs).
#[derive(Clone, Copy, Debug)]
pub struct Neighbours {
    pub here: usize,
    pub xm: usize,
    pub xp: usize,
    pub ym: usize,
    pub yp: usize,
}

impl Neighbours {
    #[inline]
    pub fn of(grid: &Grid, i: usize, j: usize) -> Neighbours {
        let (nx, ny, nz) = (grid.nx, grid.ny, grid.nz);
        let line = |i: usize, j: usize| (i * ny + j) * nz;
        Neighbours {
            here: line(i, j),
            xm: line((i + nx - 1) % nx, j),
            xp: line((i + 1) % nx, j),
            ym: line(i, (j + ny - 1) % ny),
            yp: line(i, (j + 1) % ny),
        }
    }
}

/// A(u)_c along the line (i, j), written into `out` (length Nz).
#[inline]
pub fn advect_line(grid: &Grid, nb: Neighbours, u: &[Vec<f64>; 3], c: usize, out: &mut [f64]) {
    let nz = grid.nz;
    let inv_h = 1.0 / grid.h;
    let uc = &u[c];
    let (ux, uy, uz) = (&u[0][nb.here..nb.here + nz], &u[1][nb.here..nb.here + nz], &u[2][nb.here..nb.here + nz]);
    let here = &uc[nb.here..nb.here + nz];
    let (xm, xp) = (&uc[nb.xm..nb.xm + nz], &uc[nb.xp..nb.xp + nz]);
    let (ym, yp) = (&uc[nb.ym..nb.ym + nz], &uc[nb.yp..nb.yp + nz]);
    for k in 0..nz {
        let km = if k == 0 { nz - 1 } else { k - 1 };
        let kp = if k + 1 == nz { 0 } else { k + 1 };
        let a = upwind(ux[k], xm[k], here[k], xp[k], inv_h)
            + upwind(uy[k], ym[k], here[k], yp[k], inv_h)
            + upwind(uz[k], here[km], here[k], here[kp], inv_h);
        out[k] = a;
    }
}
