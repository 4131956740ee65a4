//! The whole state of a run (serde), for rollback, FMU state and comparison.
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct State {
    /// format version
    pub version: u32,
    pub nx: usize, pub ny: usize, pub nz: usize,
    /// s
    pub t: f64,
    pub step: u64,
    /// integrated forcing phase, cycles
    pub phase: f64,
    /// current forcing: Hz, cm, 1
    pub frequency: f64, pub amplitude: f64, pub duty: f64,
    /// velocity on the nodes, index (i*Ny + j)*Nz + k, cm/s
    pub u: [Vec<f64>; 3],
    /// Lagrangian points, cm
    pub points: Vec<[f64; 3]>,
    /// tracers, cm
    pub tracers: Vec<[f64; 3]>,
    /// accumulated diagnostics
    pub diagnostics: crate::Diagnostics,
    pub cycle_marks: crate::diagnostics::CycleMarks,
}
