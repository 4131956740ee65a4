//! Transforms, projection and Helmholtz division (METHOD.md section 3):
//!     (rho/dt - mu L) u^{n+1} + G p = rho u^n/dt - rho A(u^n) + f^n,  G.u^{n+1} = 0
//! solved mode by mode:
//!     u_hat = (r_hat - d (d.r_hat)/|d|^2) / (rho/dt + mu lambda).
//!
//! Layout, chosen so every transform runs over contiguous lines:
//! - real fields (i*Ny + j)*Nz + k (z contiguous);
//! - the real-to-complex transform runs along each z line, in groups of `GROUP`
//!   lines whose results are written out transposed, to (kz, i, j) (j contiguous);
//! - y transforms then run on contiguous lines; each kz plane is transposed in
//!   cache to (j, i) for the x transforms, and the spectrum stays in that
//!   (kz, j, i) layout for the projection; the inverse retraces the steps.
//!
//! The right-hand side (with upwind advection) is fused into the z transforms,
//! the 1/N normalisation into the Helmholtz division, and the stability
//! statistics (finite, CFL, max, rms, mean u_z) into the inverse z transforms.
//! Every plan and buffer is made in `new`; `step` allocates nothing.

use super::advection::{advect_line, Neighbours};
use super::force::{take, ForceDensity};
use super::symbols::Symbols;
use crate::grid::Grid;
use crate::parallel::{avx2_dispatch, each_part, range, Shared};
use crate::phases::{Laps, PhaseTimes};
use crate::scene::{Advection, Scheme};
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// z lines transformed together before their spectra are written out transposed.
const GROUP: usize = 16;

/// Per-thread scratch.
struct Part {
    /// GROUP z spectra of each component
    tile: [Vec<Complex64>; 3],
    /// one z line of each component
    line: [Vec<f64>; 3],
    advect: [Vec<f64>; 3],
    real_scratch: Vec<Complex64>,
    plane: Vec<Complex64>,
    fft_scratch: Vec<Complex64>,
}

/// Statistics of u^{n+1} for the guard and the diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FieldStats {
    pub finite: bool,
    /// max over nodes of |u_x| + |u_y| + |u_z|, cm/s
    pub max_sum: f64,
    /// max over nodes and components of |u_c|, cm/s
    pub max_component: f64,
    /// sum over nodes of |u|^2
    pub sum_sq: f64,
    /// sum over nodes of u_z
    pub sum_uz: f64,
    /// momentum per time that the advection term added along z (its box sum
    /// times -rho h^3; 0 when momentum-conserving or off), dyne
    pub advection_force_z: f64,
}

avx2_dispatch! {
/// Statistics of one z line of the three components. Four independent
/// accumulators so the loop vectorises; a non-finite value makes the sum of
/// squares non-finite, so it needs no test of its own.
fn line_stats(a: &[f64], b: &[f64], w: &[f64]) -> LineStats {
    let (mut ms, mut mc, mut sq, mut sz) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    let n = a.len();
    let body = n - n % 4;
    for ((x4, y4), z4) in a[..body].chunks_exact(4).zip(b[..body].chunks_exact(4)).zip(w[..body].chunks_exact(4)) {
        for q in 0..4 {
            let (x, y, z) = (x4[q], y4[q], z4[q]);
            let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
            let sum = ax + ay + az;
            ms[q] = if sum > ms[q] { sum } else { ms[q] };
            let m = if ax > ay { ax } else { ay };
            let m = if az > m { az } else { m };
            mc[q] = if m > mc[q] { m } else { mc[q] };
            sq[q] += x * x + y * y + z * z;
            sz[q] += z;
        }
    }
    for k in body..n {
        let (x, y, z) = (a[k], b[k], w[k]);
        ms[0] = ms[0].max(x.abs() + y.abs() + z.abs());
        mc[0] = mc[0].max(x.abs().max(y.abs()).max(z.abs()));
        sq[0] += x * x + y * y + z * z;
        sz[0] += z;
    }
    let sum_sq = (sq[0] + sq[1]) + (sq[2] + sq[3]);
    LineStats {
        finite: sum_sq.is_finite(),
        max_sum: ms.iter().fold(0.0, |m, v| m.max(*v)),
        max_component: mc.iter().fold(0.0, |m, v| m.max(*v)),
        sum_sq,
        sum_uz: (sz[0] + sz[1]) + (sz[2] + sz[3]),
    }
}
}

avx2_dispatch! {
/// r = rho u/dt - rho A + f along a z line; f (when the line holds any) is
/// consumed (zeroed). Returns the sum of A along the line when `want_sum`
/// (four partial sums in a fixed order, so the loop vectorises).
fn rhs_line(rho_dt: f64, rho: f64, u: &[f64], a: &[f64], f: Option<&mut [f64]>, r: &mut [f64], want_sum: bool) -> f64 {
    let n = r.len();
    let (u, a) = (&u[..n], &a[..n]);
    match f {
        Some(f) => {
            let f = &mut f[..n];
            for k in 0..n {
                r[k] = rho_dt * u[k] - rho * a[k] + f[k];
                f[k] = 0.0;
            }
        }
        None => {
            for k in 0..n {
                r[k] = rho_dt * u[k] - rho * a[k];
            }
        }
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

/// Per-line partial results, reduced in line order (thread-count independent).
#[derive(Clone, Copy, Default)]
struct LineStats {
    finite: bool,
    max_sum: f64,
    max_component: f64,
    sum_sq: f64,
    sum_uz: f64,
}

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
    /// the three spectra, (kz, i, j) between the y and x transforms, else (kz, j, i)
    spec: [Vec<Complex64>; 3],
    parts: Vec<Part>,
    /// per z line: sum of A(u)_c (momentum-conserving advection)
    line_sums: Vec<[f64; 3]>,
    line_stats: Vec<LineStats>,
    /// a uniform body force on every node, dyne/cm^3 (the load of METHOD.md 9)
    pub body_force: [f64; 3],
}

impl FluidSolver {
    pub fn new(grid: Grid, scheme: Scheme, rho: f64, mu: f64, advection: Advection, threads: usize) -> FluidSolver {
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
            .map(|p| p.get_inplace_scratch_len().max(p.get_outofplace_scratch_len()))
            .max()
            .unwrap_or(0);
        let zero = Complex64::new(0.0, 0.0);
        let parts = (0..threads.max(1))
            .map(|_| Part {
                tile: std::array::from_fn(|_| vec![zero; GROUP * nzc]),
                line: std::array::from_fn(|_| vec![0.0; nz]),
                advect: std::array::from_fn(|_| vec![0.0; nz]),
                real_scratch: vec![zero; real_scratch_len],
                plane: vec![zero; nx * ny],
                fft_scratch: vec![zero; fft_scratch_len],
            })
            .collect();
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
            spec: std::array::from_fn(|_| vec![zero; nx * ny * nzc]),
            parts,
            line_sums: vec![[0.0; 3]; nx * ny],
            line_stats: vec![LineStats::default(); nx * ny],
            body_force: [0.0; 3],
        }
    }

    /// Advances u^n to u^{n+1} in place, with the spread force f^n (dyne/cm^3),
    /// which it consumes: `force` is left zero and unmarked, ready for the next
    /// spreading. Only its marked lines are read.
    pub fn step(&mut self, u: &mut [Vec<f64>; 3], force: &mut ForceDensity, dt: f64) -> FieldStats {
        let mut clock = PhaseTimes::default();
        self.step_timed(u, force, dt, &mut clock)
    }

    /// As [`FluidSolver::step`], charging its three parts to phases 2-4 of `times`.
    pub fn step_timed(&mut self, u: &mut [Vec<f64>; 3], force: &mut ForceDensity, dt: f64, times: &mut PhaseTimes) -> FieldStats {
        let mut laps = Laps::start();
        let grid = self.grid;
        let nz = grid.nz;
        let rho = self.rho;
        let rho_dt = rho / dt;
        let advect = self.advection != Advection::Off;
        let momentum_conserving = self.advection == Advection::UpwindMomentumConserving;
        let (fs, marked) = force.shared();
        let uu: &[Vec<f64>; 3] = u;
        // r = rho u/dt - rho A(u) + f, one z line (three components) at a time
        self.forward_fields(&|l, lines, scratch| {
            let at = l * nz;
            let has_force = take(marked, l);
            if advect {
                advect_line(&grid, Neighbours::of(&grid, l / grid.ny, l % grid.ny), uu, scratch);
            }
            let mut sums = [0.0; 3];
            for c in 0..3 {
                // SAFETY: each z line belongs to exactly one part
                let fl = if has_force { Some(unsafe { fs[c].slice(at..at + nz) }) } else { None };
                let ul = &uu[c][at..at + nz];
                let line = &mut lines[c][..nz];
                if advect {
                    // (z always: the momentum the term adds is a diagnostic)
                    sums[c] = rhs_line(rho_dt, rho, ul, &scratch[c][..nz], fl, line, momentum_conserving || c == 2);
                } else {
                    match fl {
                        Some(fl) => {
                            for k in 0..nz {
                                line[k] = rho_dt * ul[k] + fl[k];
                                fl[k] = 0.0;
                            }
                        }
                        None => line.iter_mut().zip(ul).for_each(|(r, v)| *r = rho_dt * v),
                    }
                }
            }
            sums
        });
        laps.lap(times, 2);
        // momentum per time the advection term adds to the fluid along z, dyne
        let advection_force_z = match self.advection {
            Advection::Upwind => -rho * self.line_sums.iter().map(|s| s[2]).sum::<f64>() * grid.cell_volume(),
            Advection::UpwindMomentumConserving | Advection::Off => 0.0,
        };
        // A uniform addition C_c to the right-hand side: A's box mean removed
        // (momentum-conserving advection) and the body force of the load
        // (METHOD.md 9). After the z transforms a constant adds Nz C to the
        // kz = 0 coefficient of every z line; the y/x transforms then carry it
        // to k = 0 alone. (Adding N C at line (0, 0) alone, as this code did
        // before, gave the right total momentum but put it all on one line.)
        let n = grid.len() as f64;
        for c in 0..3 {
            let mut uniform = self.body_force[c];
            if self.advection == Advection::UpwindMomentumConserving {
                let total: f64 = self.line_sums.iter().map(|s| s[c]).sum();
                uniform += rho * total / n;
            }
            if uniform != 0.0 {
                let add = Complex64::new(uniform * nz as f64, 0.0);
                self.spec[c][..grid.nx * grid.ny].iter_mut().for_each(|v| *v += add);
            }
        }
        let division = Division { rho_dt, mu: self.mu, norm: 1.0 / grid.len() as f64 };
        if self.nzc > 1 {
            self.plane_pass(Some(division), true);
        } else {
            // 2-D: a single kz plane, so the passes split its lines instead
            for c in 0..3 {
                self.transform_xy(c, true);
            }
            self.project_and_divide(division);
            for c in 0..3 {
                self.transform_xy(c, false);
            }
        }
        laps.lap(times, 3);
        let stats = FieldStats { advection_force_z, ..self.inverse_all(u, true) };
        laps.lap(times, 4);
        stats
    }

    /// z transforms of the three components, lines filled by
    /// `fill(line, out, scratch)` (which returns per-line sums kept in
    /// `line_sums`), written out transposed to (kz, i, j).
    fn forward_fields<F>(&mut self, fill: &F)
    where
        F: Fn(usize, &mut [Vec<f64>; 3], &mut [Vec<f64>; 3]) -> [f64; 3] + Sync,
    {
        let nxy = self.grid.nx * self.grid.ny;
        let nzc = self.nzc;
        let nparts = self.parts.len();
        let [s0, s1, s2] = &mut self.spec;
        let spec = [Shared::new(s0), Shared::new(s1), Shared::new(s2)];
        let sums = Shared::new(&mut self.line_sums);
        let r2c = &self.r2c;
        each_part(&mut self.parts, |t, p| {
            let lines = range(nxy, nparts, t);
            let mut g0 = lines.start;
            while g0 < lines.end {
                let g1 = (g0 + GROUP).min(lines.end);
                for l in g0..g1 {
                    let s = fill(l, &mut p.line, &mut p.advect);
                    // SAFETY: line l belongs to this part only
                    unsafe { sums.write(l, s) };
                    let o = (l - g0) * nzc;
                    for c in 0..3 {
                        forward_z(r2c, &mut p.line[c], &mut p.tile[c][o..o + nzc], &mut p.real_scratch);
                    }
                }
                for (tile, spec) in p.tile.iter().zip(&spec) {
                    let tile = &tile[..(g1 - g0) * nzc];
                    for kz in 0..nzc {
                        // SAFETY: indices kz*nxy + l with l in this part's lines
                        let row = unsafe { spec.slice(kz * nxy + g0..kz * nxy + g1) };
                        for (l, v) in row.iter_mut().enumerate() {
                            // SAFETY: l < g1 - g0 and kz < nzc, inside `tile`
                            *v = unsafe { *tile.get_unchecked(l * nzc + kz) };
                        }
                    }
                }
                g0 = g1;
            }
        });
    }

    /// Inverse z transforms of the three components from (kz, i, j) into `u`,
    /// normalised already, with the field statistics.
    fn inverse_all(&mut self, u: &mut [Vec<f64>; 3], with_stats: bool) -> FieldStats {
        let (nxy, nz, nzc) = (self.grid.nx * self.grid.ny, self.grid.nz, self.nzc);
        let nparts = self.parts.len();
        let out = [Shared::new(&mut u[0]), Shared::new(&mut u[1]), Shared::new(&mut u[2])];
        let stats = Shared::new(&mut self.line_stats);
        let c2r = &self.c2r;
        let spec_ro: [&[Complex64]; 3] = [&self.spec[0], &self.spec[1], &self.spec[2]];
        each_part(&mut self.parts, |t, p| {
            let lines = range(nxy, nparts, t);
            let mut g0 = lines.start;
            while g0 < lines.end {
                let g1 = (g0 + GROUP).min(lines.end);
                for c in 0..3 {
                    let tile = &mut p.tile[c];
                    let filled = &mut tile[..(g1 - g0) * nzc];
                    for kz in 0..nzc {
                        let row = &spec_ro[c][kz * nxy + g0..kz * nxy + g1];
                        for (l, v) in row.iter().enumerate() {
                            // SAFETY: l < g1 - g0 and kz < nzc, inside `filled`
                            unsafe { *filled.get_unchecked_mut(l * nzc + kz) = *v };
                        }
                    }
                    for l in g0..g1 {
                        let o = (l - g0) * nzc;
                        // SAFETY: line l belongs to this part only
                        let ul = unsafe { out[c].slice(l * nz..(l + 1) * nz) };
                        inverse_z(c2r, &mut tile[o..o + nzc], ul, &mut p.real_scratch);
                    }
                }
                for l in (g0..g1).filter(|_| with_stats) {
                    let r = l * nz..(l + 1) * nz;
                    // SAFETY: as above; read back what this part just wrote
                    let (a, b, w) = unsafe { (out[0].slice(r.clone()), out[1].slice(r.clone()), out[2].slice(r)) };
                    let s = line_stats(a, b, w);
                    // SAFETY: line l belongs to this part only
                    unsafe { stats.write(l, s) };
                }
                g0 = g1;
            }
        });
        let mut total = FieldStats { finite: true, ..FieldStats::default() };
        for s in &self.line_stats {
            total.finite &= s.finite;
            total.max_sum = total.max_sum.max(s.max_sum);
            total.max_component = total.max_component.max(s.max_component);
            total.sum_sq += s.sum_sq;
            total.sum_uz += s.sum_uz;
        }
        total
    }

    /// The y and x transforms, plane by kz plane, of all three spectra, with
    /// (`division`) the projection and Helmholtz division between them and
    /// (`inverse`) the inverse transforms after: the three planes (48 KiB on
    /// the paper grid) stay in cache from the forward y transform to the
    /// inverse one, so the spectra cross memory once between the z transforms
    /// instead of five times. Leaves (kz, i, j) when `inverse`, else (kz, j, i).
    fn plane_pass(&mut self, division: Option<Division>, inverse: bool) {
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let nparts = self.parts.len();
        let plane_len = nx * ny;
        let s = &self.symbols;
        let sp = [Shared::new(&mut self.spec[0]), Shared::new(&mut self.spec[1]), Shared::new(&mut self.spec[2])];
        let (fy, fx, iy, ix) = (&self.fft_y, &self.fft_x, &self.ifft_y, &self.ifft_x);
        each_part(&mut self.parts, |t, p| {
            for k in range(nzc, nparts, t) {
                let at = k * plane_len..(k + 1) * plane_len;
                // SAFETY: kz planes are split between the parts
                let mut planes = unsafe { [sp[0].slice(at.clone()), sp[1].slice(at.clone()), sp[2].slice(at)] };
                for plane in planes.iter_mut() {
                    xy_forward(fy, fx, plane, &mut p.plane, &mut p.fft_scratch, nx, ny);
                }
                if let Some(d) = division {
                    let [sx, sy, sz] = planes;
                    project_plane(s, nx, ny, k, d, sx, sy, sz);
                    planes = [sx, sy, sz];
                }
                if inverse {
                    for plane in planes.iter_mut() {
                        xy_inverse(iy, ix, plane, &mut p.plane, &mut p.fft_scratch, nx, ny);
                    }
                }
            }
        });
    }

    /// The projection and Helmholtz division over whole kz planes, layout (kz, j, i).
    fn project_and_divide(&mut self, division: Division) {
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let nparts = self.parts.len();
        let s = &self.symbols;
        let sp = [Shared::new(&mut self.spec[0]), Shared::new(&mut self.spec[1]), Shared::new(&mut self.spec[2])];
        each_part(&mut self.parts, |t, _| {
            for k in range(nzc, nparts, t) {
                let plane = k * nx * ny..(k + 1) * nx * ny;
                // SAFETY: kz planes are split between the parts
                let (sx, sy, sz) = unsafe { (sp[0].slice(plane.clone()), sp[1].slice(plane.clone()), sp[2].slice(plane)) };
                project_plane(s, nx, ny, k, division, sx, sy, sz);
            }
        });
    }

    /// Complex transforms along y and x of spectrum c. Forward: (kz, i, j) to
    /// (kz, j, i); inverse: back.
    fn transform_xy(&mut self, c: usize, forward: bool) {
        let (nx, ny, nzc) = (self.grid.nx, self.grid.ny, self.nzc);
        let nparts = self.parts.len();
        let spec = Shared::new(&mut self.spec[c]);
        let (fy, fx) = if forward { (&self.fft_y, &self.fft_x) } else { (&self.ifft_y, &self.ifft_x) };
        let plane_len = nx * ny;
        // y: contiguous lines of length ny, (kz, i) of them
        let y_pass = |p: &mut Part, t: usize| {
            let lines = range(nzc * nx, nparts, t);
            if ny > 1 && !lines.is_empty() {
                // SAFETY: whole y lines are split between the parts
                let chunk = unsafe { spec.slice(lines.start * ny..lines.end * ny) };
                fy.process_with_scratch(chunk, &mut p.fft_scratch);
            }
        };
        // x: per kz plane, transpose in cache and transform
        let x_pass = |p: &mut Part, t: usize| {
            for k in range(nzc, nparts, t) {
                // SAFETY: kz planes are split between the parts
                let plane = unsafe { spec.slice(k * plane_len..(k + 1) * plane_len) };
                if forward {
                    x_forward(fx, plane, &mut p.plane, &mut p.fft_scratch, nx, ny);
                } else {
                    x_inverse(fx, plane, &mut p.plane, &mut p.fft_scratch, nx, ny);
                }
            }
        };
        if forward {
            each_part(&mut self.parts, |t, p| y_pass(p, t));
            each_part(&mut self.parts, |t, p| x_pass(p, t));
        } else {
            each_part(&mut self.parts, |t, p| x_pass(p, t));
            each_part(&mut self.parts, |t, p| y_pass(p, t));
        }
    }

    /// The z transforms of the real fields `u` into the spectra, (kz, i, j).
    fn forward_z(&mut self, u: &[Vec<f64>; 3]) {
        let nz = self.grid.nz;
        self.forward_fields(&|l, lines, _| {
            for c in 0..3 {
                lines[c].copy_from_slice(&u[c][l * nz..(l + 1) * nz]);
            }
            [0.0; 3]
        });
    }

    /// Transforms of the real fields `u` into the spectra (unnormalised),
    /// leaving them in the projection's (kz, j, i) layout.
    pub fn forward(&mut self, u: &[Vec<f64>; 3]) {
        self.forward_z(u);
        if self.nzc > 1 {
            self.plane_pass(None, false);
        } else {
            for c in 0..3 {
                self.transform_xy(c, true);
            }
        }
    }

    /// Exactly the transforms of one step (three forward, three inverse, with
    /// their transposes, without the guard's statistics) on the solver's own
    /// buffers, for the bench's FFT floor.
    /// Leaves `u` untouched (the inverse lands in `sink`, one field long).
    pub fn run_transforms_only(&mut self, u: &[Vec<f64>; 3], sink: &mut [Vec<f64>; 3]) {
        if self.nzc > 1 {
            self.forward_z(u);
            self.plane_pass(None, true);
        } else {
            self.forward(u);
            for c in 0..3 {
                self.transform_xy(c, false);
            }
        }
        self.inverse_all(sink, false);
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

/// The constants of the Helmholtz division: 1/(rho/dt + mu lambda), times the
/// inverse transform's 1/N (`norm`).
#[derive(Clone, Copy)]
struct Division {
    rho_dt: f64,
    mu: f64,
    norm: f64,
}

/// Projection and Helmholtz division of kz plane k of the three spectra,
/// layout (j, i): u_hat = (r_hat - d (d.r_hat)/|d|^2) / (rho/dt + mu lambda),
/// with no projection where |d| = 0.
#[allow(clippy::too_many_arguments)]
fn project_plane(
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

/// y then x transforms of one kz plane: (i, j) in, (j, i) out (`tmp` one plane long).
fn xy_forward(
    fy: &Arc<dyn Fft<f64>>,
    fx: &Arc<dyn Fft<f64>>,
    plane: &mut [Complex64],
    tmp: &mut [Complex64],
    scratch: &mut [Complex64],
    nx: usize,
    ny: usize,
) {
    if ny > 1 {
        fy.process_with_scratch(plane, scratch);
    }
    x_forward(fx, plane, tmp, scratch, nx, ny);
}

/// The x half of [`xy_forward`]: (i, j) -> (j, i) in cache, then the x lines
/// out of place back into the plane.
fn x_forward(
    fx: &Arc<dyn Fft<f64>>,
    plane: &mut [Complex64],
    tmp: &mut [Complex64],
    scratch: &mut [Complex64],
    nx: usize,
    ny: usize,
) {
    transpose(plane, tmp, nx, ny);
    if nx > 1 {
        fx.process_outofplace_with_scratch(tmp, plane, scratch);
    } else {
        plane.copy_from_slice(tmp);
    }
}

/// The x half of [`xy_inverse`]: the x lines out of place, then (j, i) -> (i, j) back.
fn x_inverse(
    ix: &Arc<dyn Fft<f64>>,
    plane: &mut [Complex64],
    tmp: &mut [Complex64],
    scratch: &mut [Complex64],
    nx: usize,
    ny: usize,
) {
    if nx > 1 {
        ix.process_outofplace_with_scratch(plane, tmp, scratch);
    } else {
        tmp.copy_from_slice(plane);
    }
    transpose(tmp, plane, ny, nx);
}

/// The inverse of [`xy_forward`]: x then y inverse transforms, (j, i) in, (i, j) out.
fn xy_inverse(
    iy: &Arc<dyn Fft<f64>>,
    ix: &Arc<dyn Fft<f64>>,
    plane: &mut [Complex64],
    tmp: &mut [Complex64],
    scratch: &mut [Complex64],
    nx: usize,
    ny: usize,
) {
    x_inverse(ix, plane, tmp, scratch, nx, ny);
    if ny > 1 {
        iy.process_with_scratch(plane, scratch);
    }
}

/// out (cols x rows) = transpose of a (rows x cols), row-major. A plane of
/// up to 16 KiB (the paper grid's 32 x 32) stays in L1 and goes straight
/// through; a larger one in blocks of 8 x 8 values: unblocked, a 64 x 64
/// plane's columns are written 1 KiB apart, 64 lines that fall in 4 of L1's
/// 64 sets, which hold 48 (measured: 64x64x512 -8%, paper +3% if blocked).
#[inline]
fn transpose(a: &[Complex64], out: &mut [Complex64], rows: usize, cols: usize) {
    assert!(a.len() == rows * cols && out.len() == rows * cols);
    let b = if rows * cols <= 1024 { rows.max(cols) } else { 8 };
    transpose_blocked(a, out, rows, cols, b);
}

/// The transpose in blocks of `b` x `b` values (`b` >= rows and cols: unblocked).
#[inline(always)]
fn transpose_blocked(a: &[Complex64], out: &mut [Complex64], rows: usize, cols: usize, b: usize) {
    for r0 in (0..rows).step_by(b) {
        for c0 in (0..cols).step_by(b) {
            for r in r0..(r0 + b).min(rows) {
                for c in c0..(c0 + b).min(cols) {
                    // SAFETY: r < rows and c < cols, so r*cols + c and c*rows + r < rows*cols
                    unsafe { *out.get_unchecked_mut(c * rows + r) = *a.get_unchecked(r * cols + c) };
                }
            }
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
    if nz.is_multiple_of(2) {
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
                let mut solver = FluidSolver::new(grid, scheme, 1.0, 0.01, Advection::Upwind, 1);
                let mut u = random_field(&grid, 7);
                if nz == 1 {
                    u[2].iter_mut().for_each(|v| *v = 0.0);
                }
                let before = solver.relative_divergence(&u);
                let mut f = ForceDensity::from_fields(&grid, random_field(&grid, 11));
                solver.step(&mut u, &mut f, 0.001);
                assert!(f.components().into_iter().flatten().all(|v| *v == 0.0), "the step consumes the force");
                assert!(!f.any_marked(), "and clears the marks");
                let after = solver.relative_divergence(&u);
                assert!(before > 1e-3, "{scheme:?}: random field should diverge ({before})");
                assert!(after < 1e-13, "{scheme:?} nz={nz}: divergence {after} after projection");
            }
        }
    }

    #[test]
    fn transforms_invert_and_do_not_depend_on_the_thread_count() {
        let grid = Grid::new(8, 12, 20, 0.25);
        let u = random_field(&grid, 3);
        let mut results = Vec::new();
        for threads in [1, 3] {
            let mut solver = FluidSolver::new(grid, Scheme::VolumeConserved, 1.0, 0.01, Advection::Upwind, threads);
            let mut sink: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; grid.len()]);
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| solver.run_transforms_only(&u, &mut sink));
            // unnormalised round trip: N u
            let n = grid.len() as f64;
            for c in 0..3 {
                for m in 0..grid.len() {
                    assert!((sink[c][m] / n - u[c][m]).abs() < 1e-13);
                }
            }
            let mut v = u.clone();
            let mut f = ForceDensity::from_fields(&grid, random_field(&grid, 5));
            pool.install(|| solver.step(&mut v, &mut f, 0.01));
            results.push(v);
        }
        for (a, b) in results[0].iter().zip(&results[1]) {
            assert!(a.iter().zip(b).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    #[test]
    fn shear_wave_decays_at_the_discrete_viscous_rate() {
        // u_x = sin(2 pi z / Lz): divergence-free, not advected (u_z = 0, and u_x
        // varies only along z), so each step multiplies it by
        // (rho/dt) / (rho/dt + mu lambda), lambda = (4/h^2) sin^2(k h/2).
        let grid = Grid::new(4, 4, 32, 0.25);
        let (rho, mu, dt) = (1.0, 1.0, 0.01);
        let mut solver = FluidSolver::new(grid, Scheme::VolumeConserved, rho, mu, Advection::Upwind, 1);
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
        let mut f = ForceDensity::new(&grid);
        let steps = 100;
        for _ in 0..steps {
            solver.step(&mut u, &mut f, dt);
        }
        let lambda = 4.0 / (grid.h * grid.h) * (0.5 * kz * grid.h).sin().powi(2);
        let factor = ((rho / dt) / (rho / dt + mu * lambda)).powi(steps);
        for n in 0..grid.len() {
            assert!((u[0][n] - factor * u0[n]).abs() < 1e-12, "node {n}: {} vs {}", u[0][n], factor * u0[n]);
        }
        assert!(factor < 0.9, "the test should see real decay ({factor})");
    }
}
