//! What is measured (METHOD.md section 7).
use serde::{Deserialize, Serialize};

/// The diagnostics after the last step, all from u^{n+1} (section 6, step 6).
/// Quantities a scene did not ask for are `None` / empty.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct Diagnostics {
    /// s
    pub t: f64,
    pub step: u64,
    /// integrated forcing phase (cycles)
    pub phase: f64,
    /// dt of the last substep, s
    pub dt: f64,
    /// axial positions of the flux stations, cm
    pub station_z: Vec<f64>,
    /// lumen flux at each station, cm^3/s (positive = +z)
    pub flux: Vec<f64>,
    /// time integral of the flux at each station, cm^3
    pub flux_integral: Vec<f64>,
    /// the paper's net flow (1/t) int_0^t Q dt at each station, cm^3/s
    pub mean_flux: Vec<f64>,
    /// mean flux over the last complete forcing cycle, cm^3/s (0 before the first)
    pub cycle_mean_flux: Vec<f64>,
    /// lumen flux less the box-mean drift, Q - mean(u_z) * disc area, cm^3/s
    pub pumping_flux: Vec<f64>,
    /// complete forcing cycles so far
    pub cycles: u64,
    /// box mean of u_z, cm/s
    pub mean_uz: f64,
    /// total z force of the wall on the fluid in the last step (the tethers':
    /// the elastic terms sum to zero), dyne
    pub wall_force_z: f64,
    /// z momentum per time the advection term added in the last step (upwind
    /// does not conserve momentum; METHOD.md section 3), dyne
    pub advection_force_z: f64,
    /// time integral of wall_force_z (right-endpoint rule), dyne s
    pub wall_impulse_z: f64,
    /// time integral of advection_force_z, dyne s
    pub advection_impulse_z: f64,
    /// lumen disc area used by the flux, cm^2
    pub disc_area: f64,
    /// R - distance to the axis, mean over the ring nearest z_c, cm (positive = compressed)
    pub wall_displacement: f64,
    /// target's inward displacement A at z_c, cm
    pub target_displacement: f64,
    /// enclosed volume (tube) or area (circle), cm^3 or cm^2
    pub volume: f64,
    /// its initial value
    pub volume0: f64,
    /// volume / volume0 - 1
    pub volume_change: f64,
    /// pumping power of the last step, erg/s
    pub pump_power: f64,
    /// total work of the pumping tethers, erg
    pub work: f64,
    /// work over the last complete cycle, erg
    pub cycle_work: f64,
    /// dt * max_x (|u_x| + |u_y| + |u_z|) / h
    pub cfl: f64,
    /// max over nodes and components of |u_c|, cm/s
    pub max_abs_u: f64,
    /// sqrt(mean over nodes and the three components of u_c^2), cm/s
    pub u_rms: f64,
    /// mixing index kappa = (S - S0)/(Smax - S0) (paper eq. 3.2), when tracers are on
    pub mixing: Option<f64>,
    /// Shannon entropy S of the tracers, when tracers are on
    pub entropy: Option<f64>,
    /// the sealed loop (METHOD.md 9), when the scene has a baffle
    pub looped: Option<LoopDiagnostics>,
}

/// The sealed loop's measurements (METHOD.md section 9), from u^{n+1}.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct LoopDiagnostics {
    /// pressure head of the last step, dyne/cm^2
    pub dp: f64,
    /// Q_loop = Lx Ly mean(u_z), cm^3/s
    pub flow: f64,
    /// time integral of Q_loop, cm^3
    pub flow_integral: f64,
    /// (1/t) int Q_loop dt, cm^3/s
    pub mean_flow: f64,
    /// mean Q_loop over the last complete cycle, cm^3/s (0 before the first)
    pub cycle_flow: f64,
    /// largest and smallest Q_loop over the last complete cycle, cm^3/s
    pub cycle_max_flow: f64,
    pub cycle_min_flow: f64,
    /// (max - min)/mean over the last complete cycle (0 when the mean is 0)
    pub cycle_pulsatility: f64,
    /// fraction of the last complete cycle's time with Q_loop < 0
    pub cycle_reverse_fraction: f64,
    /// hydraulic power dp Q_loop, erg/s
    pub hydraulic_power: f64,
    /// its time integral, erg
    pub hydraulic_work: f64,
    /// its integral over the last complete cycle, erg
    pub cycle_hydraulic_work: f64,
    /// the baffle's mean, most negative and most positive z - z_b, cm
    pub baffle_dz_mean: f64,
    pub baffle_dz_min: f64,
    pub baffle_dz_max: f64,
    /// total z force of the baffle's points on the fluid, dyne
    pub baffle_force_z: f64,
    /// max over z node planes of |sum_ij u_z h^2 - Q_loop| (the kz = Nz/2
    /// mode the projection leaves alone), cm^3/s
    pub plane_flux_deviation: f64,
}

/// The running extremes of the current cycle (completed into the last cycle's
/// waveform at each cycle boundary).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct LoopCycle {
    pub last_flow_integral: f64,
    pub last_hydraulic_work: f64,
    pub max_flow: f64,
    pub min_flow: f64,
    /// time with Q_loop < 0 so far in this cycle, s
    pub reverse_time: f64,
    /// whether a step of this cycle has been seen (max and min hold its flow)
    pub started: bool,
}

impl LoopCycle {
    /// A fresh cycle: no extremes yet (finite placeholders, so that a state
    /// reads back from JSON, which has no infinities).
    pub fn fresh(flow_integral: f64, hydraulic_work: f64) -> LoopCycle {
        LoopCycle {
            last_flow_integral: flow_integral,
            last_hydraulic_work: hydraulic_work,
            max_flow: 0.0,
            min_flow: 0.0,
            reverse_time: 0.0,
            started: false,
        }
    }

    /// Takes one step's loop flow into the cycle's extremes and reverse time.
    pub fn record(&mut self, flow: f64, dt: f64) {
        if self.started {
            self.max_flow = self.max_flow.max(flow);
            self.min_flow = self.min_flow.min(flow);
        } else {
            (self.max_flow, self.min_flow, self.started) = (flow, flow, true);
        }
        if flow < 0.0 {
            self.reverse_time += dt;
        }
    }
}

/// Q_loop's spread over the z node planes: the largest |sum_ij u_z h^2 - Q_loop|.
pub fn plane_flux_deviation(uz: &[f64], nxy: usize, nz: usize, h: f64, q_loop: f64, sums: &mut [f64]) -> f64 {
    sums.iter_mut().for_each(|s| *s = 0.0);
    for l in 0..nxy {
        for (s, v) in sums.iter_mut().zip(&uz[l * nz..(l + 1) * nz]) {
            *s += v;
        }
    }
    sums.iter().map(|s| (s * h * h - q_loop).abs()).fold(0.0, f64::max)
}

/// Flux integrals, work and time at the last two cycle boundaries
/// (steps at which floor(phase + 1e-9) increased); t = 0 counts as one.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct CycleMarks {
    pub last_t: f64,
    pub last_flux_integral: Vec<f64>,
    pub last_work: f64,
    pub cycle_index: i64,
    /// the sealed loop's current cycle, when there is a baffle
    #[serde(default)]
    pub looped: Option<LoopCycle>,
}

use crate::grid::Grid;
use crate::scene::{MixingPart, Scene, TubePart};
use crate::structure::TubeGeometry;

/// The flux stations: planes across the lumen (METHOD.md section 7).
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

/// Mean over the ring nearest z_c of R - distance to the fixed axis, cm.
pub fn wall_displacement(points: &[[f64; 3]], g: &TubeGeometry, ring: usize) -> f64 {
    let mut sum = 0.0;
    for k2 in 0..g.m1 {
        let x = &points[g.index(ring, k2)];
        let (dx, dy) = (x[0] - g.axis[0], x[1] - g.axis[1]);
        sum += g.radius - (dx * dx + dy * dy).sqrt();
    }
    sum / g.m1 as f64
}

#[inline]
fn triple(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> f64 {
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// Volume enclosed by the tube wall (quads split along (k1,k2)-(k1+1,k2+1)) and
/// fan caps from each end ring's mean point, by the divergence theorem, cm^3.
pub fn enclosed_volume(points: &[[f64; 3]], g: &TubeGeometry) -> f64 {
    let (m1, m2) = (g.m1, g.m2);
    let p = |k1: usize, k2: usize| &points[g.index(k1, k2 % m1)];
    let mut six_v = 0.0;
    // outward normals: (theta direction) x (axial direction) points away from the axis
    for k1 in 0..m2 - 1 {
        for k2 in 0..m1 {
            let (p00, p10, p11, p01) = (p(k1, k2), p(k1 + 1, k2), p(k1 + 1, k2 + 1), p(k1, k2 + 1));
            six_v += triple(p00, p01, p11) + triple(p00, p11, p10);
        }
    }
    let centre = |k1: usize| {
        let mut c = [0.0; 3];
        for k2 in 0..m1 {
            for q in 0..3 {
                c[q] += p(k1, k2)[q];
            }
        }
        c.map(|v| v / m1 as f64)
    };
    let (c0, c1) = (centre(0), centre(m2 - 1));
    for k2 in 0..m1 {
        six_v += triple(&c0, p(0, k2 + 1), p(0, k2));
        six_v += triple(&c1, p(m2 - 1, k2), p(m2 - 1, k2 + 1));
    }
    six_v / 6.0
}

/// Tracers and the Shannon entropy of their distribution over the box's cells
/// (METHOD.md section 7, paper eq. 3.2).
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
