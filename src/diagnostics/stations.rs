//! The flux stations (docs/method.md 7).

use crate::grid::Grid;
use crate::scene::TubePart;
use crate::structure::TubeGeometry;

/// The flux stations: planes across the lumen (docs/method.md 7).
#[derive(Clone, Debug, PartialEq)]
pub struct Stations {
    /// axial positions, cm
    pub z: Vec<f64>,
    /// for each station: the two node planes and the weight of the second
    planes: Vec<(usize, usize, f64)>,
    /// (offset of the z line (i*Ny + j)*Nz, area a_ij of the cell inside the disc)
    cells: Vec<(usize, f64)>,
    /// sum of a_ij, cm^2
    pub disc_area: f64,
}

impl Stations {
    /// Stations at z_s + q L/(n-1), q = 0..n-1 (n = 5: ends, quarters, middle);
    /// cell areas by S x S sub-cell centres inside (or on) the circle of radius R
    /// about the fixed initial axis.
    pub fn new(t: &TubePart, grid: &Grid, g: &TubeGeometry) -> Stations {
        let n = t.n_stations;
        let z: Vec<f64> = (0..n)
            .map(|q| if n == 1 { g.z_start + 0.5 * g.length } else { g.z_start + q as f64 * g.length / (n - 1) as f64 })
            .collect();
        let planes = z
            .iter()
            .map(|&zp| {
                let p = zp / grid.h;
                let k0 = p.floor();
                let frac = p - k0;
                let k0 = Grid::wrap(k0 as i64, grid.nz);
                if frac < 1e-9 {
                    (k0, k0, 0.0)
                } else if frac > 1.0 - 1e-9 {
                    let k1 = (k0 + 1) % grid.nz;
                    (k1, k1, 0.0)
                } else {
                    (k0, (k0 + 1) % grid.nz, frac)
                }
            })
            .collect();
        let sub = t.area_subsamples;
        let r2 = g.radius * g.radius;
        let mut cells = Vec::new();
        let mut disc_area = 0.0;
        for i in 0..grid.nx {
            for j in 0..grid.ny {
                let mut count = 0usize;
                for p in 0..sub {
                    let x = (i as f64 - 0.5 + (p as f64 + 0.5) / sub as f64) * grid.h - g.axis[0];
                    for q in 0..sub {
                        let y = (j as f64 - 0.5 + (q as f64 + 0.5) / sub as f64) * grid.h - g.axis[1];
                        if x * x + y * y <= r2 {
                            count += 1;
                        }
                    }
                }
                if count > 0 {
                    let a = count as f64 / (sub * sub) as f64 * grid.h * grid.h;
                    cells.push((grid.index(i, j, 0), a));
                    disc_area += a;
                }
            }
        }
        Stations { z, planes, cells, disc_area }
    }

    /// Q = sum_ij u_z(i, j, k) a_ij at each station, linear between planes.
    pub fn flux(&self, uz: &[f64], out: &mut [f64]) {
        let plane = |k: usize| self.cells.iter().map(|&(at, a)| uz[at + k] * a).sum::<f64>();
        for (o, &(k0, k1, frac)) in out.iter_mut().zip(&self.planes) {
            *o = if frac == 0.0 { plane(k0) } else { (1.0 - frac) * plane(k0) + frac * plane(k1) };
        }
    }
}
