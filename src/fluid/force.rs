//! The force density the structure spreads onto the grid, with a mark on each
//! z line that received any: a tube fills a few percent of the box (the paper
//! scene: 16% of the lines, a quarter of each), so the fluid step reads and
//! clears only the marked lines instead of streaming 6 MB of zeros.

use crate::grid::Grid;
use crate::parallel::Shared;
use std::sync::atomic::{AtomicBool, Ordering};

pub struct ForceDensity {
    /// f_x, f_y, f_z on the nodes, dyne/cm^3, in one allocation at `offset`;
    /// zero on every unmarked line
    data: Vec<f64>,
    offset: [usize; 3],
    len: usize,
    /// per z line (i Ny + j): may be non-zero. Atomic so that the spreading's
    /// threads, whose blocks of z planes share lines, can mark them (relaxed
    /// stores of `true`: plain moves)
    marked: Vec<AtomicBool>,
}

/// Gap between the components, values. Three separate field allocations
/// start at the same offset within a 4 KiB page, so the spreading's
/// read-modify-write of f_y right after the one of f_x at the same node looks
/// to the processor like a read of the store just made (4K aliasing) and
/// waits for it; 1280 and 2560 bytes apart, the three never collide.
/// (Measured: the spreading of the paper scene, one thread, 1.55 -> 0.63 ms.)
const GAP: usize = 160;

impl ForceDensity {
    /// Zero everywhere, nothing marked.
    pub fn new(grid: &Grid) -> ForceDensity {
        let n = grid.len();
        let offset = [0, n + GAP, 2 * (n + GAP)];
        ForceDensity { data: vec![0.0; 3 * n + 2 * GAP], offset, len: n, marked: (0..grid.nx * grid.ny).map(|_| AtomicBool::new(false)).collect() }
    }

    /// Any field, every line marked.
    pub fn from_fields(grid: &Grid, f: [Vec<f64>; 3]) -> ForceDensity {
        assert!(f.iter().all(|c| c.len() == grid.len()), "one value per node");
        let mut d = ForceDensity::new(grid);
        for c in 0..3 {
            d.data[d.offset[c]..d.offset[c] + d.len].copy_from_slice(&f[c]);
        }
        d.marked.iter().for_each(|m| m.store(true, Ordering::Relaxed));
        d
    }

    /// f_x, f_y, f_z, dyne/cm^3, index (i Ny + j) Nz + k.
    pub fn components(&self) -> [&[f64]; 3] {
        self.offset.map(|o| &self.data[o..o + self.len])
    }

    /// The components to write from the parts of a partitioned loop, and the marks.
    pub(crate) fn shared(&mut self) -> ([Shared<f64>; 3], &[AtomicBool]) {
        let (len, offset) = (self.len, self.offset);
        let (a, rest) = self.data.split_at_mut(offset[1]);
        let (b, c) = rest.split_at_mut(offset[2] - offset[1]);
        ([Shared::new(&mut a[..len]), Shared::new(&mut b[..len]), Shared::new(&mut c[..len])], &self.marked)
    }

    /// Whether z line `l` (i Ny + j) is marked.
    pub fn is_marked(&self, l: usize) -> bool {
        self.marked[l].load(Ordering::Relaxed)
    }

    /// Whether any line is marked (tests: a consumed force leaves none).
    pub fn any_marked(&self) -> bool {
        self.marked.iter().any(|m| m.load(Ordering::Relaxed))
    }
}

/// Marks line `l` as holding force.
#[inline(always)]
pub(crate) fn mark(marked: &[AtomicBool], l: usize) {
    // a load first: the threads spreading other z blocks mark the same lines,
    // and a store each time would bounce the cache line between the cores
    if !marked[l].load(Ordering::Relaxed) {
        marked[l].store(true, Ordering::Relaxed);
    }
}

/// Whether line `l` holds force; clears the mark (the caller zeroes the line).
#[inline(always)]
pub(crate) fn take(marked: &[AtomicBool], l: usize) -> bool {
    let m = marked[l].load(Ordering::Relaxed);
    if m {
        marked[l].store(false, Ordering::Relaxed);
    }
    m
}
