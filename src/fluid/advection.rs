//! First-order upwind advection A(u), explicit (METHOD.md section 3).
//!
//! For component c and direction j: u_j (u_c(x) - u_c(x - h e_j))/h when
//! u_j(x) > 0, else u_j (u_c(x + h e_j) - u_c(x))/h; u_j at the node itself, and
//! the forward branch at u_j = 0 (section 6).

use crate::grid::Grid;
use crate::parallel::avx2_dispatch;

/// One upwind term u_j * (one-sided difference of u_c) * (1/h), without a
/// branch: for u_j > 0 the forward part is exactly zero and vice versa, so the
/// value is bit-for-bit the branching form's.
#[inline(always)]
pub fn upwind(uj: f64, back: f64, here: f64, fwd: f64, inv_h: f64) -> f64 {
    let (pos, neg) = if uj > 0.0 { (uj, 0.0) } else { (0.0, uj) };
    pos * (here - back) * inv_h + neg * (fwd - here) * inv_h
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

avx2_dispatch! {
/// A(u)_c for all three components along the line (i, j), written into
/// `out[c]` (length Nz each). The upwind choice depends only on u_j at the
/// node, so it is made once for the three components.
pub fn advect_line(grid: &Grid, nb: Neighbours, u: &[Vec<f64>; 3], out: &mut [Vec<f64>; 3]) {
    let nz = grid.nz;
    let inv_h = 1.0 / grid.h;
    let line = |c: usize, at: usize| &u[c][at..at + nz];
    let (ux, uy, uz) = (line(0, nb.here), line(1, nb.here), line(2, nb.here));
    for (c, o) in out.iter_mut().enumerate() {
        let here = line(c, nb.here);
        let (xm, xp, ym, yp) = (line(c, nb.xm), line(c, nb.xp), line(c, nb.ym), line(c, nb.yp));
        let o = &mut o[..nz];
        let term = |k: usize, km: usize, kp: usize| {
            upwind(ux[k], xm[k], here[k], xp[k], inv_h)
                + upwind(uy[k], ym[k], here[k], yp[k], inv_h)
                + upwind(uz[k], here[km], here[k], here[kp], inv_h)
        };
        // the ends wrap; the interior runs over equal-length shifted slices, so
        // it has no bounds checks or index arithmetic and vectorises
        o[0] = term(0, nz - 1, if nz > 1 { 1 } else { 0 });
        if nz > 2 {
            let m = nz - 2;
            let (zm, z0, zp) = (&here[..m], &here[1..m + 1], &here[2..]);
            let (vx, vy, vz) = (&ux[1..m + 1], &uy[1..m + 1], &uz[1..m + 1]);
            let (xm, xp, ym, yp) = (&xm[1..m + 1], &xp[1..m + 1], &ym[1..m + 1], &yp[1..m + 1]);
            let o = &mut o[1..m + 1];
            for k in 0..m {
                o[k] = upwind(vx[k], xm[k], z0[k], xp[k], inv_h)
                    + upwind(vy[k], ym[k], z0[k], yp[k], inv_h)
                    + upwind(vz[k], zm[k], z0[k], zp[k], inv_h);
            }
        }
        if nz > 1 {
            o[nz - 1] = term(nz - 1, nz - 2, 0);
        }
    }
}
}
