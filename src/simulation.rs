//! The time step in METHOD.md section 6's order, the stability guard, and the
//! whole state. (API skeleton: bodies being written.)
use crate::{Diagnostics, Error, Scene, State};

pub struct Simulation {
    scene: Scene,
    diag: Diagnostics,
}

impl Simulation {
    /// Builds every plan and buffer the run needs; a step allocates nothing.
    pub fn new(scene: Scene) -> Result<Simulation, Error> {
        scene.validate()?;
        todo!()
    }
    pub fn scene(&self) -> &Scene { &self.scene }
    /// One substep of the scene's dt.
    pub fn step(&mut self) -> Result<(), Error> { let dt = self.scene.dt; self.step_dt(dt) }
    /// One substep of the given dt (0 < dt). On an `Unstable` error the state is
    /// that of the failed step: restore a saved state to go on.
    pub fn step_dt(&mut self, _dt: f64) -> Result<(), Error> { todo!() }
    /// Advances to `t_end` with equal substeps no longer than the scene's dt.
    pub fn advance_to(&mut self, _t_end: f64) -> Result<(), Error> { todo!() }
    pub fn time(&self) -> f64 { self.diag.t }
    pub fn diagnostics(&self) -> &Diagnostics { &self.diag }
    /// Changes frequency (Hz), amplitude (cm) and duty between steps; the phase
    /// is integrated, so the target does not jump. Refused values change nothing.
    pub fn set_forcing(&mut self, _frequency: f64, _amplitude: f64, _duty: f64) -> Result<(), Error> { todo!() }
    /// The whole state: fields, points, tracers, time, phase, accumulators.
    pub fn save_state(&self) -> State { todo!() }
    /// Restores a state saved from a simulation of the same scene; continuing
    /// from it is bit-identical to not having stopped.
    pub fn restore_state(&mut self, _state: &State) -> Result<(), Error> { todo!() }
    /// Velocity components on the nodes, index (i*Ny + j)*Nz + k, cm/s.
    pub fn velocity(&self) -> [&[f64]; 3] { todo!() }
    /// Lagrangian points (unwrapped), cm.
    pub fn points(&self) -> &[[f64; 3]] { todo!() }
    /// Tracer positions (wrapped into the box), cm; empty without mixing.
    pub fn tracers(&self) -> &[[f64; 3]] { todo!() }
}
