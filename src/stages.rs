//! Wall time per stage of the step, summed over steps, for the bench's "where
//! the time goes" table. Per instance (no global state); a clock read costs
//! about 20 ns, ten per step, against milliseconds of work.

use std::time::Instant;

/// The stages of the step: docs/method.md 6's, the fluid step split in three.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// (1)-(2) the targets, the forces and the delta stencils
    Forces,
    /// (3) spreading the force onto the grid
    Spreading,
    /// (4) the right-hand side and the forward z transforms
    RhsZ,
    /// (4) the y/x transforms and the projection between them
    PlanesProjection,
    /// (4) the inverse z transforms and the field statistics
    InverseZ,
    /// (5) interpolating the velocity and moving points and tracers
    Move,
    /// (6) the measurements and the guard
    Diagnostics,
}

impl Stage {
    /// Every stage, in the step's order (the index of [`StageTimes::seconds`]).
    pub const ALL: [Stage; 7] =
        [Stage::Forces, Stage::Spreading, Stage::RhsZ, Stage::PlanesProjection, Stage::InverseZ, Stage::Move, Stage::Diagnostics];

    /// Its name in the bench's table.
    pub const fn name(self) -> &'static str {
        match self {
            Stage::Forces => "forces + stencils",
            Stage::Spreading => "spreading",
            Stage::RhsZ => "rhs + z transforms",
            Stage::PlanesProjection => "y/x transforms + projection",
            Stage::InverseZ => "inverse z + statistics",
            Stage::Move => "interpolation + move",
            Stage::Diagnostics => "diagnostics",
        }
    }
}

/// The stages' names, in the step's order.
pub const STAGES: [&str; 7] = {
    let mut names = [""; 7];
    let mut i = 0;
    while i < 7 {
        names[i] = Stage::ALL[i].name();
        i += 1;
    }
    names
};

#[derive(Clone, Copy, Debug, Default)]
pub struct StageTimes {
    /// seconds per stage (index as [`Stage::ALL`])
    pub seconds: [f64; 7],
    pub steps: u64,
}

impl StageTimes {
    /// Milliseconds per step of each stage.
    pub fn ms_per_step(&self) -> [f64; 7] {
        let n = self.steps.max(1) as f64;
        self.seconds.map(|s| 1e3 * s / n)
    }
}

/// Laps of a clock: `lap(stage)` charges the time since the previous lap to it.
pub struct Laps {
    last: Instant,
}

impl Laps {
    #[inline]
    pub fn start() -> Laps {
        Laps { last: Instant::now() }
    }

    #[inline]
    pub fn lap(&mut self, times: &mut StageTimes, stage: Stage) {
        let now = Instant::now();
        times.seconds[stage as usize] += (now - self.last).as_secs_f64();
        self.last = now;
    }
}
