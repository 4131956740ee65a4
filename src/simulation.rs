//! The time step in docs/method.md 6's order and the whole state. The
//! stability guard is the measurements' (`diagnostics/measure.rs`); each part
//! of the simulation is built by its own module from the scene.

use crate::delta::{
    compute_stencils_parallel, interpolate_velocity_parallel, predict_half_step_parallel, PredictorOut, Spreader, Stencil,
    SumOrder,
};
use crate::diagnostics::{energy_rates, pump_power, EnergyDiagnostics, EnergyInputs, EnergyTotals, Measures, StepView};
use crate::fluid::solver::FluidSolver;
use crate::fluid::ForceDensity;
use crate::grid::Grid;
use crate::pumping::Pumping;
use crate::scene::{Scene, TimeScheme};
use crate::stages::{Laps, Stage, StageTimes};
use crate::structure::{self, Assembly, BaffleGeometry, ForceShare, Structure, TubeGeometry};
use crate::{Diagnostics, Error, Forcing, State};
use rayon::prelude::*;

/// With `threads = 0`, 3-D grids with fewer nodes than this run on one thread.
pub const AUTO_THREADS_MIN_NODES: usize = 1 << 17;

/// Format version of [`State`] (2: the scene's parts, the pressure head, the
/// loop; 3: the cycle marks' metrics period and the loop cycle's forward and
/// reverse volumes, and the backflow ratio; [`State::from_json`] reads 2 as 3).
pub const STATE_VERSION: u32 = 4;

pub struct Simulation {
    /// The scene the simulation was built from, as it was: the forcing and the
    /// head in use are `forcing` and `pressure_head` (they start as the scene's
    /// and change with `set_forcing`, `set_pressure_head` and `restore_state`).
    scene: Scene,
    grid: Grid,
    solver: FluidSolver,
    /// velocity on the nodes, cm/s
    u: [Vec<f64>; 3],
    /// spread force, dyne/cm^3 (scratch)
    f: ForceDensity,
    structure: Structure,
    tube: Option<TubeGeometry>,
    baffle: Option<BaffleGeometry>,
    pumping: Option<Pumping>,
    /// the instruments of docs/method.md 7 and 9 and what they keep between steps
    measures: Measures,
    tracers: Vec<[f64; 3]>,
    // scratch of the step
    force: Vec<[f64; 3]>,
    stencils: Vec<Stencil>,
    velocity_at_points: Vec<[f64; 3]>,
    /// midpoint: X^{n+1/2}, and U(u^n, X^{n+1/2})
    half_points: Vec<[f64; 3]>,
    velocity_start: Vec<[f64; 3]>,
    /// with the energy budget and no caller's buffer: where u^n is kept
    spare_u: Option<[Vec<f64>; 3]>,
    tracer_stencils: Vec<Stencil>,
    velocity_at_tracers: Vec<[f64; 3]>,
    // forcing and clocks
    forcing: Forcing,
    /// the load's pressure head, dyne/cm^2 (0 without a baffle)
    pressure_head: f64,
    phase: f64,
    diag: Diagnostics,
    pool: Option<rayon::ThreadPool>,
    threads: usize,
    spreader: Spreader,
    /// the points cut into one share per thread, for the forces
    force_shares: Vec<ForceShare>,
    /// where the bench's transforms land (made on first use)
    transform_sink: Option<[Vec<f64>; 3]>,
    /// wall time per stage of the step, summed (the bench's breakdown)
    stage_times: StageTimes,
}

impl Simulation {
    /// Builds every plan and buffer the run needs; a step allocates nothing.
    pub fn new(scene: Scene) -> Result<Simulation, Error> {
        scene.validate()?;
        let grid = Grid::new(scene.nx, scene.ny, scene.nz, scene.spacing());
        let Assembly { structure, tube, baffle } = structure::assemble(&scene);
        let pumping = Pumping::for_scene(&scene, &structure, tube.as_ref());
        let threads = worker_threads(scene.threads, &grid);
        let (measures, diag, tracers) = Measures::new(&scene, &grid, &structure, tube.as_ref(), baffle.as_ref());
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
        let (n, np, ntracers) = (grid.len(), structure.len(), tracers.len());
        let mut solver =
            FluidSolver::with_time_scheme(grid, scene.scheme, scene.rho, scene.mu, scene.advection, scene.time_scheme, threads);
        if scene.energy_budget {
            solver.keep_used_advection();
        }
        let midpoint = scene.time_scheme == TimeScheme::Midpoint;
        if baffle.is_some() {
            // the loop's plane fluxes (docs/method.md 9), from the spectrum
            solver.keep_plane_sums();
        }
        let spreader = Spreader::new(&grid, np, threads);
        let force_shares = structure.force_shares(threads);
        Ok(Simulation {
            threads,
            spreader,
            force_shares,
            transform_sink: None,
            stage_times: StageTimes::default(),
            forcing: scene.forcing(),
            pressure_head: scene.pressure_head(),
            phase: 0.0,
            grid,
            solver,
            u: std::array::from_fn(|_| vec![0.0; n]),
            f: ForceDensity::new(&grid),
            force: vec![[0.0; 3]; np],
            stencils: Vec::with_capacity(np),
            velocity_at_points: vec![[0.0; 3]; np],
            half_points: vec![[0.0; 3]; if midpoint { np } else { 0 }],
            velocity_start: vec![[0.0; 3]; if midpoint { np } else { 0 }],
            spare_u: scene.energy_budget.then(|| std::array::from_fn(|_| vec![0.0; n])),
            tracer_stencils: Vec::with_capacity(ntracers),
            velocity_at_tracers: vec![[0.0; 3]; ntracers],
            structure,
            tube,
            baffle,
            pumping,
            measures,
            tracers,
            diag,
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
        self.advance_on_pool(dt, None)
    }

    /// As [`Simulation::step_dt`], and `start` (three vectors, any content; sized
    /// to the grid here if they are not) ends with the velocity the step started
    /// from, u^n, whatever the step's outcome: the fluid step writes u^{n+1} into
    /// `start`'s buffers and the two sets swap, so keeping u^n costs no copy. With
    /// [`Simulation::save_state_but_velocity_into`] before it, `start` completes a
    /// rollback point: the FMU's retry of an unstable step, taken at every step.
    pub fn step_dt_keeping_velocity(&mut self, dt: f64, start: &mut [Vec<f64>; 3]) -> Result<(), Error> {
        for (kept, u) in start.iter_mut().zip(&self.u) {
            if kept.len() != u.len() {
                *kept = vec![0.0; u.len()];
            }
        }
        if !(dt.is_finite() && dt > 0.0) {
            for (kept, u) in start.iter_mut().zip(&self.u) {
                kept.copy_from_slice(u);
            }
            return Err(Error::invalid("dt", dt, "a finite number > 0"));
        }
        self.advance_on_pool(dt, Some(start))
    }

    /// One substep on the simulation's pool, if it has one; see `advance_one`.
    fn advance_on_pool(&mut self, dt: f64, keep: Option<&mut [Vec<f64>; 3]>) -> Result<(), Error> {
        match self.pool.take() {
            Some(pool) => {
                let r = pool.install(|| self.advance_one(dt, keep));
                self.pool = Some(pool);
                r
            }
            None => self.advance_one(dt, keep),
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

    /// One substep; with `keep`, u^{n+1} is written into its buffers and they
    /// swap with the velocity's, so `keep` ends with u^n (the fluid step is the
    /// only writer of u, and it runs whatever the step's outcome).
    fn advance_one(&mut self, dt: f64, keep: Option<&mut [Vec<f64>; 3]>) -> Result<(), Error> {
        let mut laps = Laps::start();
        let midpoint = self.scene.time_scheme == TimeScheme::Midpoint;
        if midpoint {
            // X^{n+1/2} = X^n + (dt/2) U(u^n, X^n), its stencils and U(u^n,
            // X^{n+1/2}), half of the velocity that moves the points, in one
            // pass over the points; the forces there at t^{n+1/2} below
            self.stencils.resize(self.structure.len(), Stencil::default());
            let out = PredictorOut { stencils: &mut self.stencils, half: &mut self.half_points, start: &mut self.velocity_start };
            predict_half_step_parallel(&self.grid, &self.structure.points, dt, &self.u, out, self.threads);
            laps.lap(&mut self.stage_times, Stage::Move);
        }
        let phase = if midpoint { self.phase + 0.5 * self.forcing.frequency * dt } else { self.phase };
        // (1) targets Z^n from the phase at t_n (midpoint: t^{n+1/2})
        if let Some(p) = &self.pumping {
            p.update_targets(phase, self.forcing.amplitude, self.forcing.duty, &mut self.structure);
        }
        // (2) forces F^n from X^n, and the delta stencils at X^n (midpoint: the
        // forces at X^{n+1/2}, whose stencils the predictor made): both only
        // read the points, so with threads the two run side by side
        let points = if midpoint { &self.half_points } else { &self.structure.points };
        let (structure, force, stencils, grid) = (&self.structure, &mut self.force, &mut self.stencils, &self.grid);
        if self.threads > 1 {
            // each thread the forces and stencils of its share of the points
            // (the forces bit-identical to the whole structure's)
            stencils.resize(structure.len(), Stencil::default());
            let chunk = points.len().div_ceil(self.force_shares.len()).max(1);
            force.par_chunks_mut(chunk).zip(stencils.par_chunks_mut(chunk)).zip(self.force_shares.par_iter()).for_each(
                |((force, stencils), share)| {
                    structure.compute_forces_share(points, force, share);
                    if !midpoint {
                        for (s, x) in stencils.iter_mut().zip(&points[share.points.clone()]) {
                            *s = Stencil::at(grid, x);
                        }
                    }
                },
            );
        } else {
            structure.compute_forces(points, force);
            if !midpoint {
                compute_stencils_parallel(grid, points, stencils, 1);
            }
        }
        laps.lap(&mut self.stage_times, Stage::Forces);
        // (3) spread f^n at X^n (f is zero here: the fluid step consumes it)
        self.spreader.spread(&self.grid, &self.stencils, &self.force, &self.structure.weight, &mut self.f);
        laps.lap(&mut self.stage_times, Stage::Spreading);
        // (4) fluid step to u^{n+1}, with the load -(dp/Lz) e_z on every node
        // added after the spreading (docs/method.md 9); the energy budget needs
        // u^n after it, so then the step goes into the spare field and swaps
        self.solver.body_force = [0.0, 0.0, -self.pressure_head / self.grid.lz];
        let mut spare = self.spare_u.take();
        let mut keep = keep.or(spare.as_mut());
        let stats = match keep.as_deref_mut() {
            None => self.solver.step_timed(&mut self.u, &mut self.f, dt, &mut self.stage_times),
            Some(keep) => {
                let stats = self.solver.step_timed_into(&self.u, keep, &mut self.f, dt, &mut self.stage_times);
                std::mem::swap(&mut self.u, keep);
                stats
            }
        };
        laps = Laps::start();
        // (5) X^{n+1} = X^n + dt U(u^{n+1}, X^n); the pumping power uses the same U
        // (midpoint: U((u^n + u^{n+1})/2, X^{n+1/2}))
        let order = if midpoint { SumOrder::Split } else { SumOrder::Paper };
        interpolate_velocity_parallel(order, &self.grid, &self.stencils, &self.u, &mut self.velocity_at_points, self.threads);
        if midpoint {
            for (v, a) in self.velocity_at_points.iter_mut().zip(&self.velocity_start) {
                *v = std::array::from_fn(|q| 0.5 * (v[q] + a[q]));
            }
        }
        let at = if midpoint { &self.half_points } else { &self.structure.points };
        let power = pump_power(self.pumping.as_ref(), &self.structure, at, &self.velocity_at_points);
        // the structure's power on the fluid, sum_k w_k F_k . U_k (the energy budget's)
        let force_power = self.scene.energy_budget.then(|| {
            let dot = |f: &[f64; 3], v: &[f64; 3]| f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
            self.force
                .iter()
                .zip(&self.velocity_at_points)
                .zip(&self.structure.weight)
                .map(|((f, v), w)| dot(f, v) * w)
                .sum::<f64>()
        });
        for (x, v) in self.structure.points.iter_mut().zip(&self.velocity_at_points) {
            for q in 0..3 {
                x[q] += dt * v[q];
            }
        }
        if !self.tracers.is_empty() {
            compute_stencils_parallel(&self.grid, &self.tracers, &mut self.tracer_stencils, self.threads);
            interpolate_velocity_parallel(
                SumOrder::Paper,
                &self.grid,
                &self.tracer_stencils,
                &self.u,
                &mut self.velocity_at_tracers,
                self.threads,
            );
            let box_len = [self.grid.lx, self.grid.ly, self.grid.lz];
            for (x, v) in self.tracers.iter_mut().zip(&self.velocity_at_tracers) {
                for q in 0..3 {
                    x[q] = (x[q] + dt * v[q]).rem_euclid(box_len[q]);
                }
            }
        }
        laps.lap(&mut self.stage_times, Stage::Move);
        // (6) phase and time, then the diagnostics from u^{n+1}
        self.phase += self.forcing.frequency * dt;
        self.diag.t += dt;
        self.diag.step += 1;
        self.diag.dt = dt;
        self.diag.pump_power = power;
        self.diag.work += dt * power;
        // u^n is where the step's swap left it: the caller's `keep` or the spare field
        let energy = force_power.zip(keep.as_deref()).map(|(force_power, u_old)| {
            energy_rates(
                &self.grid,
                &EnergyInputs {
                    rho: self.scene.rho,
                    mu: self.scene.mu,
                    dt,
                    midpoint,
                    u_old,
                    u_new: &self.u,
                    advection: self.solver.used_advection(),
                    advection_uniform: self.solver.uniform_advection(),
                    body_force: self.solver.body_force,
                    force_power,
                },
            )
        });
        self.spare_u = spare;
        let view = StepView {
            grid: &self.grid,
            scene: &self.scene,
            u: &self.u,
            structure: &self.structure,
            force: &self.force,
            tube: self.tube.as_ref(),
            baffle: self.baffle.as_ref(),
            pumping: self.pumping.as_ref(),
            tracers: &self.tracers,
            phase: self.phase,
            amplitude: self.forcing.amplitude,
            duty: self.forcing.duty,
            pressure_head: self.pressure_head,
            plane_sums: self.solver.plane_sums(),
            energy,
        };
        let measured = self.measures.after_step(&mut self.diag, &view, dt, stats);
        laps.lap(&mut self.stage_times, Stage::Diagnostics);
        self.stage_times.steps += 1;
        measured
    }

    /// Wall time per stage of the steps taken so far (summed; see [`Stage`]).
    pub fn stage_times(&self) -> StageTimes {
        self.stage_times
    }

    /// Starts the stage clock's sums again (the bench, after its warm-up).
    pub fn reset_stage_times(&mut self) {
        self.stage_times = StageTimes::default();
    }

    pub fn time(&self) -> f64 {
        self.diag.t
    }

    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diag
    }

    /// The forcing in use.
    pub fn forcing(&self) -> Forcing {
        self.forcing
    }

    /// Checks a forcing for this simulation's tube without applying it.
    pub fn check_forcing(&self, f: Forcing) -> Result<(), Error> {
        self.scene.check_forcing(f)
    }

    /// Changes the forcing between steps; the phase is integrated, so the target
    /// does not jump. Refused values change nothing.
    pub fn set_forcing(&mut self, f: Forcing) -> Result<(), Error> {
        self.check_forcing(f)?;
        self.forcing = f;
        Ok(())
    }

    /// The pressure head the pump works against, dyne/cm^2 (docs/method.md 9).
    pub fn pressure_head(&self) -> f64 {
        self.pressure_head
    }

    /// Checks a pressure head for this simulation (a nonzero head needs the
    /// baffle) without applying it.
    pub fn check_pressure_head(&self, dp: f64) -> Result<(), Error> {
        self.scene.check_pressure_head(dp)
    }

    /// Changes the pressure head between steps. Refused values change nothing.
    pub fn set_pressure_head(&mut self, dp: f64) -> Result<(), Error> {
        self.check_pressure_head(dp)?;
        self.pressure_head = dp;
        Ok(())
    }

    /// The baffle's points in the structure, when the scene has one.
    pub fn baffle(&self) -> Option<&BaffleGeometry> {
        self.baffle.as_ref()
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
            frequency: self.forcing.frequency,
            amplitude: self.forcing.amplitude,
            duty: self.forcing.duty,
            parts: self.scene.parts.names().iter().map(|n| n.to_string()).collect(),
            pressure_head: self.pressure_head,
            u: self.u.clone(),
            points: self.structure.points.clone(),
            tracers: self.tracers.clone(),
            diagnostics: self.diag.clone(),
            cycle_marks: self.measures.marks.clone(),
            advection_history: self.solver.advection_history().cloned(),
        }
    }

    /// As [`Simulation::save_state`], into an existing state whose buffers are
    /// reused (no allocation once it has the right sizes): for a rollback point
    /// taken before every communication step.
    pub fn save_state_into(&self, s: &mut State) {
        if s.parts.len() != self.scene.parts.names().len() {
            s.parts = self.scene.parts.names().iter().map(|n| n.to_string()).collect();
        }
        for c in 0..3 {
            s.u[c].clone_from(&self.u[c]);
        }
        self.save_state_but_velocity_into(s);
    }

    /// As [`Simulation::save_state_into`] but for the velocity (and the parts'
    /// names, which a simulation never changes), into a state saved from this
    /// simulation before; allocates nothing. The velocity comes from
    /// [`Simulation::step_dt_keeping_velocity`], without a copy.
    pub fn save_state_but_velocity_into(&self, s: &mut State) {
        s.version = STATE_VERSION;
        (s.nx, s.ny, s.nz) = (self.grid.nx, self.grid.ny, self.grid.nz);
        s.t = self.diag.t;
        s.step = self.diag.step;
        s.phase = self.phase;
        (s.frequency, s.amplitude, s.duty) = (self.forcing.frequency, self.forcing.amplitude, self.forcing.duty);
        s.pressure_head = self.pressure_head;
        s.points.clone_from(&self.structure.points);
        s.tracers.clone_from(&self.tracers);
        s.diagnostics.copy_from(&self.diag);
        s.cycle_marks.copy_from(&self.measures.marks);
        match (&mut s.advection_history, self.solver.advection_history()) {
            (Some(to), Some(from)) => {
                for c in 0..3 {
                    to.a[c].clone_from(&from.a[c]);
                }
                to.dt = from.dt;
            }
            (to, from) => *to = from.cloned(),
        }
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
        let parts = self.scene.parts.names();
        if s.parts.len() != parts.len() || s.parts.iter().zip(&parts).any(|(a, b)| a != b) {
            return Err(Error::StateMismatch(format!("parts {}, this simulation has {}", s.parts.join(", "), parts.join(", "))));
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
        if s.diagnostics.sealed_loop.is_some() != self.baffle.is_some()
            || s.cycle_marks.sealed_loop.is_some() != self.baffle.is_some()
        {
            return Err(Error::StateMismatch("the loop's diagnostics do not fit this simulation's baffle".into()));
        }
        if s.cycle_marks.metrics_period != self.scene.metrics_period {
            return Err(Error::StateMismatch(format!(
                "cycle marks counted in windows of metrics_period = {} s, this simulation's metrics_period is {} s (0: the forcing cycle)",
                s.cycle_marks.metrics_period, self.scene.metrics_period
            )));
        }
        self.check_forcing(s.forcing())?;
        self.check_pressure_head(s.pressure_head)?;
        if !(s.t.is_finite() && s.phase.is_finite()) {
            return Err(Error::StateMismatch(format!("time {} or phase {} not finite", s.t, s.phase)));
        }
        if let Some(h) = &s.advection_history {
            if h.a.iter().any(|c| c.len() != n) {
                return Err(Error::StateMismatch("advection history arrays of the wrong length".into()));
            }
            if !(h.dt.is_finite() && h.dt >= 0.0) || h.a.iter().flatten().any(|v| !v.is_finite()) {
                return Err(Error::StateMismatch(format!("advection history not finite (dt {})", h.dt)));
            }
        }
        for c in 0..3 {
            self.u[c].copy_from_slice(&s.u[c]);
        }
        self.structure.points.copy_from_slice(&s.points);
        self.tracers.copy_from_slice(&s.tracers);
        self.phase = s.phase;
        self.forcing = s.forcing();
        self.pressure_head = s.pressure_head;
        self.diag.copy_from(&s.diagnostics);
        self.measures.marks.copy_from(&s.cycle_marks);
        // a midpoint run goes on with the state's history; a state without one
        // (the paper's scheme, version 2 or 3) makes the next step a first step,
        // and a paper run ignores a midpoint state's history
        self.solver.set_advection_history(s.advection_history.as_ref());
        self.normalise_energy_budget();
        Ok(())
    }

    /// The energy budget's diagnostics as the scene asks, whatever the state
    /// held: kept when both have it, dropped without `energy_budget`, and, for
    /// a state saved without it, started here (integrals from 0, the kinetic
    /// energy and the cycle mark at this state's).
    fn normalise_energy_budget(&mut self) {
        if !self.scene.energy_budget {
            self.diag.energy = None;
            self.measures.marks.energy = None;
        } else if self.diag.energy.is_none() || self.measures.marks.energy.is_none() {
            let kinetic = 0.5 * self.scene.rho * self.u.iter().flatten().map(|v| v * v).sum::<f64>() * self.grid.cell_volume();
            let totals = EnergyTotals { kinetic, ..EnergyTotals::default() };
            self.diag.energy = Some(EnergyDiagnostics { totals, ..EnergyDiagnostics::default() });
            self.measures.marks.energy = Some(totals);
        }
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

/// How many equal substeps no longer than `max_dt` cover `span` > 0, at least 1:
/// the one count of substeps (the run, the CLI and fmi2DoStep take it). A float,
/// since the count of a long span need not fit a u64.
pub fn substep_count(span: f64, max_dt: f64) -> f64 {
    // 1e-9: a span that is a multiple of max_dt up to rounding takes that many steps
    ((span / max_dt) - 1e-9).ceil().max(1.0)
}

/// The worker threads for a scene's `threads` (0 = automatic): a small 3-D
/// grid gains nothing from a second thread, so it leaves the other cores free;
/// a 2-D grid's long x/y transforms do gain, so it takes all cores
/// (docs/performance.md, "Automatic thread count").
fn worker_threads(threads: usize, grid: &Grid) -> usize {
    match threads {
        0 if grid.len() < AUTO_THREADS_MIN_NODES && grid.nz > 1 => 1,
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

/// Equal substeps no longer than `max_dt` covering `span`: (count, dt).
pub fn substeps(span: f64, max_dt: f64) -> (u64, f64) {
    if span <= 0.0 {
        return (0, max_dt);
    }
    let n = substep_count(span, max_dt) as u64;
    (n, span / n as f64)
}
