//! The periodic grid (docs/method.md 1): Nx x Ny x Nz nodes at (i h, j h, k h),
//! one spacing h; fields are flat arrays indexed (i*Ny + j)*Nz + k, z contiguous
//! (the longest direction of the tube scenes, so the real transform runs over it).

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub nx: usize,
    pub ny: usize,
    pub nz: usize,
    /// cm
    pub h: f64,
    /// box lengths, cm
    pub lx: f64,
    pub ly: f64,
    pub lz: f64,
}

impl Grid {
    pub fn new(nx: usize, ny: usize, nz: usize, h: f64) -> Grid {
        Grid { nx, ny, nz, h, lx: nx as f64 * h, ly: ny as f64 * h, lz: nz as f64 * h }
    }

    /// Number of nodes.
    #[inline]
    pub fn len(&self) -> usize {
        self.nx * self.ny * self.nz
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * self.ny + j) * self.nz + k
    }

    /// Wraps a (possibly negative) node index into 0..n.
    #[inline]
    pub fn wrap(idx: i64, n: usize) -> usize {
        idx.rem_euclid(n as i64) as usize
    }

    /// Node volume h^3, cm^3.
    #[inline]
    pub fn cell_volume(&self) -> f64 {
        self.h * self.h * self.h
    }
}
