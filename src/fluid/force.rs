//! The force density the structure spreads onto the grid, with a mark on each
//! z line that received any: a tube fills a few percent of the box (the paper
//! scene: 16% of the lines, a quarter of each), so the fluid step reads and
//! clears only the marked lines instead of streaming 6 MB of zeros.

use crate::grid::Grid;
use crate::parallel::Shared;
use std::sync::atomic::{AtomicBool, Ordering};

pub struct ForceDensity {
    /// f_x, f_y, f_z on the nodes, dyne/cm^3; zero on every unmarked line
    f: [Vec<f64>; 3],
    /// per z line (i Ny + j): may be non-zero. Atomic so that the spreading's
    /// threads, whose blocks of z planes share lines, can mark them (relaxed
    /// stores of `true`: plain moves)
    marked: Vec<AtomicBool>,
}

impl ForceDensity {
    /// Zero everywhere, nothing marked.
    pub fn new(grid: &Grid) -> ForceDensity {
        ForceDensity { f: std::array::from_fn(|_| vec![0.0; grid.len()]), marked: (0..grid.nx * grid.ny).map(|_| AtomicBool::new(false)).collect() }
    }

    /// Any field, every line marked.
    pub fn from_fields(grid: &Grid, f: [Vec<f64>; 3]) -> ForceDensity {
        assert!(f.iter().all(|c| c.len() == grid.len()), "one value per node");
        ForceDensity { f, marked: (0..grid.nx * grid.ny).map(|_| AtomicBool::new(true)).collect() }
    }

    pub fn components(&self) -> &[Vec<f64>; 3] {
        &self.f
    }

    /// The components to write from the parts of a partitioned loop, and the marks.
    pub(crate) fn shared(&mut self) -> ([Shared<f64>; 3], &[AtomicBool]) {
        let [a, b, c] = &mut self.f;
        ([Shared::new(a), Shared::new(b), Shared::new(c)], &self.marked)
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
