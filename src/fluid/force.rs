//! The force density the structure spreads onto the grid, with a mark on each
//! z line that received any: which of its 64 blocks of z nodes may be
//! non-zero. A tube fills a few percent of the box (the paper scene: 16% of
//! the lines, a quarter of each) and a sealed loop's baffle crosses every line
//! in a few nodes, so the fluid step reads and clears only the marked blocks'
//! span instead of streaming 6 MB of zeros (docs/performance.md, "Where the
//! speed targets stand").

use crate::grid::Grid;
use crate::parallel::Shared;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

/// A line's mark: bit b set when z nodes b B .. (b + 1) B may hold force, B =
/// `Blocks::size` (Nz / 64 rounded up); 0 is unmarked.
pub(crate) type Mark = AtomicU64;

/// How z nodes fall into a line mark's 64 blocks.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Blocks {
    size: usize,
    nz: usize,
}

impl Blocks {
    pub(crate) fn new(nz: usize) -> Blocks {
        Blocks { size: nz.div_ceil(64).max(1), nz }
    }

    /// The bits of the blocks that nodes z0 .. z0 + 4 touch, or every bit
    /// when the four wrap (`contiguous` false).
    #[inline(always)]
    pub(crate) fn of_stencil(self, z0: usize, contiguous: bool) -> u64 {
        if !contiguous {
            return u64::MAX;
        }
        let (b0, b1) = (z0 / self.size, (z0 + 3) / self.size);
        (u64::MAX >> (63 - b1)) & (u64::MAX << b0)
    }

    /// The z nodes from the first marked block to the end of the last.
    #[inline(always)]
    pub(crate) fn span(self, bits: u64) -> Option<Range<usize>> {
        (bits != 0).then(|| {
            let (first, last) = (bits.trailing_zeros() as usize, 63 - bits.leading_zeros() as usize);
            (first * self.size).min(self.nz)..((last + 1) * self.size).min(self.nz)
        })
    }
}

/// Adds `bits` to line `l`'s mark. Only the worker that owns the line's x
/// plane marks it during a spreading (relaxed: plain moves).
#[inline(always)]
pub(crate) fn mark(marks: &[Mark], l: usize, bits: u64) {
    let m = &marks[l];
    m.store(m.load(Ordering::Relaxed) | bits, Ordering::Relaxed);
}

pub struct ForceDensity {
    /// f_x, f_y, f_z on the nodes, dyne/cm^3, in one allocation at `offset`;
    /// zero on every unmarked line
    data: Vec<f64>,
    offset: [usize; 3],
    len: usize,
    /// per z line (i Ny + j): the blocks of z nodes that may be non-zero. Set
    /// by the spreading before it adds anything; atomic (relaxed: plain moves)
    /// so that the fluid step's parts can read and clear the lines each owns
    /// through a shared borrow
    marked: Vec<Mark>,
    blocks: Blocks,
}

/// Gap between the components, values. Three separate field allocations
/// start at the same offset within a 4 KiB page, so the spreading's
/// read-modify-write of f_y right after the one of f_x at the same node looks
/// to the processor like a read of the store just made (4K aliasing) and
/// waits for it; 1280 and 2560 bytes apart, the three never collide
/// (docs/performance.md, "Numbers behind the code").
const GAP: usize = 160; // a multiple of 8: the components stay line-aligned

impl ForceDensity {
    /// Zero everywhere, nothing marked.
    pub fn new(grid: &Grid) -> ForceDensity {
        let n = grid.len();
        let data = vec![0.0; 3 * n + 2 * GAP + 8];
        // Each component starts on a 64-byte line (the allocation itself is
        // only 16-byte aligned), so with Nz a multiple of 8 the spreading's
        // blocks of 4 z planes of one colour never share a cache line: two
        // threads spreading neighbouring blocks would otherwise pass the
        // lines at their boundary back and forth (docs/performance.md,
        // "Numbers behind the code").
        let shift = (64 - data.as_ptr() as usize % 64) % 64 / 8;
        let offset = [shift, shift + n + GAP, shift + 2 * (n + GAP)];
        ForceDensity {
            data,
            offset,
            len: n,
            marked: (0..grid.nx * grid.ny).map(|_| Mark::new(0)).collect(),
            blocks: Blocks::new(grid.nz),
        }
    }

    /// Any field, every line marked whole.
    pub fn from_fields(grid: &Grid, f: [Vec<f64>; 3]) -> ForceDensity {
        assert!(f.iter().all(|c| c.len() == grid.len()), "one value per node");
        let mut d = ForceDensity::new(grid);
        for (o, fc) in d.offset.into_iter().zip(&f) {
            d.data[o..o + d.len].copy_from_slice(fc);
        }
        d.marked.iter().for_each(|m| m.store(u64::MAX, Ordering::Relaxed));
        d
    }

    /// f_x, f_y, f_z, dyne/cm^3, index (i Ny + j) Nz + k.
    pub fn components(&self) -> [&[f64]; 3] {
        self.offset.map(|o| &self.data[o..o + self.len])
    }

    /// The components to write from the parts of a partitioned loop, the marks
    /// and how z nodes fall into their blocks.
    pub(crate) fn shared(&mut self) -> ([Shared<'_, f64>; 3], &[Mark], Blocks) {
        let (len, offset) = (self.len, self.offset);
        let (a, rest) = self.data.split_at_mut(offset[1]);
        let (b, c) = rest.split_at_mut(offset[2] - offset[1]);
        let parts = [Shared::new(&mut a[offset[0]..offset[0] + len]), Shared::new(&mut b[..len]), Shared::new(&mut c[..len])];
        (parts, &self.marked, self.blocks)
    }

    /// The z nodes of line `l` (i Ny + j) that may hold force; `None`: none.
    pub fn span(&self, l: usize) -> Option<Range<usize>> {
        self.blocks.span(self.marked[l].load(Ordering::Relaxed))
    }

    /// Whether any line is marked (tests: a consumed force leaves none).
    pub fn any_marked(&self) -> bool {
        self.marked.iter().any(|m| m.load(Ordering::Relaxed) != 0)
    }
}

/// The z nodes of line `l` that may hold force; clears the mark (the caller
/// zeroes them).
#[inline(always)]
pub(crate) fn take(marked: &[Mark], blocks: Blocks, l: usize) -> Option<Range<usize>> {
    let bits = marked[l].load(Ordering::Relaxed);
    if bits != 0 {
        marked[l].store(0, Ordering::Relaxed);
    }
    blocks.span(bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_are_line_aligned_apart_in_the_page_and_round_trip() {
        let grid = Grid::new(4, 4, 8, 0.25);
        let f: [Vec<f64>; 3] = std::array::from_fn(|c| (0..grid.len()).map(|n| (n * 3 + c) as f64).collect());
        let d = ForceDensity::from_fields(&grid, f.clone());
        let parts = d.components();
        for c in 0..3 {
            assert_eq!(parts[c], &f[c][..], "component {c}");
            assert_eq!(parts[c].as_ptr() as usize % 64, 0, "component {c} starts on a cache line");
        }
        // no two components at the same offset within a 4 KiB page
        let page = |c: usize| parts[c].as_ptr() as usize % 4096;
        assert!(page(0) != page(1) && page(1) != page(2) && page(0) != page(2));
        assert!((0..grid.nx * grid.ny).all(|l| d.span(l) == Some(0..grid.nz)));
    }

    #[test]
    fn a_stencils_blocks_cover_its_nodes_and_the_span_covers_the_blocks() {
        for nz in [1usize, 7, 16, 64, 65, 256, 300, 4096] {
            let b = Blocks::new(nz);
            for z0 in 0..nz.saturating_sub(3) {
                let bits = b.of_stencil(z0, true);
                let span = b.span(bits).unwrap();
                assert!(span.start <= z0 && z0 + 4 <= span.end && span.end <= nz, "nz {nz}, z0 {z0}: {span:?}");
                assert!(span.end - span.start <= 4 + 2 * b.size, "nz {nz}, z0 {z0}: {span:?} too wide");
            }
            assert_eq!(b.span(b.of_stencil(0, false)), Some(0..nz), "a wrapped stencil marks the whole line");
            assert_eq!(b.span(0), None);
        }
    }
}
