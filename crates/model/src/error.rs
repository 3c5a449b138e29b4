//! The crate's error type: model inputs that come from outside (a problem
//! file, the command line) and cannot describe a physical system.

/// Why a model input was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A spin axis given as a vector that has no direction.
    #[error(
        "the spin axis ({}, {}, {}) has no direction: its components must be finite and not all zero",
        .0[0], .0[1], .0[2]
    )]
    AxisWithoutDirection([f64; 3]),
    /// A tilt angle of the spin axis that is not a finite number of degrees.
    #[error("the tilt angle {name} = {value} is not a finite number of degrees")]
    TiltNotFinite {
        /// `tilt_to_yaw` or `tilt_to_roll`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}
