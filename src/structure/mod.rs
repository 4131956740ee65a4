//! The immersed structure as data (METHOD.md section 4): points with weights and
//! a list of force terms. The tube, the circle and the baffle are generators of
//! that data; the force loop knows nothing of any of them.
pub mod baffle;
pub mod circle;
pub mod terms;
pub mod tube;

pub use baffle::BaffleGeometry;
pub use terms::{Bend, BendingFamily, Spring, SpringFamily, SpringLaw, Structure, Tethers};
pub use tube::TubeGeometry;
