//! The right-hand side r = rho u^n/dt - rho A(u^n) + f^n (docs/method.md 3),
//! filled line by line into the forward z transforms, and the uniform part of
//! it (the advection's box mean, the load) added to the spectra after them.

use super::FluidSolver;
use crate::fluid::advection::{advect_line, Neighbours};
use crate::fluid::force::{take, ForceDensity};
use crate::parallel::avx2_dispatch;
use crate::scene::Advection;
use rustfft::num_complex::Complex64;

avx2_dispatch! {
/// r = rho u/dt - rho A along a z line (the force is added after, over the
/// line's marked span only: `add_force`). Returns the sum of A along the line
/// when `want_sum` (four partial sums in a fixed order, so the loop vectorises).
fn rhs_line(rho_dt: f64, rho: f64, u: &[f64], a: &[f64], r: &mut [f64], want_sum: bool) -> f64 {
    let n = r.len();
    let (u, a) = (&u[..n], &a[..n]);
    for k in 0..n {
        r[k] = rho_dt * u[k] - rho * a[k];
    }
    if !want_sum {
        return 0.0;
    }
    let mut acc = [0.0f64; 4];
    let body = n - n % 4;
    for a4 in a[..body].chunks_exact(4) {
        for q in 0..4 {
            acc[q] += a4[q];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + a[body..].iter().sum::<f64>()
}
}

/// r += f over a line's marked span, the force consumed (zeroed): the same
/// sum, in the same order, as adding f at the end of the line's expression.
#[inline(always)]
fn add_force(r: &mut [f64], f: &mut [f64]) {
    for (r, f) in r.iter_mut().zip(f.iter_mut()) {
        *r += *f;
        *f = 0.0;
    }
}

impl FluidSolver {
    /// r = rho u/dt - rho A(u) + f, one z line (three components) at a time,
    /// into the z transforms; the spread force is consumed. The per-line sums
    /// of A land in `line_sums`.
    pub(super) fn forward_rhs(&mut self, u: &[Vec<f64>; 3], force: &mut ForceDensity, rho_dt: f64) {
        let grid = self.grid;
        let nz = grid.nz;
        let rho = self.rho;
        let advect = self.advection != Advection::Off;
        let momentum_conserving = self.advection == Advection::UpwindMomentumConserving;
        let (fs, marked, blocks) = force.shared();
        self.forward_fields(&|l, lines, scratch| {
            let at = l * nz;
            let span = take(marked, blocks, l);
            if advect {
                advect_line(&grid, Neighbours::of(&grid, l / grid.ny, l % grid.ny), u, scratch);
            }
            let mut sums = [0.0; 3];
            for c in 0..3 {
                let ul = &u[c][at..at + nz];
                let line = &mut lines[c][..nz];
                if advect {
                    // (z always: the momentum the term adds is a diagnostic)
                    sums[c] = rhs_line(rho_dt, rho, ul, &scratch[c][..nz], line, momentum_conserving || c == 2);
                } else {
                    line.iter_mut().zip(ul).for_each(|(r, v)| *r = rho_dt * v);
                }
                if let Some(span) = span.clone() {
                    // SAFETY: each z line belongs to exactly one worker
                    let fl = unsafe { fs[c].slice(at + span.start..at + span.end) };
                    add_force(&mut line[span], fl);
                }
            }
            sums
        });
    }

    /// The momentum per time the advection term adds to the fluid along z, dyne.
    pub(super) fn advection_force_z(&self) -> f64 {
        match self.advection {
            Advection::Upwind => -self.rho * self.line_sums.iter().map(|s| s[2]).sum::<f64>() * self.grid.cell_volume(),
            Advection::UpwindMomentumConserving | Advection::Off => 0.0,
        }
    }

    /// A uniform addition C_c to the right-hand side: A's box mean removed
    /// (momentum-conserving advection) and the body force of the load
    /// (docs/method.md 9). After the z transforms a constant adds Nz C to the kz = 0
    /// coefficient of every z line; the y/x transforms then carry it to k = 0
    /// alone, so every line gets its share.
    pub(super) fn add_uniform(&mut self) {
        let grid = self.grid;
        let n = grid.len() as f64;
        for c in 0..3 {
            let mut uniform = self.body_force[c];
            if self.advection == Advection::UpwindMomentumConserving {
                let total: f64 = self.line_sums.iter().map(|s| s[c]).sum();
                uniform += self.rho * total / n;
            }
            if uniform != 0.0 {
                let add = Complex64::new(uniform * grid.nz as f64, 0.0);
                self.spec[c][..grid.nx * grid.ny].iter_mut().for_each(|v| *v += add);
            }
        }
    }
}
