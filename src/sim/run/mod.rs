//! Running a study: the [`Plan`](plan::Plan) it compiles to once, one piece (a speed × variant)
//! by either method, a batch of pieces on N threads, the study's modal tables, and the study result
//! assembled from the pieces.

pub mod batch;
mod comfort;
pub mod modal;
pub mod piece;
pub mod plan;
pub mod result;
pub mod validity;
