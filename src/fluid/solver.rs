//! Transforms, projection and Helmholtz division (METHOD.md section 3):
//!     (rho/dt - mu L) u^{n+1} + G p = rho u^n/dt - rho A(u^n) + f^n,  G.u^{n+1} = 0
//! solved mode by mode:
//!     u_hat = (r_hat - d (d.r_hat)/|d|^2) / (rho/dt + mu lambda).
//!
//! Layout: real fields (i*Ny + j)*Nz + k; spectra (i*Ny + j)*Nzc + kz with
//! Nzc = Nz/2 + 1 (real-to-complex along the contiguous z lines, then complex
//! transforms along y and x through a transposed scratch block). Every plan and
//! buffer is made in `new`; `step` allocates nothing.

use super::advection::{advect_line, Neighbours};
use super::symbols::Symbols;
use crate::grid::Grid;
use crate::scene::{Advection, Scheme};
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

pub struct FluidSolver {
    pub grid: Grid,
    nzc: usize,
    pub symbols: Symbols,
    pub rho: f64,
    pub mu: f64,
    pub advection: Advection,
    r2c: Option<Arc<dyn RealToComplex<f64>>>,
    c2r: Option<Arc<dyn ComplexToReal<f64>>>,
    fft_x: Arc<dyn Fft<f64>>,
    ifft_x: Arc<dyn Fft<f64>>,
    fft_y: Arc<dyn Fft<f64>>,
    ifft_y: Arc<dyn Fft<f64>>,
    /// the three spectra (right-hand side, then the new velocity)
    spec: [Vec<Complex64>; 3],
    line: Vec<f64>,
    advect: Vec<f64>,
    real_scratch: Vec<Complex64>,
    block: Vec<Complex64>,
    fft_scratch: Vec<Complex64>,
}

impl FluidSolver {
    pub fn new(grid: Grid, scheme: Scheme, rho: f64, mu: f64, advection: Advection) -> FluidSolver {
        let (nx, ny, nz) = (grid.nx, grid.ny, grid.nz);
        let nzc = nz / 2 + 1;
        let symbols = Symbols::new(scheme, [nx, ny, nz], [nx, ny, nzc], grid.h);
        let mut rp = RealFftPlanner::<f64>::new();
        // Nz = 1 (2-D): the z "transform" is the identity, done by hand.
        let (r2c, c2r) = if nz > 1 { (Some(rp.plan_fft_forward(nz)), Some(rp.plan_fft_inverse(nz))) } else { (None, None) };
        let mut cp = FftPlanner::<f64>::new();
        let fft_x = cp.plan_fft_forward(nx);
        let ifft_x = cp.plan_fft_inverse(nx);
        let fft_y = cp.plan_fft_forward(ny);
        let ifft_y = cp.plan_fft_inverse(ny);
        let real_scratch_len = match (&r2c, &c2r) {
            (Some(a), Some(b)) => a.get_scratch_len().max(b.get_scratch_len()),
            _ => 0,
        };
        let fft_scratch_len = [&fft_x, &ifft_x, &fft_y, &ifft_y]
            .iter()
            .map(|p| p.get_inplace_scratch_len())
            .max()
            .unwrap_or(0);
        let nspec = nx * ny * nzc;
        FluidSolver {
            grid,
            nzc,
            symbols,
            rho,
            mu,
            advection,
            r2c,
            c2r,
            fft_x,
            ifft_x,
            fft_y,
            ifft_y,
            spec: std::array::from_fn(|_| vec![Complex64::new(0.0, 0.0); nspec]),
            line: vec![0.0; nz],
            advect: vec![0.0; nz],
            real_scratch: vec![Complex64::new(0.0, 0.0); real_scratch_len],
            block: vec![Complex64::new(0.0, 0.0); nx.max(ny) * nzc],
            fft_scratch: vec![Complex64::new(0.0, 0.0); fft_scratch_len],
        }
    }

    /// Advances u^n to u^{n+1} in place, with the spread force f^n (dyne/cm^3).
    pub fn step(&mut self, u: &mut [Vec<f64>; 3], f: &[Vec<f64>; 3], dt: f64) {
        let grid = self.grid;
        let (nx, ny, nz) = (grid.nx, grid.ny, grid.nz);
        let rho = self.rho;
        let rho_dt = rho / dt;
        let advect = self.advection != Advection::Off;
        let mut advect_sum = [0.0f64; 3];
        // Right-hand side r = rho u/dt - rho A(u) + f, fused with the z transforms.
        for c in 0..3 {
            for i in 0..nx {
                for j in 0..ny {
                    let nb = Neighbours::of(&grid, i, j);
                    let at = nb.here;
                    if advect {
                        advect_line(&grid, nb, u, c, &mut self.advect);
                    }
                    let (uc, fc) = (&u[c][at..at + nz], &f[c][at..at + nz]);
                    for k in 0..nz {
                        let a = if advect { self.advect[k] } else { 0.0 };
                        advect_sum[c] += a;
                        self.line[k] = rho_dt * uc[k] - rho * a + fc[k];
                    }
                    let out = (i * ny + j) * self.nzc;
                    forward_z(&self.r2c, &mut self.line, &mut self.spec[c][out..out + self.nzc], &mut self.real_scratch);
                }
            }
            self.transform_xy(c, true);
        }
        if self.advection == Advection::UpwindMomentumConserving {
            // Removing A's box mean only changes the k = 0 coefficient:
            // its transform there is the sum over the nodes.
            for c in 0..3 {
                self.spec[c][0] += Complex64::new(rho * advect_sum[c], 0.0);
            }
        }
        self.project_and_divide(dt);
        let scale = 1.0 / grid.len() as f64;
        for c in 0..3 {
            self.transform_xy(c, false);
            for i in 0..nx {
                for j in 0..ny {
                    let at = (i * ny + j) * nz;
                    let from = (i * ny + j) * self.nzc;
                    let out = &mut u[c][at..at + nz];
                    inverse_z(&self.c2r, &mut self.spec[c][from..from + self.nzc], out, &mut self.real_scratch);
                    for v in out.iter_mut() {
                        *v *= scale;
                    }
                }
            }
        }
    }

    /// The mode-by-mode projection and Helmholtz division.
    fn project_and_divide(&mut self, dt: f64) {
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let rho_dt = self.rho / dt;
        let mu = self.mu;
        let s = &self.symbols;
        let [sx, sy, sz] = &mut self.spec;
        for i in 0..nx {
            for j in 0..ny {
                let base = (i * ny + j) * nzc;
                for k in 0..nzc {
                    let n = base + k;
                    let d = s.d(i, j, k);
                    let inv = 1.0 / (rho_dt + mu * s.lambda(i, j, k));
                    let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    if dd == 0.0 {
                        sx[n] *= inv;
                        sy[n] *= inv;
                        sz[n] *= inv;
                    } else {
                        let q = (sx[n] * d[0] + sy[n] * d[1] + sz[n] * d[2]) / dd;
                        sx[n] = (sx[n] - q * d[0]) * inv;
                        sy[n] = (sy[n] - q * d[1]) * inv;
                        sz[n] = (sz[n] - q * d[2]) * inv;
                    }
                }
            }
        }
    }

    /// Complex transforms along y and x of spectrum c (forward or inverse).
    fn transform_xy(&mut self, c: usize, forward: bool) {
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let (fy, fx) = if forward { (&self.fft_y, &self.fft_x) } else { (&self.ifft_y, &self.ifft_x) };
        let spec = &mut self.spec[c];
        let block = &mut self.block;
        // y: for each x-plane, gather the (j, kz) block transposed to kz-major lines.
        if ny > 1 {
            for i in 0..nx {
                let plane = &mut spec[i * ny * nzc..(i + 1) * ny * nzc];
                for j in 0..ny {
                    for k in 0..nzc {
                        block[k * ny + j] = plane[j * nzc + k];
                    }
                }
                fy.process_with_scratch(&mut block[..ny * nzc], &mut self.fft_scratch);
                for j in 0..ny {
                    for k in 0..nzc {
                        plane[j * nzc + k] = block[k * ny + j];
                    }
                }
            }
        }
        // x: for each y, gather the (i, kz) block.
        if nx > 1 {
            for j in 0..ny {
                for i in 0..nx {
                    let at = (i * ny + j) * nzc;
                    for k in 0..nzc {
                        block[k * nx + i] = spec[at + k];
                    }
                }
                fx.process_with_scratch(&mut block[..nx * nzc], &mut self.fft_scratch);
                for i in 0..nx {
                    let at = (i * ny + j) * nzc;
                    for k in 0..nzc {
                        spec[at + k] = block[k * nx + i];
                    }
                }
            }
        }
    }

    /// Transforms of the real fields `u` into the spectra (unnormalised).
    pub fn forward(&mut self, u: &[Vec<f64>; 3]) {
        let (nx, ny, nz) = (self.grid.nx, self.grid.ny, self.grid.nz);
        for c in 0..3 {
            for l in 0..nx * ny {
                self.line.copy_from_slice(&u[c][l * nz..(l + 1) * nz]);
                let out = l * self.nzc;
                forward_z(&self.r2c, &mut self.line, &mut self.spec[c][out..out + self.nzc], &mut self.real_scratch);
            }
            self.transform_xy(c, true);
        }
    }

    /// Exactly the transforms of one step (three forward, three inverse) on the
    /// solver's own buffers, for the bench's FFT floor. Leaves `u` untouched.
    pub fn run_transforms_only(&mut self, u: &[Vec<f64>; 3]) {
        self.forward(u);
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        for c in 0..3 {
            self.transform_xy(c, false);
            for l in 0..nx * ny {
                let from = l * self.nzc;
                inverse_z(&self.c2r, &mut self.spec[c][from..from + self.nzc], &mut self.line, &mut self.real_scratch);
            }
        }
    }

    /// max over modes of |d . u_hat| / max |u_hat|: the discrete divergence G.u
    /// relative to the field, computed in Fourier space.
    pub fn relative_divergence(&mut self, u: &[Vec<f64>; 3]) -> f64 {
        self.forward(u);
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let (mut div, mut size) = (0.0f64, 0.0f64);
        for i in 0..nx {
            for j in 0..ny {
                for k in 0..nzc {
                    let n = (i * ny + j) * nzc + k;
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

fn forward_z(plan: &Option<Arc<dyn RealToComplex<f64>>>, line: &mut [f64], out: &mut [Complex64], scratch: &mut [Complex64]) {
    match plan {
        Some(p) => p.process_with_scratch(line, out, scratch).expect("sizes fixed at plan time"),
        None => out[0] = Complex64::new(line[0], 0.0),
    }
}

fn inverse_z(plan: &Option<Arc<dyn ComplexToReal<f64>>>, spec: &mut [Complex64], out: &mut [f64], scratch: &mut [Complex64]) {
    // As irfft does: the imaginary parts of the self-conjugate bins are dropped
    // (after the x/y inverses they are rounding, not exactly zero).
    spec[0].im = 0.0;
    let nz = out.len();
    if nz % 2 == 0 {
        spec[nz / 2].im = 0.0;
    }
    match plan {
        Some(p) => p.process_with_scratch(spec, out, scratch).expect("sizes fixed at plan time"),
        None => out[0] = spec[0].re,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_field(grid: &Grid, seed: u64) -> [Vec<f64>; 3] {
        let mut s = seed;
        std::array::from_fn(|_| {
            (0..grid.len())
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                })
                .collect()
        })
    }

    #[test]
    fn projection_leaves_divergence_zero_for_both_schemes() {
        for (nz, grid) in [(16, Grid::new(8, 8, 16, 0.25)), (1, Grid::new(16, 16, 1, 0.125))] {
            for scheme in [Scheme::Typical, Scheme::VolumeConserved] {
                let mut solver = FluidSolver::new(grid, scheme, 1.0, 0.01, Advection::Upwind);
                let mut u = random_field(&grid, 7);
                if nz == 1 {
                    u[2].iter_mut().for_each(|v| *v = 0.0);
                }
                let before = solver.relative_divergence(&u);
                let f = random_field(&grid, 11);
                solver.step(&mut u, &f, 0.001);
                let after = solver.relative_divergence(&u);
                assert!(before > 1e-3, "{scheme:?}: random field should diverge ({before})");
                assert!(after < 1e-13, "{scheme:?} nz={nz}: divergence {after} after projection");
            }
        }
    }

    #[test]
    fn shear_wave_decays_at_the_discrete_viscous_rate() {
        // u_x = sin(2 pi z / Lz): divergence-free, not advected (u_z = 0, and u_x
        // varies only along z), so each step multiplies it by
        // (rho/dt) / (rho/dt + mu lambda), lambda = (4/h^2) sin^2(k h/2).
        let grid = Grid::new(4, 4, 32, 0.25);
        let (rho, mu, dt) = (1.0, 1.0, 0.01);
        let mut solver = FluidSolver::new(grid, Scheme::VolumeConserved, rho, mu, Advection::Upwind);
        let mut u: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; grid.len()]);
        let kz = 2.0 * std::f64::consts::PI / grid.lz;
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..32 {
                    u[0][grid.index(i, j, k)] = (kz * k as f64 * grid.h).sin();
                }
            }
        }
        let u0 = u[0].clone();
        let f: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; grid.len()]);
        let steps = 100;
        for _ in 0..steps {
            solver.step(&mut u, &f, dt);
        }
        let lambda = 4.0 / (grid.h * grid.h) * (0.5 * kz * grid.h).sin().powi(2);
        let factor = ((rho / dt) / (rho / dt + mu * lambda)).powi(steps);
        for n in 0..grid.len() {
            assert!((u[0][n] - factor * u0[n]).abs() < 1e-12, "node {n}: {} vs {}", u[0][n], factor * u0[n]);
        }
        assert!(factor < 0.9, "the test should see real decay ({factor})");
    }
}
