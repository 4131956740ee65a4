//! Windkessel.fmu: a lumped circulation model for TubePump's sealed loop, and the
//! second model of the generic FMI layer (`fmi2-layer`): it shows that the layer
//! holds no physics of the pump. `ode` is the exact step, `source` the pulsatile
//! waveform, `model` the binding to the layer.

pub mod model;
pub mod ode;
pub mod source;

fmi2_layer::export_fmi2!(crate::model::Windkessel);
