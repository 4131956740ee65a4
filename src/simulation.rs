//! The time step in METHOD.md section 6's order, the stability guard, and the
//! whole state.

use crate::delta::{compute_stencils_parallel, interpolate_velocity_parallel, Spreader, Stencil};
use crate::diagnostics::{enclosed_volume, wall_displacement, CycleMarks, Mixing, Stations};
use crate::fluid::solver::{FieldStats, FluidSolver};
use crate::fluid::ForceDensity;
use crate::grid::Grid;
use crate::phases::{Laps, PhaseTimes};
use crate::pumping::Pumping;
use crate::scene::{StructureKind, Scene};
use crate::structure::{circle, tube, Structure, TubeGeometry};
use crate::{Diagnostics, Error, State};

/// With `threads = 0`, 3-D grids with fewer nodes than this run on one thread.
pub const AUTO_THREADS_MIN_NODES: usize = 1 << 17;

/// Format version of [`State`].
pub const STATE_VERSION: u32 = 1;

pub struct Simulation {
    scene: Scene,
    grid: Grid,
    solver: FluidSolver,
    /// velocity on the nodes, cm/s
    u: [Vec<f64>; 3],
    /// spread force, dyne/cm^3 (scratch)
    f: ForceDensity,
    structure: Structure,
    tube: Option<TubeGeometry>,
    pumping: Option<Pumping>,
    stations: Option<Stations>,
    /// ring nearest the pump centre, for the wall displacement
    centre_ring: usize,
    mixing: Option<Mixing>,
    tracers: Vec<[f64; 3]>,
    // scratch of the step
    force: Vec<[f64; 3]>,
    stencils: Vec<Stencil>,
    velocity_at_points: Vec<[f64; 3]>,
    tracer_stencils: Vec<Stencil>,
    velocity_at_tracers: Vec<[f64; 3]>,
    // forcing and clocks
    frequency: f64,
    amplitude: f64,
    duty: f64,
    phase: f64,
    diag: Diagnostics,
    marks: CycleMarks,
    pool: Option<rayon::ThreadPool>,
    threads: usize,
    spreader: Spreader,
    /// where the bench's transforms land (made on first use)
    transform_sink: Option<[Vec<f64>; 3]>,
    /// wall time per phase of the step, summed (the bench's breakdown)
    phase_times: PhaseTimes,
}

impl Simulation {
    /// Builds every plan and buffer the run needs; a step allocates nothing.
    pub fn new(scene: Scene) -> Result<Simulation, Error> {
        scene.validate()?;
        let grid = Grid::new(scene.nx, scene.ny, scene.nz, scene.spacing());
        let (structure, tube) = match scene.structure {
            StructureKind::Tube => {
                let (s, g) = tube::build(&scene);
                (s, Some(g))
            }
            StructureKind::Circle => (circle::build(&scene), None),
        };
        let pumping = tube.as_ref().filter(|_| structure.tethers.is_some()).map(|g| Pumping::for_tube(&scene, g));
        let stations = tube.as_ref().filter(|_| scene.n_stations > 0).map(|g| Stations::new(&scene, &grid, g));
        let centre_ring = tube
            .as_ref()
            .map(|g| {
                let z_c = g.z_start + scene.pump_center_frac * g.length;
                (((z_c - g.z_start) / g.ds).round().max(0.0) as usize).min(g.m2 - 1)
            })
            .unwrap_or(0);
        let (mixing, tracers) = if scene.mixing {
            let (m, t) = Mixing::new(&scene);
            (Some(m), t)
        } else {
            (None, Vec::new())
        };
        let n = grid.len();
        let np = structure.len();
        let nstations = stations.as_ref().map_or(0, |s| s.z.len());
        let volume0 = match &tube {
            Some(g) => enclosed_volume(&structure.points, g),
            None => circle::area(&structure.points),
        };
        let diag = Diagnostics {
            station_z: stations.as_ref().map_or(Vec::new(), |s| s.z.clone()),
            flux: vec![0.0; nstations],
            flux_integral: vec![0.0; nstations],
            mean_flux: vec![0.0; nstations],
            cycle_mean_flux: vec![0.0; nstations],
            pumping_flux: vec![0.0; nstations],
            disc_area: stations.as_ref().map_or(0.0, |s| s.disc_area),
            volume: volume0,
            volume0,
            dt: scene.dt,
            mixing: mixing.as_ref().map(|_| 0.0),
            entropy: mixing.as_ref().map(|m| m.s0),
            ..Diagnostics::default()
        };
        let marks = CycleMarks { last_t: 0.0, last_flux_integral: vec![0.0; nstations], last_work: 0.0, cycle_index: 0 };
        let threads = match scene.threads {
            // automatic: a small 3-D grid gains nothing from a second thread
            // (fast, 32k nodes: 2.23 ms/step on one, 2.39 on two), so it leaves
            // the other core free; the 2-D circle's long x/y transforms do gain
            // (3.05 -> 1.68 ms), so a 2-D grid takes all cores
            0 if grid.len() < AUTO_THREADS_MIN_NODES && grid.nz > 1 => 1,
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        };
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| Error::invalid("threads", threads, format!("a thread count the system can start ({e})")))?,
            )
        } else {
            None
        };
        let ntracers = tracers.len();
        let solver = FluidSolver::new(grid, scene.scheme, scene.rho, scene.mu, scene.advection, threads);
        let spreader = Spreader::new(&grid, np, threads);
        Ok(Simulation {
            threads,
            spreader,
            transform_sink: None,
            phase_times: PhaseTimes::default(),
            frequency: scene.frequency,
            amplitude: scene.amplitude,
            duty: scene.duty,
            phase: 0.0,
            grid,
            solver,
            u: std::array::from_fn(|_| vec![0.0; n]),
            f: ForceDensity::new(&grid),
            force: vec![[0.0; 3]; np],
            stencils: Vec::with_capacity(np),
            velocity_at_points: vec![[0.0; 3]; np],
            tracer_stencils: Vec::with_capacity(ntracers),
            velocity_at_tracers: vec![[0.0; 3]; ntracers],
            structure,
            tube,
            pumping,
            stations,
            centre_ring,
            mixing,
            tracers,
            diag,
            marks,
            pool,
            scene,
        })
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// One substep of the scene's dt.
    pub fn step(&mut self) -> Result<(), Error> {
        let dt = self.scene.dt;
        self.step_dt(dt)
    }

    /// One substep of the given dt. On an `Unstable` error the state is that of
    /// the failed step: restore a saved state to go on.
    pub fn step_dt(&mut self, dt: f64) -> Result<(), Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("dt", dt, "a finite number > 0"));
        }
        match self.pool.take() {
            Some(pool) => {
                let r = pool.install(|| self.advance_one(dt));
                self.pool = Some(pool);
                r
            }
            None => self.advance_one(dt),
        }
    }

    /// Advances to `t_end` with equal substeps no longer than the scene's dt.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), Error> {
        let span = t_end - self.diag.t;
        if !(span.is_finite()) || span < 0.0 {
            return Err(Error::invalid("t_end", t_end, format!(">= the current time {}", self.diag.t)));
        }
        let (n, dt) = substeps(span, self.scene.dt);
        for _ in 0..n {
            self.step_dt(dt)?;
        }
        Ok(())
    }

    fn advance_one(&mut self, dt: f64) -> Result<(), Error> {
        let mut laps = Laps::start();
        // (1) targets Z^n from the phase at t_n
        if let (Some(p), Some(t)) = (&self.pumping, &mut self.structure.tethers) {
            p.update_targets(self.phase, self.amplitude, self.duty, t);
        }
        // (2) forces F^n from X^n, and the delta stencils at X^n: both only read
        // the points, so with threads the two run side by side
        let (structure, force, stencils, grid) = (&self.structure, &mut self.force, &mut self.stencils, &self.grid);
        if self.threads > 1 {
            rayon::join(
                || structure.compute_forces(&structure.points, force),
                || compute_stencils_parallel(grid, &structure.points, stencils, 1),
            );
        } else {
            structure.compute_forces(&structure.points, force);
            compute_stencils_parallel(grid, &structure.points, stencils, 1);
        }
        laps.lap(&mut self.phase_times, 0);
        // (3) spread f^n at X^n (f is zero here: the fluid step consumes it)
        self.spreader.spread(&self.grid, &self.stencils, &self.force, &self.structure.weight, &mut self.f);
        laps.lap(&mut self.phase_times, 1);
        // (4) fluid step to u^{n+1}
        let stats = self.solver.step_timed(&mut self.u, &mut self.f, dt, &mut self.phase_times);
        laps = Laps::start();
        // (5) X^{n+1} = X^n + dt U(u^{n+1}, X^n); the pumping power uses the same U
        interpolate_velocity_parallel(&self.grid, &self.stencils, &self.u, &mut self.velocity_at_points, self.threads);
        let power = self.pump_power();
        for (x, v) in self.structure.points.iter_mut().zip(&self.velocity_at_points) {
            for q in 0..3 {
                x[q] += dt * v[q];
            }
        }
        if !self.tracers.is_empty() {
            compute_stencils_parallel(&self.grid, &self.tracers, &mut self.tracer_stencils, self.threads);
            interpolate_velocity_parallel(&self.grid, &self.tracer_stencils, &self.u, &mut self.velocity_at_tracers, self.threads);
            let box_len = [self.grid.lx, self.grid.ly, self.grid.lz];
            for (x, v) in self.tracers.iter_mut().zip(&self.velocity_at_tracers) {
                for q in 0..3 {
                    x[q] = (x[q] + dt * v[q]).rem_euclid(box_len[q]);
                }
            }
        }
        laps.lap(&mut self.phase_times, 5);
        // (6) phase and time, then the diagnostics from u^{n+1}
        self.phase += self.frequency * dt;
        self.diag.t += dt;
        self.diag.step += 1;
        self.diag.dt = dt;
        self.diag.pump_power = power;
        self.diag.work += dt * power;
        let measured = self.measure(dt, stats);
        laps.lap(&mut self.phase_times, 6);
        self.phase_times.steps += 1;
        measured
    }

    /// Wall time per phase of the steps taken so far (summed; see [`PHASES`](crate::phases::PHASES)).
    pub fn phase_times(&self) -> PhaseTimes {
        self.phase_times
    }

    /// Starts the phase clock's sums again (the bench, after its warm-up).
    pub fn reset_phase_times(&mut self) {
        self.phase_times = PhaseTimes::default();
    }

    /// P^n = sum over pumping points of kappa_t (Z^n - X^n).U w, erg/s.
    fn pump_power(&self) -> f64 {
        let (Some(p), Some(t)) = (&self.pumping, &self.structure.tethers) else { return 0.0 };
        let x = &self.structure.points;
        let mut power = 0.0;
        for pp in &p.points {
            let k = t.points[pp.tether as usize] as usize;
            let z = &t.target[pp.tether as usize];
            let v = &self.velocity_at_points[k];
            let dot = (z[0] - x[k][0]) * v[0] + (z[1] - x[k][1]) * v[1] + (z[2] - x[k][2]) * v[2];
            power += t.stiffness * dot * self.structure.weight[k];
        }
        power
    }

    /// Section 7's diagnostics and the stability guard (finite fields, CFL).
    fn measure(&mut self, dt: f64, stats: FieldStats) -> Result<(), Error> {
        let h = self.grid.h;
        let n = self.grid.len();
        let FieldStats { finite, max_sum, max_component: max_c, sum_sq: sq, sum_uz, advection_force_z } = stats;
        let uz = &self.u[2];
        let d = &mut self.diag;
        let unstable = |what: &str, value: f64, limit: f64| Error::Unstable {
            what: what.to_string(),
            value,
            limit,
            t: d.t,
            step: d.step,
            dt,
        };
        if !finite {
            return Err(unstable("the velocity field (a non-finite value)", f64::NAN, f64::MAX));
        }
        if let Some(bad) = self.structure.points.iter().flatten().find(|v| !v.is_finite()) {
            return Err(unstable("a wall point position (a non-finite value)", *bad, f64::MAX));
        }
        let cfl = dt * max_sum / h;
        d.cfl = cfl;
        d.max_abs_u = max_c;
        // over nodes and components, as the reference defines it
        d.u_rms = (sq / (3 * n) as f64).sqrt();
        d.mean_uz = sum_uz / n as f64;
        d.advection_force_z = advection_force_z;
        d.wall_force_z = self.force.iter().zip(&self.structure.weight).map(|(f, w)| f[2] * w).sum();
        d.wall_impulse_z += dt * d.wall_force_z;
        d.advection_impulse_z += dt * d.advection_force_z;
        if cfl >= self.scene.cfl_limit {
            return Err(unstable("the CFL number dt*max(|u|+|v|+|w|)/h", cfl, self.scene.cfl_limit));
        }
        d.phase = self.phase;
        if let Some(st) = &self.stations {
            st.flux(uz, &mut d.flux);
            for q in 0..d.flux.len() {
                d.flux_integral[q] += dt * d.flux[q];
                d.mean_flux[q] = d.flux_integral[q] / d.t;
                d.pumping_flux[q] = d.flux[q] - d.mean_uz * st.disc_area;
            }
        }
        // the last complete forcing cycle: between the last two steps at which
        // floor(phase + 1e-9) increased (t = 0 counts as the first)
        let cycle = (self.phase + 1e-9).floor() as i64;
        if cycle > self.marks.cycle_index {
            let span = d.t - self.marks.last_t;
            for q in 0..d.flux.len() {
                d.cycle_mean_flux[q] = (d.flux_integral[q] - self.marks.last_flux_integral[q]) / span;
            }
            d.cycle_work = d.work - self.marks.last_work;
            d.cycles += 1;
            self.marks.cycle_index = cycle;
            self.marks.last_t = d.t;
            self.marks.last_flux_integral.copy_from_slice(&d.flux_integral);
            self.marks.last_work = d.work;
        }
        match &self.tube {
            Some(g) => {
                d.wall_displacement = wall_displacement(&self.structure.points, g, self.centre_ring);
                d.volume = enclosed_volume(&self.structure.points, g);
            }
            None => d.volume = circle::area(&self.structure.points),
        }
        d.volume_change = d.volume / d.volume0 - 1.0;
        if let Some(p) = &self.pumping {
            d.target_displacement = p.displacement_at_centre(self.phase, self.amplitude, self.duty);
        }
        if let Some(m) = &mut self.mixing {
            let s = m.entropy(&self.tracers);
            d.entropy = Some(s);
            d.mixing = Some(m.index(s));
        }
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.diag.t
    }

    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diag
    }

    /// The current forcing (frequency Hz, amplitude cm, duty).
    pub fn forcing(&self) -> (f64, f64, f64) {
        (self.frequency, self.amplitude, self.duty)
    }

    /// Changes frequency (Hz), amplitude (cm) and duty between steps; the phase
    /// is integrated, so the target does not jump. Refused values change nothing.
    pub fn set_forcing(&mut self, frequency: f64, amplitude: f64, duty: f64) -> Result<(), Error> {
        self.scene.check_forcing(frequency, amplitude, duty)?;
        self.frequency = frequency;
        self.amplitude = amplitude;
        self.duty = duty;
        Ok(())
    }

    /// The whole state: fields, points, tracers, time, phase, accumulators.
    pub fn save_state(&self) -> State {
        State {
            version: STATE_VERSION,
            nx: self.grid.nx,
            ny: self.grid.ny,
            nz: self.grid.nz,
            t: self.diag.t,
            step: self.diag.step,
            phase: self.phase,
            frequency: self.frequency,
            amplitude: self.amplitude,
            duty: self.duty,
            u: self.u.clone(),
            points: self.structure.points.clone(),
            tracers: self.tracers.clone(),
            diagnostics: self.diag.clone(),
            cycle_marks: self.marks.clone(),
        }
    }

    /// As [`Simulation::save_state`], into an existing state whose buffers are
    /// reused (no allocation once it has the right sizes): for a rollback point
    /// taken before every communication step.
    pub fn save_state_into(&self, s: &mut State) {
        s.version = STATE_VERSION;
        (s.nx, s.ny, s.nz) = (self.grid.nx, self.grid.ny, self.grid.nz);
        s.t = self.diag.t;
        s.step = self.diag.step;
        s.phase = self.phase;
        (s.frequency, s.amplitude, s.duty) = (self.frequency, self.amplitude, self.duty);
        for c in 0..3 {
            s.u[c].clone_from(&self.u[c]);
        }
        s.points.clone_from(&self.structure.points);
        s.tracers.clone_from(&self.tracers);
        s.diagnostics.clone_from(&self.diag);
        s.cycle_marks.clone_from(&self.marks);
    }

    /// Restores a state saved from a simulation of the same scene; continuing
    /// from it is bit-identical to not having stopped.
    pub fn restore_state(&mut self, s: &State) -> Result<(), Error> {
        if s.version != STATE_VERSION {
            return Err(Error::StateMismatch(format!("state version {} (this build reads {STATE_VERSION})", s.version)));
        }
        if (s.nx, s.ny, s.nz) != (self.grid.nx, self.grid.ny, self.grid.nz) {
            return Err(Error::StateMismatch(format!(
                "grid {}x{}x{}, this simulation has {}x{}x{}",
                s.nx, s.ny, s.nz, self.grid.nx, self.grid.ny, self.grid.nz
            )));
        }
        let n = self.grid.len();
        if s.u.iter().any(|c| c.len() != n) {
            return Err(Error::StateMismatch("velocity arrays of the wrong length".into()));
        }
        if s.points.len() != self.structure.len() {
            return Err(Error::StateMismatch(format!("{} points, this structure has {}", s.points.len(), self.structure.len())));
        }
        if s.tracers.len() != self.tracers.len() {
            return Err(Error::StateMismatch(format!("{} tracers, this run has {}", s.tracers.len(), self.tracers.len())));
        }
        if s.diagnostics.flux.len() != self.diag.flux.len() || s.cycle_marks.last_flux_integral.len() != self.diag.flux.len() {
            return Err(Error::StateMismatch("a different number of flux stations".into()));
        }
        for c in 0..3 {
            self.u[c].copy_from_slice(&s.u[c]);
        }
        self.structure.points.copy_from_slice(&s.points);
        self.tracers.copy_from_slice(&s.tracers);
        self.phase = s.phase;
        self.frequency = s.frequency;
        self.amplitude = s.amplitude;
        self.duty = s.duty;
        self.diag.clone_from(&s.diagnostics);
        self.marks.clone_from(&s.cycle_marks);
        Ok(())
    }

    /// Velocity components on the nodes, index (i*Ny + j)*Nz + k, cm/s.
    pub fn velocity(&self) -> [&[f64]; 3] {
        [&self.u[0], &self.u[1], &self.u[2]]
    }

    /// Lagrangian points (unwrapped), cm.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.structure.points
    }

    /// Tracer positions (wrapped into the box), cm; empty without mixing.
    pub fn tracers(&self) -> &[[f64; 3]] {
        &self.tracers
    }

    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    pub fn tube(&self) -> Option<&TubeGeometry> {
        self.tube.as_ref()
    }

    /// Exactly the 3 forward and 3 inverse transforms of one step, for the
    /// bench's FFT floor; changes no state.
    pub fn run_transforms_only(&mut self) {
        let n = self.grid.len();
        let sink = self.transform_sink.get_or_insert_with(|| std::array::from_fn(|_| vec![0.0; n]));
        let (solver, u) = (&mut self.solver, &self.u);
        match &self.pool {
            Some(pool) => pool.install(|| solver.run_transforms_only(u, sink)),
            None => solver.run_transforms_only(u, sink),
        }
    }

    /// The discrete divergence of the current velocity relative to its size.
    pub fn relative_divergence(&mut self) -> f64 {
        self.solver.relative_divergence(&self.u)
    }
}

/// Equal substeps no longer than `max_dt` covering `span`: (count, dt).
pub fn substeps(span: f64, max_dt: f64) -> (u64, f64) {
    if span <= 0.0 {
        return (0, max_dt);
    }
    // 1e-9: a span that is a multiple of max_dt up to rounding takes that many steps
    let n = ((span / max_dt) - 1e-9).ceil().max(1.0) as u64;
    (n, span / n as f64)
}
