//! Emission: one small function per part of the model, each returning the tokens
//! of one method. The generated code names `::cable_runtime` only.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::graph::{Graph, idx};
use crate::spec::{EndKind, ModelSpec};
use crate::symbolic::{self, Term};

fn end_tokens(end: EndKind) -> TokenStream {
    match end {
        EndKind::Free => quote! { ::cable_runtime::End::Free },
        EndKind::Fixed => quote! { ::cable_runtime::End::Fixed },
    }
}

/// The statements that write a symmetric matrix term's entries into `out`.
fn matrix_body(term: &Term, dof: usize) -> TokenStream {
    let mut g = Graph::new();
    for e in &term.entries {
        let col = e.col.unwrap_or(e.row);
        let a = idx(e.row * dof + col);
        if col == e.row {
            g.assign(quote! { out[#a] }, &e.expr);
        } else {
            let b = idx(col * dof + e.row);
            g.assign_pair(quote! { out[#a] }, quote! { out[#b] }, &e.expr);
        }
    }
    g.emit()
}

/// The statements that write a vector term into `out`, zero where it has no entry.
fn vector_body(term: &Term, dof: usize) -> TokenStream {
    let mut g = Graph::new();
    let mut zeros = TokenStream::new();
    for row in 0..dof {
        let at = idx(row);
        match term.entries.iter().find(|e| e.row == row) {
            Some(e) => g.assign(quote! { out[#at] }, &e.expr),
            None => zeros.extend(quote! { out[#at] = 0.0; }),
        }
    }
    let body = g.emit();
    quote! { #zeros #body }
}

/// `mass_matrix`: every entry of `I(q)`.
pub fn mass_matrix(spec: &ModelSpec) -> TokenStream {
    let d = spec.dof();
    let len = idx(d * d);
    let dof = idx(d);
    let body = matrix_body(&symbolic::mass_matrix(spec.links), d);
    quote! {
        /// `I(q)`: MODEL.md's table, each `cos(θ_i − θ_j)` from one `sin_cos` per angle.
        #[inline]
        fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
            let q = &q[..#dof];
            let out = &mut out[..#len];
            #body
        }
    }
}

/// `damping` and `stiffness`: the constant tridiagonal matrices.
pub fn joint_matrices(spec: &ModelSpec) -> TokenStream {
    let d = spec.dof();
    let len = idx(d * d);
    let c = matrix_body(&symbolic::damping(spec.links), d);
    let k = matrix_body(&symbolic::stiffness(spec.links), d);
    quote! {
        /// `C`: platform damper `c_m` and joint dampers.
        fn damping(&self, out: &mut [f64]) {
            let out = &mut out[..#len];
            out.fill(0.0);
            #c
        }

        /// `K`: platform spring `k_m` and joint springs.
        fn stiffness(&self, out: &mut [f64]) {
            let out = &mut out[..#len];
            out.fill(0.0);
            #k
        }
    }
}

/// `coriolis`, `gravity` and `drag`: the vector terms.
pub fn vector_terms(spec: &ModelSpec) -> TokenStream {
    let d = spec.dof();
    let dof = idx(d);
    let f = vector_body(&symbolic::coriolis(spec.links), d);
    let g = vector_body(&symbolic::gravity(spec.links), d);
    let t = vector_body(&symbolic::drag(spec.links), d);
    quote! {
        /// `F(q, q̇)`: centrifugal terms, each `sin(θ_i − θ_j)` shared by `F_i` and `F_j`.
        #[inline]
        fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
            let q = &q[..#dof];
            let qd = &qd[..#dof];
            let out = &mut out[..#dof];
            #f
        }

        /// `G(q)`: wet gravity, `G_i = α^w_i g l_i sin θ_i`.
        #[inline]
        fn gravity(&self, q: &[f64], out: &mut [f64]) {
            let q = &q[..#dof];
            let out = &mut out[..#dof];
            #g
        }

        /// Paper drag, Eq. 10.
        #[inline]
        fn drag(&self, qd: &[f64], out: &mut [f64]) {
            let qd = &qd[..#dof];
            let out = &mut out[..#dof];
            #t
        }
    }
}

/// `accelerations`: the articulated-body recursion of `DynamicCable`, unrolled.
///
/// Backward from the tip, the chain below node `P_{i−1}` pushes on it with
/// `A_i a_{i−1} + b_i` (`A` a symmetric 2×2 articulated inertia); forward from
/// the platform, `ÿ` and then each `θ̈_i`. O(n), with no solve.
pub fn accelerations(spec: &ModelSpec) -> TokenStream {
    let n = spec.links;
    let dof = idx(spec.dof());
    let mut body = TokenStream::new();
    for i in 1..=n {
        let (s, c, w, w2, jm) = link_idents(i);
        let (qi, qu, k) = (idx(i), idx(i - 1), idx(i - 1));
        body.extend(quote! {
            let (#s, #c) = q[#qi].sin_cos();
            let #w = qd[#qi];
            let #w2 = #w * #w;
        });
        body.extend(if i == 1 {
            quote! { let #jm = self.c.k[0] * q[1] + self.c.c[0] * qd[1]; }
        } else {
            quote! { let #jm = self.c.k[#k] * (q[#qi] - q[#qu]) + self.c.c[#k] * (qd[#qi] - qd[#qu]); }
        });
    }
    body.extend(quote! {
        let a_xx = self.c.m_c;
        let a_xd = 0.0;
        let a_dd = self.c.m_c;
        let b_x = 0.0;
        let b_d = 0.0;
    });
    for i in (1..=n).rev() {
        let (s, c, w, w2, jm) = link_idents(i);
        let (hx, hd, beta, inv_d) = step_idents(i);
        let k = idx(i - 1);
        let below = if i < n {
            let jm_below = format_ident!("jm{}", i + 1);
            quote! { + #jm_below }
        } else {
            TokenStream::new()
        };
        body.extend(quote! {
            let moment = -self.c.drag[#k] * #w * #w.abs() - self.c.gravity_l[#k] * #s - #jm #below;
            let an_x = a_xx * #c - a_xd * #s;
            let an_d = a_xd * #c - a_dd * #s;
            let ae_x = a_xx * #s + a_xd * #c;
            let ae_d = a_xd * #s + a_dd * #c;
            let l = self.c.l[#k];
            let half = self.c.m_l_half[#k];
            let #inv_d = 1.0 / (self.c.m_l2_third[#k] + l * l * (#c * an_x - #s * an_d));
            let #beta = moment - l * (#c * b_x - #s * b_d) + l * l * #w2 * (#c * ae_x - #s * ae_d);
            let #hx = half * #c + l * an_x;
            let #hd = -half * #s + l * an_d;
            let b_d = b_d + #hd * #beta * #inv_d - #w2 * (half * #c + l * ae_d);
            let a_dd = a_dd + self.c.m[#k] - #hd * #hd * #inv_d;
        });
        // The platform moves vertically only: it needs just the vertical parts.
        if i > 1 {
            body.extend(quote! {
                let b_x = b_x + #hx * #beta * #inv_d - #w2 * (half * #s + l * ae_x);
                let a_xx = a_xx + self.c.m[#k] - #hx * #hx * #inv_d;
                let a_xd = a_xd - #hx * #hd * #inv_d;
            });
        }
    }
    body.extend(quote! {
        let force = self.params.platform.forcing.force(t) - self.c.c_m * qd[0] - self.c.k_m * q[0];
        let ydd = (force - b_d) / (self.c.platform_mass + a_dd);
        qdd[0] = ydd;
        let acc_x = 0.0;
        let acc_d = ydd;
    });
    for i in 1..=n {
        let (s, c, _, w2, _) = link_idents(i);
        let (hx, hd, beta, inv_d) = step_idents(i);
        let (qi, k) = (idx(i), idx(i - 1));
        let thdd = format_ident!("thdd{}", i);
        body.extend(quote! {
            let #thdd = (#beta - (#hx * acc_x + #hd * acc_d)) * #inv_d;
            qdd[#qi] = #thdd;
        });
        if i < n {
            body.extend(quote! {
                let acc_x = acc_x + self.c.l[#k] * (#thdd * #c - #w2 * #s);
                let acc_d = acc_d - self.c.l[#k] * (#thdd * #s + #w2 * #c);
            });
        }
    }
    quote! {
        /// `q̈` from Eq. 9 by the articulated-body recursion: O(n), unrolled.
        #[inline]
        fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
            let q = &q[..#dof];
            let qd = &qd[..#dof];
            let qdd = &mut qdd[..#dof];
            #body
        }
    }
}

fn link_idents(
    i: usize,
) -> (
    proc_macro2::Ident,
    proc_macro2::Ident,
    proc_macro2::Ident,
    proc_macro2::Ident,
    proc_macro2::Ident,
) {
    (
        format_ident!("s{}", i),
        format_ident!("c{}", i),
        format_ident!("w{}", i),
        format_ident!("w{}sq", i),
        format_ident!("jm{}", i),
    )
}

fn step_idents(
    i: usize,
) -> (
    proc_macro2::Ident,
    proc_macro2::Ident,
    proc_macro2::Ident,
    proc_macro2::Ident,
) {
    (
        format_ident!("h{}_x", i),
        format_ident!("h{}_d", i),
        format_ident!("beta{}", i),
        format_ident!("inv_d{}", i),
    )
}

/// The struct, its constants and constructors.
pub fn model_struct(spec: &ModelSpec) -> TokenStream {
    let name = format_ident!("{}", spec.name);
    let n = idx(spec.links);
    let dof = idx(spec.dof());
    let end = end_tokens(spec.end);
    let doc = format!(
        " The cable model for {} links with a {} end, generated by `cable-codegen`: \
         unrolled, branch-free terms of Eq. 9 and an O(n) recursion for `q̈`.",
        spec.links,
        spec.end.name()
    );
    quote! {
        #[doc = #doc]
        #[derive(Debug, Clone)]
        pub struct #name {
            params: ::cable_runtime::CableParams,
            c: ::cable_runtime::FixedCoefficients<#n>,
        }

        impl #name {
            /// Number of links `n`.
            pub const LINKS: usize = #n;
            /// Degrees of freedom, `n + 1`.
            pub const DOF: usize = #dof;

            /// The model with the paper's parameters (MODEL.md) for this size and end.
            pub fn paper() -> Self {
                let params = ::cable_runtime::CableParams::paper(#n, #end);
                <Self as ::cable_runtime::CableModel>::new(&params)
                    .expect("the paper's parameters fit the model they were made for")
            }
        }

        #[automatically_derived]
        impl ::cable_runtime::CompiledCable for #name {
            const LINKS: usize = #n;
            const DOF: usize = #dof;
            const END: ::cable_runtime::End = #end;
        }
    }
}

/// `impl CableModel`: constructor, accessors and every term.
pub fn model_impl(spec: &ModelSpec) -> TokenStream {
    let name = format_ident!("{}", spec.name);
    let n = idx(spec.links);
    let dof = idx(spec.dof());
    let end = end_tokens(spec.end);
    let mass = mass_matrix(spec);
    let joints = joint_matrices(spec);
    let vectors = vector_terms(spec);
    let acc = accelerations(spec);
    quote! {
        #[automatically_derived]
        impl ::cable_runtime::CableModel for #name {
            fn new(params: &::cable_runtime::CableParams) -> ::core::result::Result<Self, ::cable_runtime::ParamError> {
                let c = ::cable_runtime::coefficients::for_compiled::<#n>(params, #end)?;
                ::core::result::Result::Ok(Self { params: params.clone(), c })
            }

            fn params(&self) -> &::cable_runtime::CableParams {
                &self.params
            }

            fn links(&self) -> usize {
                #n
            }

            fn dof(&self) -> usize {
                #dof
            }

            #mass
            #joints
            #vectors
            #acc
        }
    }
}

/// The whole model: struct and impls.
pub fn model(spec: &ModelSpec) -> TokenStream {
    let s = model_struct(spec);
    let i = model_impl(spec);
    quote! { #s #i }
}
