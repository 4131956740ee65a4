//! Wall time per phase of the step, summed over steps, for the bench's "where
//! the time goes" table. Per instance (no global state); a clock read costs
//! about 20 ns, ten per step, against milliseconds of work.

use std::time::Instant;

/// The phases of METHOD.md section 6, the fluid step split in three.
pub const PHASES: [&str; 7] = [
    "forces + stencils",
    "spreading",
    "rhs + z transforms",
    "y/x transforms + projection",
    "inverse z + statistics",
    "interpolation + move",
    "diagnostics",
];

#[derive(Clone, Copy, Debug, Default)]
pub struct PhaseTimes {
    /// seconds per phase (index as [`PHASES`])
    pub seconds: [f64; 7],
    pub steps: u64,
}

impl PhaseTimes {
    /// Milliseconds per step of each phase.
    pub fn ms_per_step(&self) -> [f64; 7] {
        let n = self.steps.max(1) as f64;
        self.seconds.map(|s| 1e3 * s / n)
    }
}

/// Laps of a clock: `lap(i)` charges the time since the previous lap to phase i.
pub struct Laps {
    last: Instant,
}

impl Laps {
    #[inline]
    pub fn start() -> Laps {
        Laps { last: Instant::now() }
    }

    #[inline]
    pub fn lap(&mut self, times: &mut PhaseTimes, phase: usize) {
        let now = Instant::now();
        times.seconds[phase] += (now - self.last).as_secs_f64();
        self.last = now;
    }
}
