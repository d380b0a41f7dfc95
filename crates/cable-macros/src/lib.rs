//! `cable_model!(n = 60)`: a cable model generated at compile time.
//!
//! The macro is a thin shell over `cable_codegen::expand`; all logic, and its
//! tests, live there.

/// Generates a cable model struct implementing `cable_runtime::CableModel`.
///
/// Arguments: `n = <links>` (required), `end = free | fixed` (default `free`),
/// `name = <Type>` (default `Cable<n>`).
///
/// ```ignore
/// cable_macros::cable_model!(n = 60);
/// cable_macros::cable_model!(n = 80, end = fixed, name = Anchored80);
/// ```
#[proc_macro]
pub fn cable_model(args: proc_macro::TokenStream) -> proc_macro::TokenStream {
    cable_codegen::expand(args.into()).into()
}
