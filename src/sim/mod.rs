//! The physics of docs/model.md: pure, deterministic, no I/O.
//!
//! The data flows down once: [`study::parse_study`] validates a study document into a
//! [`Study`]; [`Plan::new`] compiles it (models, discretizations, track weights, each once);
//! [`Plan::run_piece`] computes one speed × variant ([`batch::run_all`] all of them on N
//! threads) into [`Measures`](measures::Measures) and then the indicators of the
//! [`registry`](indicators::registry); [`result::assemble`] derives the study result.

pub mod batch;
pub mod cancel;
pub mod checks;
pub mod design;
pub mod discretization;
pub mod error;
pub mod grid;
pub mod indicators;
pub mod integrate;
pub mod measures;
pub mod mirror;
pub mod modal;
pub mod model;
pub mod numeric;
pub mod piece;
pub mod plan;
pub mod rails;
pub mod random_track;
pub mod result;
pub mod spectra;
pub mod spectral;
mod spectral_piece;
pub mod step_kernel;
pub mod study;
mod time_piece;
pub mod track;
pub mod track_catalogue;
pub mod vehicle;

pub use cancel::Cancel;
pub use error::{InputError, SimError};
pub use measures::PieceResult;
pub use plan::Plan;
pub use result::{StudyResult, assemble, power_csv, results_csv};
pub use study::{PieceSpec, Study, StudyRequest, parse_study};

pub use piece::run_piece;
