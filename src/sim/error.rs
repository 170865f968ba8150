//! Errors of the simulator: bad input names its field, numerical failure says what failed.

use serde::Serialize;

/// A request value that cannot be used, with the path of the field (as a user wrote it, e.g.
/// `vehicle.overrides.body.mass` or `speeds_kmh[2]`), the reason and its kind.
#[derive(Clone, Debug, PartialEq, Serialize, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct InputError {
    pub field: String,
    pub reason: String,
    /// What sort of problem it is: callers decide by this, never by the text of `reason`.
    #[serde(skip)]
    pub kind: InputKind,
}

/// The sorts of bad input, from the outermost (the text is not JSON) to the innermost (a value
/// that cannot be used).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InputKind {
    /// The text is not one JSON value.
    Malformed,
    /// An object names a key twice.
    DuplicateKey,
    /// An object names a key its type does not have.
    UnknownField,
    /// A value of the wrong type, out of range, or inconsistent with another.
    #[default]
    BadValue,
}

impl InputError {
    /// A value that cannot be used ([`InputKind::BadValue`]).
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
            kind: InputKind::BadValue,
        }
    }

    /// The same error, of another kind.
    pub fn of_kind(self, kind: InputKind) -> Self {
        Self { kind, ..self }
    }

    /// The same error seen from one level up (`body.mass` inside `vehicle` → `vehicle.body.mass`).
    pub fn within(self, parent: &str) -> Self {
        let field = if self.field.is_empty() {
            parent.to_string()
        } else if self.field.starts_with('[') {
            format!("{parent}{}", self.field)
        } else {
            format!("{parent}.{}", self.field)
        };
        Self { field, ..self }
    }
}

/// A key of a JSON object as one segment of a field path: the key itself, or `None` for a key
/// that cannot be one (empty, or holding a `.` or a `[`), whose path would read as another's
/// or hold an empty segment (`vehicle..mass`); the error names the object holding such a
/// key, and the key in its reason.
pub fn path_segment(key: &str) -> Option<&str> {
    (!key.is_empty() && !key.contains(['.', '[', ']'])).then_some(key)
}

/// Whether a dotted path (`body.mass`, an override's key) is one segment after another.
pub fn is_dotted_path(path: &str) -> bool {
    path.split('.').all(|key| path_segment(key).is_some())
}

/// A simulation that cannot be computed although its input passed validation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(transparent)]
    Input(#[from] InputError),
    /// A mode that does not decay. With positive masses, stiffnesses and dampings the car is
    /// passive, so this means a coordinate the springs hardly hold (a near-zero stiffness) or
    /// parameters so many orders of magnitude apart that the model cannot be solved accurately.
    #[error(
        "the model has a mode that does not decay (eigenvalue real part {max_real_part:.4e} 1/s \
         ≥ 0): a coordinate held by a near-zero stiffness, or parameters too many orders of \
         magnitude apart to be solved accurately"
    )]
    Unstable { max_real_part: f64 },
    /// A matrix that must be invertible is not (e.g. a free rigid-body mode).
    #[error("singular matrix in {what}: the parameter set leaves a coordinate unrestrained")]
    Singular { what: String },
    /// A computation produced NaN or infinity (parameters of wildly different magnitude).
    #[error("non-finite numbers in {what}: the parameters are out of the range the solver handles")]
    NonFinite { what: String },
    /// The run was stopped through its [`Cancel`](super::cancel::Cancel) flag: its study was
    /// cancelled or its lease taken over, so nothing it computed is wanted.
    #[error("the run was cancelled")]
    Cancelled,
}

/// Validate that `value` is a finite number greater than zero.
pub fn positive(field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(InputError::new(
            field,
            format!("must be a finite number > 0, got {value}"),
        ))
    }
}

/// Validate that `value` is a finite number that is not negative.
pub fn non_negative(field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(InputError::new(
            field,
            format!("must be a finite number >= 0, got {value}"),
        ))
    }
}
