//! The right-hand side r = rho u^n/dt - rho A(u^n) + f^n (docs/method.md 3),
//! filled line by line into the forward z transforms, and the uniform part of
//! it (the advection's box mean, the load) added to the spectra after them.

use super::FluidSolver;
use crate::fluid::advection::{advect_line, advect_line_skew, advect_line_skew_laplacian, laplacian_line, Neighbours};
use crate::fluid::force::{take, ForceDensity};
use crate::parallel::avx2_dispatch;
use crate::parallel::Shared;
use crate::scene::{Advection, TimeScheme};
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
    line_sum(a)
}
}

avx2_dispatch! {
/// The midpoint step's line in one pass: Adams-Bashforth's combination
/// c1 A(u^n) - c0 A(u^{n-1}) (`prev` leaves with A(u^n)), less Crank-Nicolson's
/// explicit half (mu/(2 rho)) L u^n, into `a`, and r = rho u/dt - rho a: the
/// operations of `adams_bashforth`, the Laplacian's subtraction and
/// `rhs_line` in their order, so the same bits (the step's CSVs compare
/// equal), in one loop instead of three.
fn midpoint_rhs_line(k: MidpointCoefficients, u: &[f64], a: &mut [f64], prev: &mut [f64], lap: &[f64], r: &mut [f64]) {
    let n = r.len();
    let (u, a, prev, lap) = (&u[..n], &mut a[..n], &mut prev[..n], &lap[..n]);
    for q in 0..n {
        let now = a[q];
        let combined = k.c1 * now - k.c0 * prev[q];
        prev[q] = now;
        let explicit = combined - k.nu_half * lap[q];
        a[q] = explicit;
        r[q] = k.rho_dt * u[q] - k.rho * explicit;
    }
}
}

/// The constants of [`midpoint_rhs_line`].
#[derive(Clone, Copy)]
struct MidpointCoefficients {
    c1: f64,
    c0: f64,
    nu_half: f64,
    rho_dt: f64,
    rho: f64,
}

/// The sum of a line's A in `rhs_line`'s order (four partial sums, then the tail).
#[inline(always)]
fn line_sum(a: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let body = a.len() - a.len() % 4;
    for a4 in a[..body].chunks_exact(4) {
        for q in 0..4 {
            acc[q] += a4[q];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + a[body..].iter().sum::<f64>()
}

/// Adams-Bashforth 2 over a line: `a` holds A(u^n) and leaves with
/// c1 A(u^n) - c0 A(u^{n-1}); `prev` holds A(u^{n-1}) and leaves with A(u^n).
#[inline(always)]
fn adams_bashforth(c1: f64, c0: f64, a: &mut [f64], prev: &mut [f64]) {
    for (a, p) in a.iter_mut().zip(prev.iter_mut()) {
        let now = *a;
        *a = c1 * now - c0 * *p;
        *p = now;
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
    /// of A land in `line_sums`. With the midpoint scheme (docs/method.md 3b)
    /// A is Adams-Bashforth's (1 + dt/(2 dt')) A(u^n) - dt/(2 dt') A(u^{n-1})
    /// (dt' the last step's; A(u^n) alone on a first step), and the line
    /// also carries Crank-Nicolson's explicit half, + (mu/2) L u^n: A less
    /// (mu/(2 rho)) L u^n takes A's place.
    pub(super) fn forward_rhs(&mut self, u: &[Vec<f64>; 3], force: &mut ForceDensity, rho_dt: f64, dt: f64) {
        let grid = self.grid;
        let nz = grid.nz;
        let rho = self.rho;
        let advect = self.advection != Advection::Off;
        let skew = self.advection == Advection::SkewSymmetric;
        let momentum_conserving = self.advection.removes_box_mean();
        let midpoint = self.time_scheme == TimeScheme::Midpoint;
        let nu_half = 0.5 * self.mu / rho;
        let (c1, c0) = match &self.history {
            Some(h) if h.dt > 0.0 => (1.0 + 0.5 * dt / h.dt, 0.5 * dt / h.dt),
            _ => (1.0, 0.0),
        };
        if let Some(h) = &mut self.history {
            h.dt = dt;
        }
        // out of `self` for the pass (moves, no copies), back after it
        let (mut kept_history, mut kept_used) = (self.history.take(), self.used_advection.take());
        let history = kept_history.as_mut().map(|h| Shared::each(&mut h.a));
        let used = kept_used.as_mut().map(Shared::each);
        let (fs, marked, blocks) = force.shared();
        self.forward_fields(&|l, lines, scratch| {
            let at = l * nz;
            let span = take(marked, blocks, l);
            let nb = Neighbours::of(&grid, l / grid.ny, l % grid.ny);
            match (advect, skew, midpoint) {
                // the midpoint step's usual pair in one pass over the neighbours
                (true, true, true) => advect_line_skew_laplacian(&grid, nb, u, &mut scratch.advect, &mut scratch.lap),
                (true, true, false) => advect_line_skew(&grid, nb, u, &mut scratch.advect),
                (true, false, _) => advect_line(&grid, nb, u, &mut scratch.advect),
                (false, ..) => {}
            }
            if midpoint && !(advect && skew) {
                laplacian_line(&grid, nb, u, &mut scratch.lap);
            }
            if let Some(history) = &history {
                // the next line's A(u^{n-1}): its first read was a cache miss
                // per line (the history is read once a step, 3 fields)
                for h in history {
                    h.prefetch(at + nz..at + 2 * nz);
                }
            }
            let mut sums = [0.0; 3];
            for c in 0..3 {
                let ul = &u[c][at..at + nz];
                let line = &mut lines[c][..nz];
                let a = &mut scratch.advect[c][..nz];
                if let (Some(history), None, true) = (&history, &used, advect) {
                    // the midpoint step's usual case (no energy budget) in one pass
                    // SAFETY: each z line belongs to exactly one worker
                    let prev = unsafe { history[c].slice(at..at + nz) };
                    let k = MidpointCoefficients { c1, c0, nu_half, rho_dt, rho };
                    midpoint_rhs_line(k, ul, a, prev, &scratch.lap[c][..nz], line);
                    if momentum_conserving || c == 2 {
                        sums[c] = line_sum(a);
                    }
                } else {
                    if let Some(history) = &history {
                        // SAFETY: each z line belongs to exactly one worker
                        let prev = unsafe { history[c].slice(at..at + nz) };
                        adams_bashforth(c1, c0, a, prev);
                    }
                    if let Some(used) = &used {
                        // SAFETY: as above
                        let kept = unsafe { used[c].slice(at..at + nz) };
                        if advect {
                            kept.copy_from_slice(a);
                        } else {
                            kept.fill(0.0);
                        }
                    }
                    if midpoint {
                        let lap = &scratch.lap[c][..nz];
                        if advect {
                            a.iter_mut().zip(lap).for_each(|(a, l)| *a -= nu_half * l);
                        } else {
                            a.iter_mut().zip(lap).for_each(|(a, l)| *a = -nu_half * l);
                        }
                    }
                    if advect || midpoint {
                        // (z always: the momentum the term adds is a diagnostic)
                        sums[c] = rhs_line(rho_dt, rho, ul, a, line, momentum_conserving || c == 2);
                    } else {
                        line.iter_mut().zip(ul).for_each(|(r, v)| *r = rho_dt * v);
                    }
                }
                if let Some(span) = span.clone() {
                    // SAFETY: each z line belongs to exactly one worker
                    let fl = unsafe { fs[c].slice(at + span.start..at + span.end) };
                    add_force(&mut line[span], fl);
                }
            }
            sums
        });
        (self.history, self.used_advection) = (kept_history, kept_used);
    }

    /// The box mean of the convective term that `add_uniform` removes (the
    /// momentum-conserving upwind and the skew-symmetric form), per
    /// component; 0 for the other forms.
    pub fn uniform_advection(&self) -> [f64; 3] {
        if !self.advection.removes_box_mean() {
            return [0.0; 3];
        }
        let n = self.grid.len() as f64;
        std::array::from_fn(|c| self.line_sums.iter().map(|s| s[c]).sum::<f64>() / n)
    }

    /// The momentum per time the advection term adds to the fluid along z,
    /// dyne; for the skew-symmetric form, the momentum defect that its box
    /// mean's removal cancels (docs/method.md 3b), which the step does not add.
    pub(super) fn advection_force_z(&self) -> f64 {
        match self.advection {
            Advection::Upwind | Advection::SkewSymmetric => {
                -self.rho * self.line_sums.iter().map(|s| s[2]).sum::<f64>() * self.grid.cell_volume()
            }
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
            if self.advection.removes_box_mean() {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-pass midpoint line against the three passes it replaces
    /// (Adams-Bashforth, the Laplacian's half, `rhs_line`): the same bits,
    /// the history left with A(u^n), on a line whose length is not a multiple
    /// of the vector width.
    #[test]
    fn the_midpoint_line_is_its_three_passes_bit_for_bit() {
        let n = 37;
        let mut seed = 99u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let line = |rnd: &mut dyn FnMut() -> f64| (0..n).map(|_| rnd()).collect::<Vec<f64>>();
        let (u, a0, prev0, lap) = (line(&mut rnd), line(&mut rnd), line(&mut rnd), line(&mut rnd));
        let k = MidpointCoefficients { c1: 1.5, c0: 0.5, nu_half: 0.005, rho_dt: 1000.0, rho: 1.0 };
        let (mut a, mut prev, mut r) = (a0.clone(), prev0.clone(), vec![0.0; n]);
        midpoint_rhs_line(k, &u, &mut a, &mut prev, &lap, &mut r);
        let (mut a2, mut prev2, mut r2) = (a0.clone(), prev0.clone(), vec![0.0; n]);
        adams_bashforth(k.c1, k.c0, &mut a2, &mut prev2);
        a2.iter_mut().zip(&lap).for_each(|(a, l)| *a -= k.nu_half * l);
        let sum = rhs_line(k.rho_dt, k.rho, &u, &a2, &mut r2, true);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&r), bits(&r2));
        assert_eq!(bits(&a), bits(&a2));
        assert_eq!(prev, a0, "the history leaves with A(u^n)");
        assert_eq!(line_sum(&a).to_bits(), sum.to_bits());
        // and the Laplacian's half is in it: without it r differs
        assert!(r.iter().zip(&u).zip(&a0).zip(&prev0).any(|(((r, u), a), p)| *r != k.rho_dt * u - k.rho * (k.c1 * a - k.c0 * p)));
    }
}
