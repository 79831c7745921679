//! Splash study files: TOML with units, validated with errors that name the key, and the
//! expansion of their design (grid, Latin hypercube, Monte Carlo, scrambled Sobol, Saltelli's
//! pick-freeze design, or a list of points) into fully resolved SI `Case`s.
//!
//! A `Study` is parsed once; `Study::point(i)` then gives design point i as a pure function
//! of (study, i), cheap enough to call 10^8 times from any number of threads in any order.
//! The schema is documented in this crate's README.md, and each key's error message says what
//! that key allows.
#![deny(missing_docs)]

mod copula;
mod design;
mod dist;
mod error;
mod list;
mod optimise;
mod params;
mod parse;
mod reader;
mod saltelli;
mod sobol;
mod study;
pub mod surrogate_file;

pub use error::StudyError;
pub use saltelli::{SaltelliBlock, SaltelliLayout};
pub use study::Study;
