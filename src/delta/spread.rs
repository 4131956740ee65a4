//! Spreading the points' forces to the grid (docs/method.md 2), in a fixed
//! order whatever the threads.

use super::Stencil;
use crate::fluid::force::{mark, Blocks, ForceDensity, Mark};
use crate::grid::Grid;
use crate::parallel::Shared;
use rayon::prelude::*;
use std::ops::Range;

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
pub(super) unsafe fn spread_points(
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
pub(super) unsafe fn spread_points_portable(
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
    pub(super) axis: usize,
    pub(super) nblocks: usize,
    start: Vec<u32>,
    order: Vec<u32>,
    fill: Vec<u32>,
    threads: usize,
    /// per x plane: the points whose stencil starts on it (this spreading)
    first_on: Vec<u32>,
    /// per x plane: the stencil rows on it (this spreading)
    pub(super) rows: Vec<u64>,
    /// thread t takes the x planes cuts[t]..cuts[t + 1]
    pub(super) cuts: Vec<u32>,
}

pub(super) const BLOCK: usize = 4;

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
    pub(super) fn block_of(&self, p: usize) -> usize {
        (p / BLOCK).min(self.nblocks - 1)
    }

    /// The order of the blocks, in three runs: each is (first block, count),
    /// the blocks first, first + 2, ..., first + 2 (count - 1).
    pub(super) fn phases(&self) -> [(usize, usize); 3] {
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
