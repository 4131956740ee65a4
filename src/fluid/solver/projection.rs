//! The projection and Helmholtz division, mode by mode (docs/method.md 3):
//!     u_hat = (r_hat - d (d.r_hat)/|d|^2) / (rho/dt + mu lambda),
//! and the divergence it leaves.

use super::FluidSolver;
use crate::fluid::symbols::Symbols;
use crate::parallel::{each_worker, range, Shared};
use rustfft::num_complex::Complex64;

/// The constants of the Helmholtz division: 1/(rho/dt + mu lambda), times the
/// inverse transform's 1/N (`norm`).
#[derive(Clone, Copy)]
pub(super) struct Division {
    pub rho_dt: f64,
    pub mu: f64,
    pub norm: f64,
}

/// Projection and Helmholtz division of kz plane k of the three spectra,
/// layout (j, i): u_hat = (r_hat - d (d.r_hat)/|d|^2) / (rho/dt + mu lambda),
/// with no projection where |d| = 0.
#[allow(clippy::too_many_arguments)]
pub(super) fn project_plane(
    s: &Symbols,
    nx: usize,
    ny: usize,
    k: usize,
    dv: Division,
    sx: &mut [Complex64],
    sy: &mut [Complex64],
    sz: &mut [Complex64],
) {
    // d_x = g_x w_y w_z, d_y = w_x g_y w_z, d_z = w_x w_y g_z: the (j, k)
    // factors once per row, the x factors from contiguous slices
    let (gx, wx, lx) = (&s.g[0][..nx], &s.w[0][..nx], &s.lambda[0][..nx]);
    for j in 0..ny {
        let row = j * nx..(j + 1) * nx;
        let (ax, ay, az) = (s.w[1][j] * s.w[2][k], s.g[1][j] * s.w[2][k], s.w[1][j] * s.g[2][k]);
        let lyz = s.lambda[1][j] + s.lambda[2][k];
        let (rx, ry, rz) = (&mut sx[row.clone()], &mut sy[row.clone()], &mut sz[row]);
        for i in 0..nx {
            let d = [gx[i] * ax, wx[i] * ay, wx[i] * az];
            let inv = dv.norm / (dv.rho_dt + dv.mu * (lx[i] + lyz));
            let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if dd == 0.0 {
                rx[i] *= inv;
                ry[i] *= inv;
                rz[i] *= inv;
            } else {
                let q = (rx[i] * d[0] + ry[i] * d[1] + rz[i] * d[2]) / dd;
                rx[i] = (rx[i] - q * d[0]) * inv;
                ry[i] = (ry[i] - q * d[1]) * inv;
                rz[i] = (rz[i] - q * d[2]) * inv;
            }
        }
    }
}

impl FluidSolver {
    /// The projection and Helmholtz division over whole kz planes, layout (kz, j, i).
    pub(super) fn project_and_divide(&mut self, division: Division) {
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let nparts = self.scratch.len();
        let s = &self.symbols;
        let sp = Shared::each(&mut self.spec);
        each_worker(&mut self.scratch, |t, _| {
            for k in range(nzc, nparts, t) {
                let plane = k * nx * ny..(k + 1) * nx * ny;
                // SAFETY: kz planes are split between the parts
                let (sx, sy, sz) = unsafe { (sp[0].slice(plane.clone()), sp[1].slice(plane.clone()), sp[2].slice(plane)) };
                project_plane(s, nx, ny, k, division, sx, sy, sz);
            }
        });
    }

    /// max over modes of |d . u_hat| relative to |d| |u_hat|: the discrete
    /// divergence G.u relative to the field, computed in Fourier space.
    pub fn relative_divergence(&mut self, u: &[Vec<f64>; 3]) -> f64 {
        self.forward(u);
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let (mut div, mut size) = (0.0f64, 0.0f64);
        for k in 0..nzc {
            for j in 0..ny {
                for i in 0..nx {
                    let n = (k * ny + j) * nx + i;
                    let d = self.symbols.d(i, j, k);
                    let v = [self.spec[0][n], self.spec[1][n], self.spec[2][n]];
                    let g = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
                    let dn = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    div = div.max(g.norm());
                    size = size.max(dn * (v[0].norm() + v[1].norm() + v[2].norm()));
                }
            }
        }
        if size == 0.0 {
            0.0
        } else {
            div / size
        }
    }
}
