//! The regularised 4-point delta function, its stencils, spreading and
//! interpolation (docs/method.md 2).

use crate::fluid::force::{mark, Blocks, ForceDensity, Mark};
use crate::grid::Grid;
use crate::parallel::{avx2_dispatch, Shared};
use rayon::prelude::*;
use std::ops::Range;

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

/// Adds the forces of the points `order` lists to the nodes of their stencils
/// whose x plane lies in `xs` (the planes this worker owns), and marks the z
/// lines it adds to: [`spread_points_portable`], its rows of four z nodes as
/// AVX vectors where the processor has them (the same operations, so the same
/// bits: a test).
///
/// # Safety
/// No other thread may touch the nodes or lines of the x planes `xs` meanwhile.
#[inline]
#[allow(clippy::too_many_arguments)] // the kernel's inputs, each used as given
unsafe fn spread_points(
    grid: &Grid,
    order: &[u32],
    stencils: &[Stencil],
    force: &[[f64; 3]],
    weight: &[f64],
    f: &[Shared<'_, f64>; 3],
    marks: &[Mark],
    blocks: Blocks,
    xs: Range<u32>,
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the feature was detected at run time; the caller keeps the rest
        return unsafe { spread_points_avx2(grid, order, stencils, force, weight, f, marks, blocks, xs) };
    }
    unsafe { spread_points_portable(grid, order, stencils, force, weight, f, marks, blocks, xs) }
}

/// The x planes a worker of the spreading owns.
struct Planes {
    lo: u32,
    width: u32,
    every: bool,
}

impl Planes {
    #[inline(always)]
    fn new(grid: &Grid, xs: &Range<u32>) -> Planes {
        let width = xs.end - xs.start;
        Planes { lo: xs.start, width, every: width as usize >= grid.nx }
    }

    /// Which of the stencil's x planes are this worker's (one compare each),
    /// or `None` when none is.
    #[inline(always)]
    fn mine(&self, s: &Stencil) -> Option<[bool; 4]> {
        let mine = if self.every { [true; 4] } else { s.ix.map(|i| i.wrapping_sub(self.lo) < self.width) };
        (mine != [false; 4]).then_some(mine)
    }
}

/// The scalar form of [`spread_points`]. The four z nodes of a stencil row
/// are contiguous unless the stencil wraps; each node's sum is formed in the
/// same order either way.
///
/// # Safety
/// As [`spread_points`].
#[allow(clippy::too_many_arguments)]
unsafe fn spread_points_portable(
    grid: &Grid,
    order: &[u32],
    stencils: &[Stencil],
    force: &[[f64; 3]],
    weight: &[f64],
    f: &[Shared<'_, f64>; 3],
    marks: &[Mark],
    blocks: Blocks,
    xs: Range<u32>,
) {
    let (ny, nz) = (grid.ny, grid.nz);
    let cell = grid.cell_volume();
    let planes = Planes::new(grid, &xs);
    for &k in order {
        let k = k as usize;
        let s = &stencils[k];
        let Some(mine) = planes.mine(s) else { continue };
        let fk = &force[k];
        let scale = weight[k] / cell;
        let g = [fk[0] * scale, fk[1] * scale, fk[2] * scale];
        let z0 = s.iz[0] as usize;
        let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
        let bits = blocks.of_stencil(z0, contiguous);
        for a in (0..4).filter(|&a| mine[a]) {
            for b in 0..4 {
                let line = s.ix[a] as usize * ny + s.iy[b] as usize;
                mark(marks, line, bits);
                let row = line * nz;
                let wab = s.wx[a] * s.wy[b];
                let w = [wab * s.wz[0], wab * s.wz[1], wab * s.wz[2], wab * s.wz[3]];
                if contiguous {
                    for (c, gc) in g.iter().enumerate() {
                        let r = f[c].slice(row + z0..row + z0 + 4);
                        let mut t = [r[0], r[1], r[2], r[3]];
                        for q in 0..4 {
                            t[q] += gc * w[q];
                        }
                        r.copy_from_slice(&t);
                    }
                } else {
                    spread_wrapped(row, s, &w, &g, f);
                }
            }
        }
    }
}

/// One stencil row's four nodes where they wrap in z, node by node.
///
/// # Safety
/// As [`spread_points`].
#[inline(always)]
unsafe fn spread_wrapped(row: usize, s: &Stencil, w: &[f64; 4], g: &[f64; 3], f: &[Shared<'_, f64>; 3]) {
    for (q, wq) in w.iter().enumerate() {
        let n = row + s.iz[q] as usize;
        for (c, gc) in g.iter().enumerate() {
            f[c].slice(n..n + 1)[0] += gc * wq;
        }
    }
}

/// [`spread_points_portable`] with each row's four z nodes of a component in
/// one AVX register: w = wab wz and f += g w lane by lane, as there.
///
/// # Safety
/// As [`spread_points`], and the processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn spread_points_avx2(
    grid: &Grid,
    order: &[u32],
    stencils: &[Stencil],
    force: &[[f64; 3]],
    weight: &[f64],
    f: &[Shared<'_, f64>; 3],
    marks: &[Mark],
    blocks: Blocks,
    xs: Range<u32>,
) {
    use std::arch::x86_64::*;
    let (ny, nz) = (grid.ny, grid.nz);
    let cell = grid.cell_volume();
    let planes = Planes::new(grid, &xs);
    for &k in order {
        let k = k as usize;
        let s = &stencils[k];
        let Some(mine) = planes.mine(s) else { continue };
        let fk = &force[k];
        let scale = weight[k] / cell;
        let g = [fk[0] * scale, fk[1] * scale, fk[2] * scale];
        let gv = [_mm256_set1_pd(g[0]), _mm256_set1_pd(g[1]), _mm256_set1_pd(g[2])];
        let wz = _mm256_loadu_pd(s.wz.as_ptr());
        let z0 = s.iz[0] as usize;
        let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
        let bits = blocks.of_stencil(z0, contiguous);
        for a in (0..4).filter(|&a| mine[a]) {
            for b in 0..4 {
                let line = s.ix[a] as usize * ny + s.iy[b] as usize;
                mark(marks, line, bits);
                let row = line * nz;
                let wab = s.wx[a] * s.wy[b];
                let w = _mm256_mul_pd(_mm256_set1_pd(wab), wz);
                if contiguous {
                    for (fc, gc) in f.iter().zip(&gv) {
                        // (the slice checks the range in debug builds)
                        let r = fc.slice(row + z0..row + z0 + 4).as_mut_ptr();
                        _mm256_storeu_pd(r, _mm256_add_pd(_mm256_loadu_pd(r), _mm256_mul_pd(*gc, w)));
                    }
                } else {
                    let mut wl = [0.0f64; 4];
                    _mm256_storeu_pd(wl.as_mut_ptr(), w);
                    spread_wrapped(row, s, &wl, &g, f);
                }
            }
        }
    }
}

/// Spreading in a fixed order, split between threads by x planes.
///
/// The order: the planes across the `axis` direction are cut into blocks of
/// `BLOCK` planes, the last block taking the remainder, and points are sorted
/// into blocks by their stencil's first plane (stable: point order within a
/// block); the blocks are added even ones first, then odd ones, then, when the
/// count is odd, the last one. Every node receives its contributions in this
/// order whatever the number of threads, so results are bit-identical across
/// thread counts (and to the colour-blocked spreading that set this order,
/// whose even blocks ran at once: the order is kept so results stay as they
/// were).
///
/// The split: each thread takes a run of x planes and walks the whole ordered
/// list, adding only the stencil rows on its own planes, so no two threads
/// touch the same node or line mark, and every node still sees its points in
/// the list's order. The runs are cut so that each holds about as many stencil
/// rows (a point's x offsets) as the others, counted in the sorting pass: a
/// plane dense with points, the sealed loop's baffle, is shared between the
/// threads like the rest. (Cut by z
/// blocks instead, the baffle's 3 572 points fell in one block that one
/// thread spread alone: docs/performance.md.)
pub struct Spreader {
    /// 0 (x) or 2 (z): the direction the blocks of the order cut
    axis: usize,
    nblocks: usize,
    start: Vec<u32>,
    order: Vec<u32>,
    fill: Vec<u32>,
    threads: usize,
    /// per x plane: the points whose stencil starts on it (this spreading)
    first_on: Vec<u32>,
    /// per x plane: the stencil rows on it (this spreading)
    rows: Vec<u64>,
    /// thread t takes the x planes cuts[t]..cuts[t + 1]
    cuts: Vec<u32>,
}

const BLOCK: usize = 4;

/// Below this many points the spreading runs on one thread (the hand-over
/// costs more than it saves).
const PARALLEL_MIN_POINTS: usize = 256;

impl Spreader {
    pub fn new(grid: &Grid, points: usize, threads: usize) -> Spreader {
        let axis = if grid.nz >= 4 * BLOCK { 2 } else { 0 };
        let n = if axis == 2 { grid.nz } else { grid.nx };
        let nblocks = (n / BLOCK).max(1);
        let threads = threads.max(1);
        let mut sp = Spreader {
            axis,
            nblocks,
            start: vec![0; nblocks + 1],
            order: vec![0; points],
            fill: vec![0; nblocks],
            threads,
            first_on: vec![0; grid.nx],
            rows: vec![0; grid.nx],
            cuts: vec![0; threads + 1],
        };
        sp.cut_planes();
        sp
    }

    /// The block of plane `p` (every block `BLOCK` planes, the last the rest).
    #[inline]
    fn block_of(&self, p: usize) -> usize {
        (p / BLOCK).min(self.nblocks - 1)
    }

    /// The order of the blocks, in three runs: each is (first block, count),
    /// the blocks first, first + 2, ..., first + 2 (count - 1).
    fn phases(&self) -> [(usize, usize); 3] {
        let paired = self.nblocks - self.nblocks % 2;
        [(0, paired / 2), (1, paired / 2), (self.nblocks - 1, self.nblocks - paired)]
    }

    /// Cuts the x planes into one run per thread holding about equal numbers
    /// of stencil rows, from the points counted by their first plane (a
    /// stencil's x planes are its first and the three after it, periodically);
    /// equal runs of planes when none are counted.
    fn cut_planes(&mut self) {
        let (nx, w) = (self.rows.len(), self.threads);
        self.rows.iter_mut().for_each(|r| *r = 0);
        for (p, &n) in self.first_on.iter().enumerate() {
            for a in 0..4 {
                self.rows[(p + a) % nx] += n as u64;
            }
        }
        let total: u64 = self.rows.iter().sum();
        self.cuts[0] = 0;
        if total == 0 {
            for t in 1..=w {
                self.cuts[t] = (t * nx).div_ceil(w).min(nx) as u32;
            }
            return;
        }
        let (mut plane, mut below) = (0usize, 0u64);
        for t in 1..w {
            // the first plane at which the rows before it reach t / w of all
            let want = total * t as u64 / w as u64;
            while plane < nx && below + self.rows[plane] / 2 < want {
                below += self.rows[plane];
                plane += 1;
            }
            self.cuts[t] = plane as u32;
        }
        self.cuts[w] = nx as u32;
    }

    /// Spreads point forces onto the grid, adding to `f`:
    /// f(x) += sum_k F_k w_k delta_h(x - X_k)  (dyne/cm^3), in the block order
    /// (the same for any thread count), and marks the z lines it adds to.
    pub fn spread(&mut self, grid: &Grid, stencils: &[Stencil], force: &[[f64; 3]], weight: &[f64], f: &mut ForceDensity) {
        let axis = self.axis;
        let first = |s: &Stencil| (if axis == 2 { s.iz[0] } else { s.ix[0] }) as usize;
        // counting sort of the points by block (stable: point order within a
        // block), the blocks in the order of `phases`
        let parallel = self.threads > 1 && stencils.len() >= PARALLEL_MIN_POINTS;
        self.fill.iter_mut().for_each(|c| *c = 0);
        if parallel {
            self.first_on.iter_mut().for_each(|c| *c = 0);
        }
        for s in stencils {
            let b = self.block_of(first(s));
            self.fill[b] += 1;
            if parallel {
                self.first_on[s.ix[0] as usize] += 1;
            }
        }
        let mut at = 0;
        for (first_block, count) in self.phases() {
            for m in 0..count {
                let b = first_block + 2 * m;
                self.start[b] = at;
                at += self.fill[b];
                self.fill[b] = self.start[b];
            }
        }
        for (k, s) in stencils.iter().enumerate() {
            let b = self.block_of(first(s));
            self.order[self.fill[b] as usize] = k as u32;
            self.fill[b] += 1;
        }
        if parallel {
            self.cut_planes();
        }
        let order = &self.order[..stencils.len()];
        let (out, marks, blocks) = f.shared();
        if !parallel {
            // SAFETY: one thread, all planes
            unsafe { spread_points(grid, order, stencils, force, weight, &out, marks, blocks, 0..grid.nx as u32) };
            return;
        }
        let cuts = &self.cuts;
        (0..self.threads).into_par_iter().for_each(|t| {
            // SAFETY: the runs of planes cuts[t]..cuts[t + 1] are disjoint, and
            // each thread writes only the nodes and marks of its own
            unsafe { spread_points(grid, order, stencils, force, weight, &out, marks, blocks, cuts[t]..cuts[t + 1]) };
        });
    }
}

/// Interpolates the velocity at each point: U_k = sum_x u(x) delta_h(x - X_k) h^3.
pub fn interpolate_velocity(grid: &Grid, stencils: &[Stencil], u: &[Vec<f64>; 3], out: &mut [[f64; 3]]) {
    let (ny, nz) = (grid.ny, grid.nz);
    for (s, o) in stencils.iter().zip(out.iter_mut()) {
        *o = interpolate_one(ny, nz, s, u);
    }
}

/// As [`interpolate_velocity`], split over `threads` parts of the point list.
pub fn interpolate_velocity_parallel(grid: &Grid, stencils: &[Stencil], u: &[Vec<f64>; 3], out: &mut [[f64; 3]], threads: usize) {
    if threads <= 1 || out.len() < 256 {
        return interpolate_velocity(grid, stencils, u, out);
    }
    let chunk = out.len().div_ceil(threads);
    out.par_chunks_mut(chunk).zip(stencils.par_chunks(chunk)).for_each(|(o, s)| interpolate_velocity(grid, s, u, o));
}

/// U at one point: [`interpolate_one_portable`], its rows of four z nodes
/// as AVX vectors where the processor has them (the same operations in the
/// same order, so the same bits: a test).
#[inline]
pub fn interpolate_one(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the feature was detected at run time
        return unsafe { interpolate_one_avx2(ny, nz, s, u) };
    }
    interpolate_one_portable(ny, nz, s, u)
}

/// The scalar form of [`interpolate_one`]. Partial sums are kept per z offset
/// (4 lanes), added at the end; the order is fixed, whatever the threads.
pub fn interpolate_one_portable(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    let (mut ax, mut ay, mut az) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    // the four z nodes are contiguous unless the stencil wraps
    let z0 = s.iz[0] as usize;
    let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
    for a in 0..4 {
        for b in 0..4 {
            let row = (s.ix[a] as usize * ny + s.iy[b] as usize) * nz;
            let wab = s.wx[a] * s.wy[b];
            if contiguous {
                let at = row + z0;
                let (ux, uy, uz) = (&u[0][at..at + 4], &u[1][at..at + 4], &u[2][at..at + 4]);
                for c in 0..4 {
                    let w = wab * s.wz[c];
                    ax[c] += ux[c] * w;
                    ay[c] += uy[c] * w;
                    az[c] += uz[c] * w;
                }
            } else {
                interpolate_wrapped(row, wab, s, u, [&mut ax, &mut ay, &mut az]);
            }
        }
    }
    let sum = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
    [sum(ax), sum(ay), sum(az)]
}

/// One stencil row's four nodes where they wrap in z, into the lanes.
#[inline(always)]
fn interpolate_wrapped(row: usize, wab: f64, s: &Stencil, u: &[Vec<f64>; 3], acc: [&mut [f64; 4]; 3]) {
    let [ax, ay, az] = acc;
    for c in 0..4 {
        let n = row + s.iz[c] as usize;
        let w = wab * s.wz[c];
        ax[c] += u[0][n] * w;
        ay[c] += u[1][n] * w;
        az[c] += u[2][n] * w;
    }
}

/// [`interpolate_one_portable`] with each component's four lanes in one AVX
/// register.
///
/// # Safety
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn interpolate_one_avx2(ny: usize, nz: usize, s: &Stencil, u: &[Vec<f64>; 3]) -> [f64; 3] {
    use std::arch::x86_64::*;
    let len = u[0].len().min(u[1].len()).min(u[2].len());
    let (mut ax, mut ay, mut az) = (_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd());
    let wz = _mm256_loadu_pd(s.wz.as_ptr());
    let z0 = s.iz[0] as usize;
    let contiguous = z0 + 3 < nz && s.iz[3] as usize == z0 + 3;
    let lanes = |v: __m256d| {
        let mut out = [0.0f64; 4];
        // SAFETY: four f64 into a [f64; 4]
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
        out
    };
    for a in 0..4 {
        for b in 0..4 {
            let row = (s.ix[a] as usize * ny + s.iy[b] as usize) * nz;
            let wab = s.wx[a] * s.wy[b];
            let at = row + z0;
            if contiguous && at + 4 <= len {
                let w = _mm256_mul_pd(_mm256_set1_pd(wab), wz);
                // SAFETY: at + 4 <= the length of each component
                let (ux, uy, uz) = unsafe {
                    (
                        _mm256_loadu_pd(u[0].as_ptr().add(at)),
                        _mm256_loadu_pd(u[1].as_ptr().add(at)),
                        _mm256_loadu_pd(u[2].as_ptr().add(at)),
                    )
                };
                ax = _mm256_add_pd(ax, _mm256_mul_pd(ux, w));
                ay = _mm256_add_pd(ay, _mm256_mul_pd(uy, w));
                az = _mm256_add_pd(az, _mm256_mul_pd(uz, w));
            } else {
                // a wrapping row (or, never for a stencil of this grid, one
                // past the end: indexed, so it panics as the scalar form does)
                let (mut lx, mut ly, mut lz) = (lanes(ax), lanes(ay), lanes(az));
                if contiguous {
                    for c in 0..4 {
                        let w = wab * s.wz[c];
                        lx[c] += u[0][at + c] * w;
                        ly[c] += u[1][at + c] * w;
                        lz[c] += u[2][at + c] * w;
                    }
                } else {
                    interpolate_wrapped(row, wab, s, u, [&mut lx, &mut ly, &mut lz]);
                }
                (ax, ay, az) = (_mm256_loadu_pd(lx.as_ptr()), _mm256_loadu_pd(ly.as_ptr()), _mm256_loadu_pd(lz.as_ptr()));
            }
        }
    }
    let sum = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
    [sum(lanes(ax)), sum(lanes(ay)), sum(lanes(az))]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_sums_to_one_and_has_the_even_odd_property() {
        for &x in &[0.0, 0.1, 0.37, 0.5, 0.99] {
            let all: f64 = (-3..=3).map(|m| phi(x - m as f64)).sum();
            let even: f64 = (-3..=3).filter(|m| m % 2 == 0).map(|m| phi(x - m as f64)).sum();
            assert!((all - 1.0).abs() < 1e-14, "sum {all}");
            assert!((even - 0.5).abs() < 1e-14, "even sum {even}");
        }
        assert_eq!(phi(2.0), 0.0);
        assert!((phi(0.5) - (2.0 + 2f64.sqrt()) / 8.0).abs() < 1e-15);
        assert!((phi(1.5) - (2.0 - 2f64.sqrt()) / 8.0).abs() < 1e-15);
    }

    #[test]
    fn stencil_weights_are_phi_at_the_offsets_and_wrap() {
        let grid = Grid::new(4, 5, 1, 0.3);
        for &x in &[0.0, 0.01, 0.299, 0.3, 0.45, 1.17, -0.2, -1.3, 7.99] {
            let st = Stencil::at(&grid, &[x, x, x]);
            let s = x / grid.h;
            let base = s.floor() as i64 - 1;
            for q in 0..4 {
                let node = base + q as i64;
                assert!((st.wx[q] - phi(s - node as f64)).abs() < 1e-15, "x={x} q={q}: {} vs {}", st.wx[q], phi(s - node as f64));
                assert_eq!(st.ix[q] as usize, Grid::wrap(node, 4), "x={x} q={q}");
                assert_eq!(st.iy[q] as usize, Grid::wrap(node, 5), "x={x} q={q}");
                assert_eq!(st.iz[q], 0, "x={x} q={q}: one node in z");
            }
            assert!((st.wy.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn spread_and_interpolate_are_adjoint() {
        let grid = Grid::new(8, 8, 16, 0.25);
        let n = grid.len();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let points: Vec<[f64; 3]> = (0..50).map(|_| [rnd() * 3.0 - 0.5, rnd() * 2.0, rnd() * 5.0 - 1.0]).collect();
        let force: Vec<[f64; 3]> = (0..50).map(|_| [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5]).collect();
        let weight: Vec<f64> = (0..50).map(|_| 0.01 + rnd() * 0.02).collect();
        let u: [Vec<f64>; 3] = std::array::from_fn(|_| (0..n).map(|_| rnd() - 0.5).collect());
        let mut st = Vec::new();
        compute_stencils(&grid, &points, &mut st);
        let mut density = ForceDensity::new(&grid);
        // the spreader the step uses (8x8x16: four blocks of z planes)
        Spreader::new(&grid, points.len(), 1).spread(&grid, &st, &force, &weight, &mut density);
        let f = density.components();
        // every line holding force is marked (the step reads only those)
        for l in 0..grid.nx * grid.ny {
            let holds = (0..3).any(|c| f[c][l * grid.nz..(l + 1) * grid.nz].iter().any(|v| *v != 0.0));
            let span = density.span(l).unwrap_or(0..0);
            let outside = (0..3)
                .any(|c| f[c][l * grid.nz..(l + 1) * grid.nz].iter().enumerate().any(|(k, v)| *v != 0.0 && !span.contains(&k)));
            assert!(!holds || !outside, "line {l} holds force outside its mark {span:?}");
        }
        let mut uk = vec![[0.0; 3]; 50];
        interpolate_velocity(&grid, &st, &u, &mut uk);
        let lhs: f64 = (0..3).map(|c| f[c].iter().zip(&u[c]).map(|(a, b)| a * b).sum::<f64>()).sum::<f64>() * grid.cell_volume();
        let rhs: f64 = (0..50).map(|k| (0..3).map(|c| force[k][c] * uk[k][c]).sum::<f64>() * weight[k]).sum();
        assert!((lhs - rhs).abs() <= 1e-13 * lhs.abs().max(1.0), "{lhs} vs {rhs}");
        // total force is conserved by spreading
        let total: f64 = f[2].iter().sum::<f64>() * grid.cell_volume();
        let want: f64 = (0..50).map(|k| force[k][2] * weight[k]).sum();
        assert!((total - want).abs() < 1e-13);
    }

    #[test]
    fn the_vector_kernels_are_the_portable_ones_bit_for_bit() {
        // points all over the box, a third of them within 2 h of the z wrap,
        // so both the contiguous and the wrapping rows are taken
        let grid = Grid::new(8, 6, 16, 0.25);
        let mut seed = 777u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let np = 300;
        let points: Vec<[f64; 3]> = (0..np)
            .map(|k| {
                let z = if k % 3 == 0 { (rnd() * 4.0 - 2.0) * grid.h } else { rnd() * grid.lz };
                [rnd() * grid.lx * 2.0 - grid.lx * 0.5, rnd() * grid.ly, z]
            })
            .collect();
        let mut st = Vec::new();
        compute_stencils(&grid, &points, &mut st);
        assert!(st.iter().any(|s| s.iz[3] != s.iz[0] + 3) && st.iter().any(|s| s.iz[3] == s.iz[0] + 3));
        let u: [Vec<f64>; 3] = std::array::from_fn(|_| (0..grid.len()).map(|_| rnd() - 0.5).collect());
        for s in &st {
            let (got, want) = (interpolate_one(grid.ny, grid.nz, s, &u), interpolate_one_portable(grid.ny, grid.nz, s, &u));
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{s:?}");
        }
        let force: Vec<[f64; 3]> = (0..np).map(|_| [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5]).collect();
        let weight: Vec<f64> = (0..np).map(|_| 0.01 + rnd() * 0.02).collect();
        let order: Vec<u32> = (0..np as u32).collect();
        let (mut one, mut two) = (ForceDensity::new(&grid), ForceDensity::new(&grid));
        // SAFETY: one thread
        unsafe {
            let (out, marks, blocks) = one.shared();
            spread_points(&grid, &order, &st, &force, &weight, &out, marks, blocks, 0..8);
            let (out, marks, blocks) = two.shared();
            spread_points_portable(&grid, &order, &st, &force, &weight, &out, marks, blocks, 0..8);
        }
        for c in 0..3 {
            let (a, b) = (one.components()[c], two.components()[c]);
            assert!(a.iter().any(|v| *v != 0.0));
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "component {c}");
        }
    }

    /// A grid cut by the spreader into `n` planes along x (`axis_z`: along z).
    fn cut_grid(n: usize, axis_z: bool) -> Grid {
        if axis_z {
            assert!(n >= 4 * BLOCK, "the spreader cuts z only from {} planes", 4 * BLOCK);
            Grid::new(8, 8, n, 0.25)
        } else {
            Grid::new(n, 8, 8, 0.25)
        }
    }

    #[test]
    fn the_order_takes_every_block_once_even_ones_first() {
        for axis_z in [false, true] {
            for n in 1..=80 {
                if axis_z && n < 4 * BLOCK {
                    continue;
                }
                let sp = Spreader::new(&cut_grid(n, axis_z), 0, 2);
                assert_eq!(sp.axis, if axis_z { 2 } else { 0 }, "n = {n}");
                let order: Vec<usize> =
                    sp.phases().iter().flat_map(|&(first, count)| (0..count).map(move |m| first + 2 * m)).collect();
                let mut seen = vec![0usize; sp.nblocks];
                order.iter().for_each(|&b| seen[b] += 1);
                assert!(seen.iter().all(|&c| c == 1), "n = {n}: every block once, got {order:?}");
                let evens = order.iter().take_while(|&&b| b % 2 == 0).count();
                assert!(evens >= sp.nblocks / 2, "n = {n}: the even blocks first, got {order:?}");
            }
        }
    }

    /// Random points on `grid`, half of them crowding the periodic wrap (within
    /// 3 h of x = 0 and z = 0), and a crowd of `crowd` on one z plane at
    /// x, y = 1.5 h... (the sealed loop's baffle), with forces and weights.
    fn scattered_points(grid: &Grid, np: usize, crowd: usize, seed: &mut u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<f64>) {
        let mut rnd = || {
            *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (*seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut points = Vec::with_capacity(np + crowd);
        for _ in 0..np {
            let mut coord = |len: f64| if rnd() < 0.5 { rnd() * len * 1.5 - 0.2 } else { (rnd() * 6.0 - 3.0) * grid.h };
            points.push([coord(grid.lx), coord(grid.ly), coord(grid.lz)]);
        }
        let side = (crowd as f64).sqrt().ceil() as usize;
        for q in 0..crowd {
            let (i, j) = (q / side, q % side);
            points.push([(i as f64 + 0.5) * grid.lx / side as f64, (j as f64 + 0.5) * grid.ly / side as f64, 0.41 * grid.lz]);
        }
        let n = points.len();
        let force: Vec<[f64; 3]> = (0..n).map(|_| [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5]).collect();
        let weight: Vec<f64> = (0..n).map(|_| 0.01 + rnd() * 0.02).collect();
        (points, force, weight)
    }

    /// The spreading as the order defines it, one node at a time: the points
    /// sorted by the rank of their block in `phases` (stably), each adding
    /// F w / h^3 (wx wy) wz to its 64 nodes, x outer, z inner.
    fn reference_spread(grid: &Grid, st: &[Stencil], force: &[[f64; 3]], weight: &[f64]) -> [Vec<f64>; 3] {
        let sp = Spreader::new(grid, st.len(), 1);
        let rank: Vec<usize> = {
            let order: Vec<usize> =
                sp.phases().iter().flat_map(|&(first, count)| (0..count).map(move |m| first + 2 * m)).collect();
            let mut rank = vec![0; sp.nblocks];
            order.iter().enumerate().for_each(|(r, &b)| rank[b] = r);
            rank
        };
        let first = |s: &Stencil| (if sp.axis == 2 { s.iz[0] } else { s.ix[0] }) as usize;
        let mut ks: Vec<usize> = (0..st.len()).collect();
        ks.sort_by_key(|&k| rank[sp.block_of(first(&st[k]))]);
        let mut f: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; grid.len()]);
        for k in ks {
            let s = &st[k];
            let scale = weight[k] / grid.cell_volume();
            for a in 0..4 {
                for b in 0..4 {
                    let wab = s.wx[a] * s.wy[b];
                    for q in 0..4 {
                        let n = (s.ix[a] as usize * grid.ny + s.iy[b] as usize) * grid.nz + s.iz[q] as usize;
                        for c in 0..3 {
                            f[c][n] += force[k][c] * scale * (wab * s.wz[q]);
                        }
                    }
                }
            }
        }
        f
    }

    #[test]
    fn spreading_on_any_thread_count_is_bit_identical_to_the_order_it_defines() {
        let pools: Vec<rayon::ThreadPool> =
            [2, 3].iter().map(|&t| rayon::ThreadPoolBuilder::new().num_threads(t).build().unwrap()).collect();
        let mut seed = 987654321u64;
        for axis_z in [false, true] {
            for n in 8..=40 {
                if axis_z && n < 4 * BLOCK {
                    continue;
                }
                let grid = cut_grid(n, axis_z);
                let (points, force, weight) = scattered_points(&grid, 6_000, 900, &mut seed);
                let mut st = Vec::new();
                compute_stencils(&grid, &points, &mut st);
                let want = reference_spread(&grid, &st, &force, &weight);
                let mut cases = vec![(1, None)];
                cases.extend(pools.iter().map(|p| (p.current_num_threads(), Some(p))));
                for (threads, pool) in cases {
                    // one spreader over rounds (it keeps its counts between them)
                    let mut sp = Spreader::new(&grid, st.len(), threads);
                    for round in 0..3 {
                        let mut got = ForceDensity::new(&grid);
                        match pool {
                            Some(p) => p.install(|| sp.spread(&grid, &st, &force, &weight, &mut got)),
                            None => sp.spread(&grid, &st, &force, &weight, &mut got),
                        }
                        for (c, a) in want.iter().enumerate() {
                            let b = got.components()[c];
                            if let Some(i) = (0..a.len()).find(|&i| a[i].to_bits() != b[i].to_bits()) {
                                panic!(
                                    "n = {n} ({}), {threads} threads, round {round}: component {c} node {i}: {:e} by the order, {:e} spread",
                                    if axis_z { "z" } else { "x" },
                                    a[i],
                                    b[i]
                                );
                            }
                        }
                        for l in 0..grid.nx * grid.ny {
                            let holds = (0..3).any(|c| want[c][l * grid.nz..(l + 1) * grid.nz].iter().any(|v| *v != 0.0));
                            let span = got.span(l).unwrap_or(0..0);
                            let outside = (0..3).any(|c| {
                                want[c][l * grid.nz..(l + 1) * grid.nz]
                                    .iter()
                                    .enumerate()
                                    .any(|(k, v)| *v != 0.0 && !span.contains(&k))
                            });
                            assert!(
                                !holds || !outside,
                                "n = {n}, {threads} threads: line {l} holds force outside its mark {span:?}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn threads_take_runs_of_x_planes_with_equal_shares_of_the_rows() {
        // the paper grid's cross-section with a baffle-like crowd of 3 600
        // points on one plane: runs cut by the rows counted in the spreading
        let grid = Grid::new(32, 32, 64, 0.125);
        let mut seed = 4242u64;
        let (points, force, weight) = scattered_points(&grid, 2_000, 3_600, &mut seed);
        let mut st = Vec::new();
        compute_stencils(&grid, &points, &mut st);
        let mut rows = vec![0u64; grid.nx];
        for s in &st {
            s.ix.iter().for_each(|&i| rows[i as usize] += 1);
        }
        let most = *rows.iter().max().unwrap();
        for threads in [2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut sp = Spreader::new(&grid, st.len(), threads);
            let mut f = ForceDensity::new(&grid);
            pool.install(|| sp.spread(&grid, &st, &force, &weight, &mut f));
            assert_eq!(sp.rows, rows, "{threads} threads: every row counted once");
            assert_eq!((sp.cuts[0], sp.cuts[threads]), (0, 32));
            let share: Vec<u64> = (0..threads).map(|t| rows[sp.cuts[t] as usize..sp.cuts[t + 1] as usize].iter().sum()).collect();
            let even = 4 * st.len() as u64 / threads as u64;
            assert!(
                share.iter().all(|&s| s.abs_diff(even) <= most),
                "{threads} threads: runs {:?} hold {share:?} rows, {even} each would be even (one plane holds up to {most})",
                sp.cuts
            );
        }
    }
}
