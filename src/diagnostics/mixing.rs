//! Tracers and the mixing entropy (docs/method.md 7).

use crate::scene::{MixingPart, Scene};

/// Tracers and the Shannon entropy of their distribution over the box's cells
/// (docs/method.md 7, paper eq. 3.2).
#[derive(Clone, Debug, PartialEq)]
pub struct Mixing {
    pub cells: [usize; 3],
    /// cube side in each direction, cm
    side: [f64; 3],
    counts: Vec<u32>,
    pub s0: f64,
    pub s_max: f64,
}

impl Mixing {
    /// 27 tracers on a 3x3x3 lattice in each cell whose centre has z >= Lz/2.
    pub fn new(scene: &Scene, part: &MixingPart) -> (Mixing, Vec<[f64; 3]>) {
        let cells = part.mixing_cells;
        let side = [scene.lx / cells[0] as f64, scene.ly / cells[1] as f64, scene.lz / cells[2] as f64];
        let mut tracers = Vec::new();
        for ci in 0..cells[0] {
            for cj in 0..cells[1] {
                for ck in 0..cells[2] {
                    if (ck as f64 + 0.5) * side[2] < 0.5 * scene.lz {
                        continue;
                    }
                    for a in 0..3 {
                        for b in 0..3 {
                            for c in 0..3 {
                                tracers.push([
                                    (ci as f64 + (a as f64 + 0.5) / 3.0) * side[0],
                                    (cj as f64 + (b as f64 + 0.5) / 3.0) * side[1],
                                    (ck as f64 + (c as f64 + 0.5) / 3.0) * side[2],
                                ]);
                            }
                        }
                    }
                }
            }
        }
        let m = cells[0] * cells[1] * cells[2];
        let mut mix = Mixing { cells, side, counts: vec![0; m], s0: 0.0, s_max: (m as f64).ln() };
        mix.s0 = mix.entropy(&tracers);
        (mix, tracers)
    }

    /// S = -(1/n) sum_i n_i log(n_i/n) over the cells (tracers are wrapped).
    pub fn entropy(&mut self, tracers: &[[f64; 3]]) -> f64 {
        self.counts.iter_mut().for_each(|c| *c = 0);
        let [cx, cy, cz] = self.cells;
        for t in tracers {
            let cell = |q: usize, n: usize| ((t[q] / self.side[q]).floor() as i64).clamp(0, n as i64 - 1) as usize;
            self.counts[(cell(0, cx) * cy + cell(1, cy)) * cz + cell(2, cz)] += 1;
        }
        let n = tracers.len() as f64;
        -self.counts.iter().filter(|&&c| c > 0).map(|&c| (c as f64) * (c as f64 / n).ln()).sum::<f64>() / n
    }

    /// kappa = (S - S0)/(Smax - S0).
    pub fn index(&self, s: f64) -> f64 {
        (s - self.s0) / (self.s_max - self.s0)
    }
}
