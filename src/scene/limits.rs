//! Bounds on every size a scene may ask for, and on the memory it needs. A
//! simulation lives in someone else's process (the FMU):
//! an allocation that fails aborts that process and cannot be caught, so every
//! size is checked, with overflow-checked products, before anything is
//! allocated, and the memory a scene needs is estimated and held against a
//! limit (`TUBEPUMP_MEMORY_LIMIT_MB` raises it).

use super::Scene;
use crate::error::Error;

/// The environment variable that sets the memory limit, in MiB.
pub const MEMORY_LIMIT_ENV: &str = "TUBEPUMP_MEMORY_LIMIT_MB";

/// Default memory limit: 4 GiB, room for `paper` refined 4x (16.8 M nodes,
/// about 2.2 GB) on a workstation; larger runs raise it on purpose.
const DEFAULT_MEMORY_LIMIT_MB: u64 = 4096;

/// Largest nodes along one direction: 4096 (a 4096-point FFT line; the paper
/// grid is 32 x 32 x 256).
pub const MAX_NODES_PER_DIRECTION: usize = 4096;
/// Largest tube: points around and rings along (the paper: 80 x 129).
pub const MAX_M1: usize = 4096;
pub const MAX_M2: usize = 65536;
/// Largest circle (the paper's: 402 points).
pub const MAX_CIRCLE_N: usize = 1 << 22;
/// Flux stations: outputs a user reads; 1024 is far beyond any study.
pub const MAX_STATIONS: usize = 1024;
/// Sub-cells per side for the lumen areas: the cost is (cells) x S^2 at build
/// time (S = 1e4 took 25 s); 256 resolves a cell's area to 1e-5 of it.
pub const MAX_AREA_SUBSAMPLES: usize = 256;
/// Mixing cubes per direction, and in all (27 tracers in half of them).
pub const MAX_MIXING_CELLS_PER_DIRECTION: usize = 4096;
pub const MAX_MIXING_CELLS: usize = 1 << 20;

/// Bytes the simulation keeps per grid node: velocity (24), force density
/// (24), the three half spectra (about 24 + 48 / Nz), the FMU's rollback copy
/// of the velocity (24) and a serialized state (24), rounded up.
const BYTES_PER_NODE: u64 = 160;
/// Per structure point: positions, initial positions, weight, force, stencil
/// (144), interpolated velocity, tether target, springs and bends (about 200),
/// rollback and serialized copies; rounded up.
const BYTES_PER_POINT: u64 = 768;
/// Per tracer: position, stencil, velocity and two copies.
const BYTES_PER_TRACER: u64 = 256;

/// The limits in force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    pub memory_bytes: u64,
}

/// The memory limit in bytes: `TUBEPUMP_MEMORY_LIMIT_MB` if set to a whole
/// number of MiB, else 4 GiB.
pub fn memory_limit_bytes() -> u64 {
    std::env::var(MEMORY_LIMIT_ENV)
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok())
        .unwrap_or(DEFAULT_MEMORY_LIMIT_MB)
        .saturating_mul(1 << 20)
}

fn mul(a: u64, b: u64, what: &str) -> Result<u64, Error> {
    a.checked_mul(b).ok_or_else(|| Error::invalid(what, format!("{a} x {b}"), "a product that fits in 64 bits"))
}

/// The memory a scene's simulation needs, bytes (an estimate, from above), or
/// an error when a product of its sizes overflows.
pub fn estimate_memory_bytes(s: &Scene) -> Result<u64, Error> {
    let nodes = mul(mul(s.nx as u64, s.ny as u64, "Nx Ny")?, s.nz as u64, "Nx Ny Nz")?;
    let mut points = 0u64;
    let mut cells = 0u64;
    if let Some(t) = s.tube() {
        points = mul(t.m1 as u64, t.m2 as u64, "M1 M2")?;
        // each station keeps the lumen's cells: at most Nx Ny
        cells = mul(t.n_stations as u64, (s.nx * s.ny) as u64, "n_stations Nx Ny")?;
    }
    if let Some(c) = s.circle_part() {
        points = c.n.max((2.0 * std::f64::consts::PI * c.radius / (0.5 * s.spacing())).round().min(1e18) as usize) as u64;
    }
    if s.baffle().is_some() {
        points = points.saturating_add(4 * (s.nx * s.ny) as u64);
    }
    let mut tracers = 0u64;
    if let Some(m) = s.mixing() {
        let c = m.mixing_cells;
        tracers = mul(mul(mul(c[0] as u64, c[1] as u64, "mixing_cells")?, c[2] as u64, "mixing_cells")?, 27, "tracers")?;
    }
    let total = [
        mul(nodes, BYTES_PER_NODE, "grid memory")?,
        mul(points, BYTES_PER_POINT, "point memory")?,
        mul(tracers, BYTES_PER_TRACER, "tracer memory")?,
        mul(cells, 16, "station memory")?,
    ];
    Ok(total.iter().fold(0u64, |a, b| a.saturating_add(*b)))
}

impl Limits {
    pub fn from_env() -> Limits {
        Limits { memory_bytes: memory_limit_bytes() }
    }

    /// Every size within its bound, then the memory estimate within the limit.
    pub fn check(&self, s: &Scene) -> Result<(), Error> {
        let bound = |k: &str, n: usize, max: usize, why: &str| -> Result<(), Error> {
            if n > max {
                Err(Error::invalid(k, n, format!("at most {max} ({why})")))
            } else {
                Ok(())
            }
        };
        for (k, n) in [("Nx", s.nx), ("Ny", s.ny), ("Nz", s.nz)] {
            bound(k, n, MAX_NODES_PER_DIRECTION, "nodes along one direction")?;
        }
        if let Some(t) = s.tube() {
            bound("M1", t.m1, MAX_M1, "points around the tube")?;
            bound("M2", t.m2, MAX_M2, "rings along the tube")?;
            bound("n_stations", t.n_stations, MAX_STATIONS, "flux stations")?;
            bound(
                "area_subsamples",
                t.area_subsamples,
                MAX_AREA_SUBSAMPLES,
                "its cost grows as its square; 256 resolves a cell to 1e-5",
            )?;
        }
        if let Some(c) = s.circle_part() {
            bound("circle_N", c.n, MAX_CIRCLE_N, "points on the circle")?;
        }
        if let Some(m) = s.mixing() {
            for &c in &m.mixing_cells {
                bound("mixing_cells", c, MAX_MIXING_CELLS_PER_DIRECTION, "cubes along one direction")?;
            }
            let total = m.mixing_cells.iter().fold(1usize, |a, &c| a.saturating_mul(c));
            bound("mixing_cells", total, MAX_MIXING_CELLS, "cubes in all (27 tracers in half of them)")?;
        }
        let need = estimate_memory_bytes(s)?;
        if need > self.memory_bytes {
            return Err(Error::invalid(
                "scene size",
                format!("an estimated {:.3} GiB", need as f64 / (1u64 << 30) as f64),
                format!(
                    "at most {:.3} GiB (the memory limit; set {MEMORY_LIMIT_ENV} to a number of MiB to raise it)",
                    self.memory_bytes as f64 / (1u64 << 30) as f64
                ),
            ));
        }
        Ok(())
    }
}
