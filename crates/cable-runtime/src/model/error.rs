//! Why parameters cannot make a model: one error type, and the range checks
//! every parameter goes through.

use super::end::End;

/// A parameter that no physical cable can have.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A value must be finite and greater than zero.
    #[error("{field}{} must be positive and finite, got {value}", at_link(*.link))]
    NotPositive {
        /// The parameter's name.
        field: &'static str,
        /// 1-based link number, where the field belongs to a link.
        link: Option<usize>,
        /// The rejected value.
        value: f64,
    },
    /// More links than [`MAX_LINKS`](super::params::MAX_LINKS).
    #[error("{links} links are more than the {max} supported")]
    TooManyLinks {
        /// The number asked for.
        links: usize,
        /// [`MAX_LINKS`](super::params::MAX_LINKS).
        max: usize,
    },
    /// A value must be finite and not negative.
    #[error("{field}{} must be finite and not negative, got {value}", at_link(*.link))]
    Negative {
        /// The parameter's name.
        field: &'static str,
        /// 1-based link number, where the field belongs to a link.
        link: Option<usize>,
        /// The rejected value.
        value: f64,
    },
    /// A value must be finite.
    #[error("{field}{} must be finite, got {value}", at_link(*.link))]
    NotFinite {
        /// The parameter's name.
        field: &'static str,
        /// 1-based link number, where the field belongs to a link.
        link: Option<usize>,
        /// The rejected value.
        value: f64,
    },
    /// A cable needs at least one link.
    #[error("a cable needs at least one link, got 0")]
    NoLinks,
    /// A model compiled for `expected` links was given parameters for `found`.
    #[error("this model is compiled for {expected} links, but the parameters have {found}")]
    LinkCount {
        /// Links the model was generated for.
        expected: usize,
        /// Links in the parameters.
        found: usize,
    },
    /// A model generated for one end kind was given parameters for the other.
    #[error(
        "this model is generated for a {expected} end, but the parameters are for a {found} end"
    )]
    EndMismatch {
        /// End the model was generated for.
        expected: End,
        /// End in the parameters.
        found: End,
    },
    /// Segment or link counts that do not add up.
    #[error("{0}")]
    Layout(String),
    /// A generated planar model given a seabed it was not generated for.
    #[error(
        "this generated planar model has no seabed; generate it with `seabed = true`, or \
         run the seabed on DynamicCable or the 3D models"
    )]
    SeabedUnsupported,
    /// A planar model asked for what only the 3D model has.
    #[error("the planar model cannot take {feature}: that needs the 3D model (`dimensions = 3`)")]
    NeedsSpace {
        /// What was asked for.
        feature: &'static str,
    },
    /// Physics a generated model was not generated with.
    #[error(
        "this model is generated without {feature}, which the parameters use; \
         generate it with `ocean = true` or use DynamicCable"
    )]
    Unsupported {
        /// What is missing, e.g. "added mass".
        feature: &'static str,
    },
}

fn at_link(link: Option<usize>) -> String {
    link.map(|i| format!(" of link {i}")).unwrap_or_default()
}

/// `value` finite and greater than zero, else [`ParamError::NotPositive`].
pub fn positive(field: &'static str, link: Option<usize>, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::NotPositive { field, link, value })
    }
}

/// `value` finite and at least zero, else [`ParamError::Negative`].
pub fn non_negative(
    field: &'static str,
    link: Option<usize>,
    value: f64,
) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::Negative { field, link, value })
    }
}

/// `value` finite, else [`ParamError::NotFinite`].
pub fn finite(field: &'static str, link: Option<usize>, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::NotFinite { field, link, value })
    }
}
