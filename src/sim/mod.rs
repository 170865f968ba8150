//! The physics of docs/model.md: pure, deterministic, no I/O.
//!
//! Where things live, by concept:
//! - [`study`]: the study document, read once into a validated [`Study`];
//! - [`car`]: the vehicle's parameters, the 17-DOF model, its mirror halves and its modes;
//! - [`track`]: the irregularity spectra, their catalogue, the sliding-summation synthesis,
//!   measured and deterministic profiles, and the rails each wheel reads;
//! - [`methods`]: the time method (exact discretization, step kernels) and the spectral one;
//! - [`indicators`]: what a piece measures and the indicators of dynamic quality with their
//!   limits;
//! - [`run`]: a study compiled once into a [`Plan`], its pieces, batches and the study result;
//! - [`control`]: the semi-active control laws of the absorbers and the controlled step;
//! - [`design`]: sweeps, optimisation and calibration; [`numeric`]: quadrature and erf;
//!   [`checks`]: the model checks of docs/model.md §8.
//!
//! The data flows down once: [`study::parse_study`] validates a study document into a
//! [`Study`]; [`Plan::new`] compiles it (models, discretizations, track weights, each once);
//! [`Plan::run_piece`] computes one speed × variant ([`run::batch::run_all`] all of them on N
//! threads) into [`Measures`](indicators::measures::Measures) and then the indicators of the
//! [`registry`](indicators::registry); [`run::result::assemble`] derives the study result.

pub mod cancel;
pub mod car;
pub mod checks;
pub mod control;
pub mod design;
pub mod error;
pub mod indicators;
pub mod methods;
pub mod numeric;
pub mod run;
pub mod study;
pub mod track;

pub use cancel::Cancel;
pub use error::{InputError, InputKind, SimError};
pub use indicators::measures::PieceResult;
pub use run::plan::Plan;
pub use run::result::{StudyResult, assemble, power_csv, results_csv};
pub use study::{PieceSpec, Study, StudyRequest, parse_study};

pub use run::piece::run_piece;
