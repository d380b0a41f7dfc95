//! Emission: one small function per part of the model, each returning the tokens
//! of one method. The generated code names `::cable_runtime` only.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::graph::{Graph, idx};
use crate::spec::{EndKind, ModelSpec};
use crate::symbolic::{self, Term};

fn end_tokens(end: EndKind) -> TokenStream {
    match end {
        EndKind::Free => quote! { ::cable_runtime::__private::End::Free },
        EndKind::Fixed => quote! { ::cable_runtime::__private::End::Fixed },
    }
}

/// The statements that write a symmetric matrix term's entries into `out`;
/// without `trig`, `s` and `c` are given.
fn matrix_body(term: &Term, dof: usize, trig: bool) -> TokenStream {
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
    if trig { g.emit() } else { g.emit_given_trig() }
}

/// The statements that write a vector term into `out`, zero where it has no
/// entry (over `rows`); without `trig`, `s` and `c` are given.
fn vector_body(term: &Term, rows: std::ops::Range<usize>, trig: bool) -> TokenStream {
    let mut g = Graph::new();
    let mut zeros = TokenStream::new();
    for row in rows {
        let at = idx(row);
        match term.entries.iter().find(|e| e.row == row) {
            Some(e) => g.assign(quote! { out[#at] }, &e.expr),
            None => zeros.extend(quote! { out[#at] = 0.0; }),
        }
    }
    let body = if trig { g.emit() } else { g.emit_given_trig() };
    quote! { #zeros #body }
}

/// Entries of `I(q)` per helper function. rustc and LLVM cost more than
/// linearly in the size of a function body: at n = 80 the 3321 entries built
/// in 22 s as one body and in 13 s as bodies of 40 (measured before `F`
/// became O(n)).
const CHUNK_ENTRIES: usize = 40;

/// Splits `term`'s entries into runs of whole rows of about [`CHUNK_ENTRIES`].
fn chunks(term: &Term) -> Vec<Term> {
    let mut out: Vec<Term> = Vec::new();
    let mut row = usize::MAX;
    for e in &term.entries {
        let full = out.last().is_none_or(|t| t.entries.len() >= CHUNK_ENTRIES);
        if e.row != row && full {
            out.push(Term {
                symbol: term.symbol,
                title: term.title,
                entries: Vec::new(),
            });
        }
        row = e.row;
        out.last_mut().expect("a chunk").entries.push(e.clone());
    }
    out
}

/// A dense term's body: inline when it is small; otherwise the sines and
/// cosines once, then one `#[inline(never)]` helper per chunk of rows, whose
/// items are returned second (for the model's inherent impl).
fn split_body(
    spec: &ModelSpec,
    term: &Term,
    method: &str,
    body: impl Fn(&Term, bool) -> TokenStream,
) -> (TokenStream, TokenStream) {
    let parts = chunks(term);
    if parts.len() <= 1 {
        return (body(term, true), TokenStream::new());
    }
    let dof = idx(spec.dof());
    let mut calls = quote! {
        let mut s = [0.0f64; #dof];
        let mut c = [0.0f64; #dof];
    };
    for i in 1..=spec.links {
        let at = idx(i);
        calls.extend(quote! { (s[#at], c[#at]) = q[#at].sin_cos(); });
    }
    let mut helpers = TokenStream::new();
    for (k, part) in parts.iter().enumerate() {
        let f = format_ident!("{method}_part{k}");
        let inner = body(part, false);
        let doc = format!(
            " Rows {}..={} of `{method}`.",
            part.entries[0].row,
            part.entries.last().map_or(0, |e| e.row)
        );
        calls.extend(quote! { self.#f(&s, &c, out); });
        helpers.extend(quote! {
            #[doc = #doc]
            #[inline(never)]
            fn #f(&self, s: &[f64; #dof], c: &[f64; #dof], out: &mut [f64]) {
                let _ = (s, c);
                #inner
            }
        });
    }
    (calls, helpers)
}

/// `mass_matrix`: every entry of `I(q)`; and its helpers, if split.
pub fn mass_matrix(spec: &ModelSpec) -> (TokenStream, TokenStream) {
    let d = spec.dof();
    let len = idx(d * d);
    let dof = idx(d);
    let term = symbolic::mass_matrix(spec.links, spec.ocean);
    let (body, helpers) = split_body(spec, &term, "mass_matrix", |t, trig| {
        let inner = matrix_body(t, d, trig);
        if trig {
            inner
        } else {
            quote! { let out = &mut out[..#len]; #inner }
        }
    });
    (
        quote! {
            /// `I(q)`: docs/model.md's table, each `cos(θ_i − θ_j)` from one `sin_cos` per angle.
            fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
                let q = &q[..#dof];
                let out = &mut out[..#len];
                #body
            }
        },
        helpers,
    )
}

/// `damping` and `stiffness`: the constant tridiagonal matrices.
pub fn joint_matrices(spec: &ModelSpec) -> TokenStream {
    let d = spec.dof();
    let len = idx(d * d);
    let c = matrix_body(&symbolic::damping(spec.links), d, true);
    let k = matrix_body(&symbolic::stiffness(spec.links), d, true);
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

/// docs/model.md's `F` in O(n) straight-line code. With `sin(θ_i − θ_j) = s_i c_j − c_i s_j`
/// and `α_max(i,j)` the lower link's `α`,
/// `F_i = l_i [s_i (α_i A_i + B_i) − c_i (α_i C_i + D_i)]`, where
/// `A_i = Σ_{j<i} l_j c_j θ̇_j²`, `C_i = Σ_{j<i} l_j s_j θ̇_j²` (prefix sums),
/// `B_i = Σ_{j>i} α_j l_j c_j θ̇_j²`, `D_i = Σ_{j>i} α_j l_j s_j θ̇_j²` (suffix sums),
/// and `F_0 = −B_0`. The n² terms of the table become 4n sums: the source, the
/// build and the evaluation are all linear in `n`.
fn coriolis_linear(spec: &ModelSpec) -> TokenStream {
    let n = spec.links;
    let dof = idx(spec.dof());
    let mut body = quote! {
        let p_l = &self.coef.l;
        let p_alpha_l = &self.coef.alpha_l;
        let p_alpha = &self.coef.alpha;
        let mut s = [0.0f64; #dof];
        let mut c = [0.0f64; #dof];
        let mut uc = [0.0f64; #dof];
        let mut us = [0.0f64; #dof];
        let mut vc = [0.0f64; #dof];
        let mut vs = [0.0f64; #dof];
        let mut w2;
    };
    for j in 1..=n {
        let (at, k) = (idx(j), idx(j - 1));
        body.extend(quote! {
            (s[#at], c[#at]) = q[#at].sin_cos();
            w2 = qd[#at] * qd[#at];
            uc[#at] = p_l[#k] * w2 * c[#at];
            us[#at] = p_l[#k] * w2 * s[#at];
            vc[#at] = p_alpha_l[#k] * w2 * c[#at];
            vs[#at] = p_alpha_l[#k] * w2 * s[#at];
        });
    }
    // Prefix sums A, C (over j < i) and suffix sums B, D (over j > i).
    body.extend(quote! {
        let mut pa = [0.0f64; #dof];
        let mut pc = [0.0f64; #dof];
        let mut sb = [0.0f64; #dof];
        let mut sd = [0.0f64; #dof];
    });
    for i in 2..=n {
        let (at, before) = (idx(i), idx(i - 1));
        body.extend(quote! {
            pa[#at] = pa[#before] + uc[#before];
            pc[#at] = pc[#before] + us[#before];
        });
    }
    for i in (0..n).rev() {
        let (at, after) = (idx(i), idx(i + 1));
        body.extend(quote! {
            sb[#at] = sb[#after] + vc[#after];
            sd[#at] = sd[#after] + vs[#after];
        });
    }
    body.extend(quote! { out[0] = -sb[0]; });
    for i in 1..=n {
        let (at, k) = (idx(i), idx(i - 1));
        body.extend(quote! {
            out[#at] = p_l[#k]
                * (s[#at] * (p_alpha[#k] * pa[#at] + sb[#at])
                    - c[#at] * (p_alpha[#k] * pc[#at] + sd[#at]));
        });
    }
    body
}

/// `coriolis`, `gravity` and `drag`: the vector terms.
pub fn vector_terms(spec: &ModelSpec) -> TokenStream {
    let d = spec.dof();
    let dof = idx(d);
    let coriolis = if spec.dense {
        let f = coriolis_linear(spec);
        let added = if spec.ocean {
            quote! {
                let mut sa = [0.0f64; #dof];
                let mut ca = [0.0f64; #dof];
                ::cable_runtime::__private::trig::sin_cos_slice(&q[1..], &mut sa[1..], &mut ca[1..]);
                self.hydro.added_mass_coriolis(&sa, &ca, qd, out);
            }
        } else {
            TokenStream::new()
        };
        quote! {
            /// `F(q, q̇)`: docs/model.md's centrifugal terms in O(n), through prefix and
            /// suffix sums (see `coriolis_linear` in the generator).
            fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
                let q = &q[..#dof];
                let qd = &qd[..#dof];
                let out = &mut out[..#dof];
                #f
                #added
            }
        }
    } else {
        quote! {
            /// `F(q, q̇)` from `DynamicCable`'s loops (`dense = false`).
            fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
                ::cable_runtime::__private::CableModel::coriolis(&self.dynamic, q, qd, out)
            }
        }
    };
    let g = vector_body(&symbolic::gravity(spec.links), 0..d, true);
    let drag = if spec.ocean {
        quote! {
            /// The drag law chosen at run time: Morison drag in a current, or Eq. 10.
            fn drag(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
                let mut s = [0.0f64; #dof];
                let mut c = [0.0f64; #dof];
                ::cable_runtime::__private::trig::sin_cos_slice(&q[1..#dof], &mut s[1..], &mut c[1..]);
                self.hydro.drag(q[0], &s, &c, qd, out);
            }
        }
    } else {
        let t = vector_body(&symbolic::drag(spec.links), 0..d, true);
        quote! {
            /// Paper drag, Eq. 10.
            #[inline]
            fn drag(&self, _q: &[f64], qd: &[f64], out: &mut [f64]) {
                let qd = &qd[..#dof];
                let out = &mut out[..#dof];
                #t
            }
        }
    };
    let tokens = quote! {
        #coriolis

        /// `G(q)`: wet gravity, `G_i = α^w_i g l_i sin θ_i`.
        #[inline]
        fn gravity(&self, q: &[f64], out: &mut [f64]) {
            let q = &q[..#dof];
            let out = &mut out[..#dof];
            #g
        }

        #drag
    };
    tokens
}

/// `accelerations`: the articulated-body recursion of `DynamicCable`, unrolled,
/// operation for operation in the same order, so the two agree to the last bit.
///
/// Backward from the tip, the chain below node `P_{i−1}` pushes on it with
/// `A_i a_{i−1} + b_i` (`A` a symmetric 2×2 articulated inertia); forward from
/// the platform, `ÿ` and then each `θ̈_i`. O(n), with no solve. `D_i` is formed
/// from `A` with coefficients computed off the critical path of the chain.
/// Values live in arrays and reassigned locals, not one `let` each (see `Graph::emit`).
/// Where one link's statements find their indices: literals when the recursion
/// is unrolled link by link, `o + j` for link `j` of a block of the loop.
#[derive(Clone, Copy)]
enum At {
    Link(usize),
    InBlock(usize),
}

impl At {
    /// Link `i`'s index into the dof arrays (`q`, `s`, ...) and `i - 1`, its
    /// index into the coefficients (and the joint's upper neighbour in `q`);
    /// used only inside `[...]`, so never parenthesised.
    fn indices(self) -> (TokenStream, TokenStream) {
        match self {
            At::Link(i) => {
                let (qi, k) = (idx(i), idx(i - 1));
                (quote! { #qi }, quote! { #k })
            }
            At::InBlock(j) => {
                // `o + j` and `o + j - 1`, without `o + 0` (clippy's identity_op).
                let offset = |j: usize| match j {
                    0 => quote! { o - 1 },
                    1 => quote! { o },
                    j => {
                        let j = idx(j - 1);
                        quote! { o + #j }
                    }
                };
                (offset(j + 1), offset(j))
            }
        }
    }
}

/// The backward sweep's statements for one link: its articulated inertia and
/// bias, folded into the running `a_*`, `b_*` of everything below it. Link 1
/// (`top`) hangs from the platform, which moves vertically only. With `tq`
/// the applied couple is `tq[i]` (drag, added mass and contact, summed before
/// the sweep); otherwise the paper's drag, in line.
fn backward_link(at: At, top: bool, ocean: bool, tq: bool) -> TokenStream {
    let (qi, k) = at.indices();
    let joint = if top {
        quote! { jm = self.coef.spring[0] * q[1] + self.coef.damper[0] * qd[1]; }
    } else {
        quote! { jm = self.coef.spring[#k] * (q[#qi] - q[#k]) + self.coef.damper[#k] * (qd[#qi] - qd[#k]); }
    };
    // With ocean physics the link's inertia is the tensor m I + m^a n nᵀ.
    let applied = if tq {
        quote! { tq[#qi] }
    } else {
        quote! { -self.coef.drag[#k] * qd[#qi] * qd[#qi].abs() }
    };
    let (normal, link_dd, link_xx, link_xd) = if ocean {
        (
            quote! { half_n },
            quote! { (self.coef.m[#k] + ma * (s[#qi] * s[#qi])) },
            quote! { (self.coef.m[#k] + ma * (c[#qi] * c[#qi])) },
            quote! { a_xd = (a_xd - ma * (c[#qi] * s[#qi])) - h_x[#qi] * h_d[#qi] * inv_d[#qi]; },
        )
    } else {
        (
            quote! { half },
            quote! { self.coef.m[#k] },
            quote! { self.coef.m[#k] },
            quote! { a_xd -= h_x[#qi] * h_d[#qi] * inv_d[#qi]; },
        )
    };
    let mut body = TokenStream::new();
    if ocean {
        body.extend(quote! {
            half_n = self.coef.inertia_l_half[#k];
            ma = self.coef.added[#k];
        });
    }
    body.extend(quote! {
        l = self.coef.l[#k];
        half = self.coef.m_l_half[#k];
        w2 = qd[#qi] * qd[#qi];
        #joint
        d = (self.coef.m_l2_third[#k] + a_xx * (l * l * (c[#qi] * c[#qi])))
            + (a_xd * (-2.0 * l * l * (c[#qi] * s[#qi])) + a_dd * (l * l * (s[#qi] * s[#qi])));
        inv_d[#qi] = 1.0 / d;
        an_x = a_xx * c[#qi] - a_xd * s[#qi];
        an_d = a_xd * c[#qi] - a_dd * s[#qi];
        ae_x = a_xx * s[#qi] + a_xd * c[#qi];
        ae_d = a_xd * s[#qi] + a_dd * c[#qi];
        h_x[#qi] = #normal * c[#qi] + l * an_x;
        h_d[#qi] = -#normal * s[#qi] + l * an_d;
        beta[#qi] = #applied - self.coef.gravity_l[#k] * s[#qi]
            - jm + jm_below
            - l * (c[#qi] * b_x - s[#qi] * b_d)
            + l * l * w2 * (c[#qi] * ae_x - s[#qi] * ae_d);
        b_d += h_d[#qi] * beta[#qi] * inv_d[#qi] - w2 * (half * c[#qi] + l * ae_d);
        a_dd = (a_dd + #link_dd) - h_d[#qi] * h_d[#qi] * inv_d[#qi];
    });
    if !top {
        body.extend(quote! {
            jm_below = jm;
            b_x += h_x[#qi] * beta[#qi] * inv_d[#qi] - w2 * (half * s[#qi] + l * ae_x);
            a_xx = (a_xx + #link_xx) - h_x[#qi] * h_x[#qi] * inv_d[#qi];
            #link_xd
        });
    }
    body
}

/// The forward sweep's statements for one link: its `θ̈` from the acceleration
/// of its upper end, then (unless it is the last link) that of its lower end.
fn forward_link(at: At, last: bool) -> TokenStream {
    let (qi, k) = at.indices();
    let mut body = quote! {
        thdd = (beta[#qi] - (h_x[#qi] * acc_x + h_d[#qi] * acc_d)) * inv_d[#qi];
        qdd[#qi] = thdd;
    };
    if !last {
        body.extend(quote! {
            w2 = qd[#qi] * qd[#qi];
            acc_x += self.coef.l[#k] * (thdd * c[#qi] - w2 * s[#qi]);
            acc_d -= self.coef.l[#k] * (thdd * s[#qi] + w2 * c[#qi]);
        });
    }
    body
}

/// How many blocks of `b` links the recursion loops over: links 2 to
/// `1 + blocks·b`. Link 1 (it hangs from the platform) and link `n` (it ends
/// the forward sweep) stay unrolled outside, with the remainder.
fn loop_blocks(n: usize, b: Option<usize>) -> usize {
    match b {
        Some(b) => n.saturating_sub(2) / b,
        None => 0,
    }
}

pub fn accelerations(spec: &ModelSpec) -> TokenStream {
    let n = spec.links;
    let ocean = spec.ocean;
    // The applied generalised forces in an array, summed before the sweep.
    let tq = spec.ocean || spec.seabed;
    let dof = idx(spec.dof());
    let block = spec.recursion_block();
    let blocks = loop_blocks(n, block);
    let b = block.unwrap_or(0);
    let first = 2;
    // The per-link arrays live in the thread's scratch (not zeroed: every
    // entry is written before it is read), as fixed-size arrays.
    let mut names = vec![
        format_ident!("s"),
        format_ident!("c"),
        format_ident!("h_x"),
        format_ident!("h_d"),
        format_ident!("beta"),
        format_ident!("inv_d"),
    ];
    if tq {
        names.push(format_ident!("tq"));
    }
    let arrays = names.len();
    // The contact's suffix sums, 2 n values, after the arrays.
    let (bed_len, bed_buf) = if spec.seabed {
        (2 * n, quote! { scratch })
    } else {
        (0, quote! { _ })
    };
    let last = names.pop();
    let mut body = quote! {
        #(let (#names, scratch) = scratch.split_first_chunk_mut::<#dof>().expect("n + 1 values per array");)*
        let (#last, #bed_buf) = scratch.split_first_chunk_mut::<#dof>().expect("n + 1 values per array");
        let mut a_xx = self.coef.m_c;
        let mut a_xd = 0.0;
        let mut a_dd = self.coef.m_c;
        let mut b_x = 0.0;
        let mut b_d = 0.0;
        let mut jm_below = 0.0;
        let (mut l, mut half, mut w2, mut jm, mut d, mut an_x, mut an_d, mut ae_x, mut ae_d);
    };
    // Every angle's sine and cosine first, in one batch (a vectorised kernel
    // within 1 ulp of libm): a call inside the chain would spill its live values.
    body.extend(
        quote! { ::cable_runtime::__private::trig::sin_cos_slice(&q[1..], &mut s[1..], &mut c[1..]); },
    );
    if ocean {
        body.extend(quote! { let (mut half_n, mut ma); });
    }
    if tq {
        // Drag and the added mass's velocity terms, as generalised forces.
        body.extend(quote! { self.hydro.applied(q[0], s, c, qd, tq); });
    }
    if spec.seabed {
        // The contact forces at the nodes (none without a seabed), mapped by
        // virtual work in one sweep: `DynamicCable`'s own call, in its place.
        let len = idx(bed_len);
        body.extend(quote! {
            let (buf, _) = scratch.split_first_chunk_mut::<#len>().expect("2 n values for the contact");
            let contact_power = ::cable_runtime::__private::add_seabed_forces(&self.params, q, qd, s, c, buf, tq);
        });
    }
    let looped = first..first + blocks * b;
    for i in (looped.end..=n).rev() {
        body.extend(backward_link(At::Link(i), i == 1, ocean, tq));
    }
    if blocks > 0 {
        let links = (0..b)
            .rev()
            .map(|j| backward_link(At::InBlock(j), false, ocean, tq));
        let (first, blocks, b) = (idx(first), idx(blocks), idx(b));
        body.extend(quote! {
            for block in (0..#blocks).rev() {
                let o = #first + block * #b;
                #(#links)*
            }
        });
    }
    for i in (1..looped.start).rev() {
        body.extend(backward_link(At::Link(i), i == 1, ocean, tq));
    }
    let forcing = if tq {
        quote! { (self.params.platform.forcing.force(t) + tq[0]) }
    } else {
        quote! { self.params.platform.forcing.force(t) }
    };
    body.extend(quote! {
        let force = #forcing - self.coef.c_m * qd[0] - self.coef.k_m * q[0];
        qdd[0] = self.params.platform.heave_acceleration(t, force, b_d, a_dd);
        let mut acc_x = 0.0;
        let mut acc_d = qdd[0];
        let mut thdd;
    });
    for i in 1..looped.start {
        body.extend(forward_link(At::Link(i), i == n));
    }
    if blocks > 0 {
        let links = (0..b).map(|j| forward_link(At::InBlock(j), false));
        let (first, blocks, b) = (idx(first), idx(blocks), idx(b));
        body.extend(quote! {
            for block in 0..#blocks {
                let o = #first + block * #b;
                #(#links)*
            }
        });
    }
    for i in looped.end..=n {
        body.extend(forward_link(At::Link(i), i == n));
    }
    let doc = match block {
        None => quote! {
            /// `q̈` from Eq. 9 by the articulated-body recursion: O(n), unrolled.
        },
        Some(b) => {
            let doc = format!(
                " `q̈` from Eq. 9 by the articulated-body recursion: O(n), unrolled {b} links \
                 at a time in a loop, so that the code stays in the instruction caches."
            );
            quote! { #[doc = #doc] }
        }
    };
    // Fixed-size arrays: every index, the loop's too, is checked at compile time.
    let scratch_len = idx(arrays * spec.dof() + bed_len);
    let slices = quote! {
        let q: &[f64; #dof] = q[..#dof].try_into().expect("q has n + 1 entries");
        let qd: &[f64; #dof] = qd[..#dof].try_into().expect("q̇ has n + 1 entries");
        let qdd: &mut [f64; #dof] = (&mut qdd[..#dof]).try_into().expect("q̈ has n + 1 entries");
    };
    if spec.seabed {
        // One body, which also hands back the contact's power from its pass
        // over the nodes, for a run's dissipated work.
        return quote! {
            #doc
            fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
                self.accelerations_and_contact_power(t, q, qd, qdd);
            }

            /// Not `#[inline]`: its MIR would be encoded into the crate's metadata and
            /// built again by every caller, which for large `n` costs seconds.
            fn accelerations_and_contact_power(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> f64 {
                #slices
                ::cable_runtime::__private::scratch::with(#scratch_len, |scratch| {
                    #body
                    contact_power
                })
            }
        };
    }
    quote! {
        #doc
        /// Not `#[inline]`: its MIR would be encoded into the crate's metadata and
        /// built again by every caller, which for large `n` costs seconds.
        fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
            #slices
            ::cable_runtime::__private::scratch::with(#scratch_len, |scratch| {
                #body
            });
        }
    }
}

/// The struct, its constants and constructors.
pub fn model_struct(spec: &ModelSpec) -> TokenStream {
    let name = format_ident!("{}", spec.name);
    let n = idx(spec.links);
    let dof = idx(spec.dof());
    let end = end_tokens(spec.end);
    let contract = contract(&n);
    let doc = format!(
        " The cable model for {} links with a {} end, generated by `cable-codegen`: \
         unrolled, branch-free terms of Eq. 9 and an O(n) recursion for `q̈`{}.",
        spec.links,
        spec.end.name(),
        match (spec.ocean, spec.seabed) {
            (true, false) => {
                "; with added mass, and the drag law (Morison in a current, or the paper's) \
                 chosen at run time"
            }
            (true, true) => {
                "; with added mass, the drag law (Morison in a current, or the paper's) \
                 chosen at run time, and the seabed's contact when the parameters have one"
            }
            (false, true) => {
                "; with the seabed's contact when the parameters have one, and the paper's \
                 drag through the runtime's drag law"
            }
            (false, false) => "",
        }
    );
    let mut loops = if spec.dense {
        TokenStream::new()
    } else {
        quote! {
            /// `I(q)` and `F(q, q̇)` by loops: `dense = false` keeps the source O(n).
            dynamic: ::cable_runtime::__private::DynamicCable,
        }
    };
    if spec.ocean || spec.seabed {
        loops.extend(quote! {
            /// Drag law, current and the added mass's velocity terms, in O(n).
            hydro: ::cable_runtime::__private::Hydrodynamics,
        });
    }
    quote! {
        #[doc = #doc]
        #[derive(Debug, Clone)]
        pub struct #name {
            params: ::cable_runtime::__private::CableParams,
            coef: ::cable_runtime::__private::FixedCoefficients<#n>,
            #loops
        }

        impl #name {
            /// Number of links `n`.
            pub const LINKS: usize = #n;
            /// Degrees of freedom, `n + 1`.
            pub const DOF: usize = #dof;

            /// The model with the paper's parameters (docs/model.md) for this size and end.
            pub fn paper() -> Self {
                let params = ::cable_runtime::__private::CableParams::paper(#n, #end);
                <Self as ::cable_runtime::__private::CableModel>::new(&params)
                    .expect("the paper's parameters fit the model they were made for")
            }
        }

        #[automatically_derived]
        impl ::cable_runtime::__private::CompiledCable for #name {
            const LINKS: usize = #n;
            const DOF: usize = #dof;
            const END: ::cable_runtime::__private::End = #end;
        }

        #contract
    }
}

/// Every field of the runtime's `FixedCoefficients`, which the emitted code
/// reads: the contract between generator and runtime.
pub(crate) const COEFFICIENT_FIELDS: &[&str] = &[
    "i00",
    "alpha",
    "alpha_l",
    "diag",
    "alpha_ll",
    "gravity_l",
    "drag",
    "l",
    "spring",
    "damper",
    "m_l_half",
    "inertia_l_half",
    "m_l2_third",
    "added",
    "added_from",
    "added_diag",
    "added_i00",
    "m",
    "platform_mass",
    "k_m",
    "c_m",
    "m_c",
];

/// An exhaustive pattern over `FixedCoefficients`' fields: a field added or
/// removed on either side of the contract is a compile error in every
/// generated model, the checked-in ones in the runtime included.
fn contract(n: &proc_macro2::Literal) -> TokenStream {
    let fields = COEFFICIENT_FIELDS.iter().map(|f| format_ident!("{f}"));
    quote! {
        const _: fn(&::cable_runtime::__private::FixedCoefficients<#n>) = |c| {
            let ::cable_runtime::__private::FixedCoefficients { #(#fields: _),* } = c;
        };
    }
}

/// `impl CableModel`: constructor, accessors and every term.
pub fn model_impl(spec: &ModelSpec) -> TokenStream {
    let name = format_ident!("{}", spec.name);
    let n = idx(spec.links);
    let dof = idx(spec.dof());
    let end = end_tokens(spec.end);
    let ((mass, mass_helpers), mut dynamic) = if spec.dense {
        (mass_matrix(spec), TokenStream::new())
    } else {
        (
            (
                quote! {
                    /// `I(q)` from `DynamicCable`'s loops (`dense = false`).
                    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
                        ::cable_runtime::__private::CableModel::mass_matrix(&self.dynamic, q, out)
                    }
                },
                TokenStream::new(),
            ),
            quote! { dynamic: <::cable_runtime::__private::DynamicCable as ::cable_runtime::__private::CableModel>::new(params)?, },
        )
    };
    if spec.ocean || spec.seabed {
        dynamic.extend(quote! { hydro: ::cable_runtime::__private::Hydrodynamics::new(params), });
    }
    let (ocean, seabed) = (spec.ocean, spec.seabed);
    let joints = joint_matrices(spec);
    let vectors = vector_terms(spec);
    let helpers = if mass_helpers.is_empty() {
        TokenStream::new()
    } else {
        quote! {
            /// `I(q)` in parts, so that each function body stays small enough
            /// for LLVM to build quickly.
            impl #name {
                #mass_helpers
            }
        }
    };
    let acc = accelerations(spec);
    quote! {
        #helpers

        #[automatically_derived]
        impl ::cable_runtime::__private::CableModel for #name {
            fn new(params: &::cable_runtime::__private::CableParams) -> ::core::result::Result<Self, ::cable_runtime::__private::ParamError> {
                let c = ::cable_runtime::__private::for_compiled::<#n>(params, #end, #ocean, #seabed)?;
                ::core::result::Result::Ok(Self { params: params.clone(), coef: c, #dynamic })
            }

            fn params(&self) -> &::cable_runtime::__private::CableParams {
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
