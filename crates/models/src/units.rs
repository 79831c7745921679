//! US customary units in SI, exact by definition: what the thesis' tables are printed in
//! (stated once, in `splash_core::units`, and re-exported here for the physics).

pub use splash_core::units::{FT, IN, LB_MASS, LBF, PSI, SLUG};
