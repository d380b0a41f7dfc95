//! `cable_model!(n = 60)`: a cable model generated at compile time.
//!
//! The macro is a thin shell over `cable_codegen::expand`; all logic, and its
//! tests, live there.

/// Generates a cable model struct implementing `cable_runtime::CableModel`.
///
/// Arguments, each at most once, in any order; every bad one is a compile
/// error at its own token:
///
/// | argument | values | default |
/// |---|---|---|
/// | `n` | links, 1 to 400 (2000 with `dense = false`) | required |
/// | `end` | `free` (a terminal mass) or `fixed` (anchored) | `free` |
/// | `name` | the struct's name | `Cable<n>` |
/// | `dense` | `true`: `I(q)` and `F(q, q̇)` written out entry by entry too; `false`: only the O(n) parts, the dense terms from `DynamicCable` (linear source size, for large `n`) | `true` |
/// | `ocean` | `true`: added mass in `I(q)`, `F` and the recursion, and the drag law chosen at run time (Morison drag in a current); `false`: the paper's literal model, which refuses parameters that need more | `false` |
/// | `unroll` | `full` (every link written out) or a block size `N` (a loop over blocks of `N` written-out links) | written out up to 80 links, blocks of 16 past that |
///
/// ```ignore
/// cable_macros::cable_model!(n = 60);
/// cable_macros::cable_model!(n = 80, end = fixed, name = Anchored80);
/// cable_macros::cable_model!(n = 320, dense = false, unroll = 32, name = Long320);
/// cable_macros::cable_model!(n = 50, ocean = true, name = Tether50);
/// ```
#[proc_macro]
pub fn cable_model(args: proc_macro::TokenStream) -> proc_macro::TokenStream {
    cable_codegen::expand(args.into()).into()
}
