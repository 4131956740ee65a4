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
    /// sqrt(mean over nodes of |u|^2), cm/s
    pub u_rms: f64,
    /// mixing index kappa = (S - S0)/(Smax - S0) (paper eq. 3.2), when tracers are on
    pub mixing: Option<f64>,
    /// Shannon entropy S of the tracers, when tracers are on
    pub entropy: Option<f64>,
}

/// Flux integrals, work and time at the last two cycle boundaries
/// (steps at which floor(phase + 1e-9) increased); t = 0 counts as one.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct CycleMarks {
    pub last_t: f64,
    pub last_flux_integral: Vec<f64>,
    pub last_work: f64,
    pub cycle_index: i64,
}
