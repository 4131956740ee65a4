//! The immersed structure as data (METHOD.md section 4): points with weights and
//! a list of force terms. The tube and the circle are generators of that data;
//! the force loop knows nothing of either.
pub mod circle;
pub mod terms;
pub mod tube;

pub use terms::{Bend, BendingFamily, Spring, SpringFamily, SpringLaw, Structure, Tethers};
pub use tube::TubeGeometry;
