//! Lowering of [`Expr`] into a hash-consed expression graph, so that common
//! subexpressions are shared, and emission of the graph as straight-line Rust.
//!
//! `sin θ_i` and `cos θ_i` become one `sin_cos` call per angle; `cos(θ_i − θ_j)` and
//! `sin(θ_i − θ_j)` are expanded into products of those and shared between the
//! entries that use them.

use std::collections::HashMap;

use proc_macro2::TokenStream;
use quote::quote;

use crate::symbolic::{Coef, Expr};

type Id = usize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Node {
    Coef(Coef),
    Qd(usize),
    Sin(usize),
    Cos(usize),
    Mul(Id, Id),
    Add(Id, Id),
    Sub(Id, Id),
    Neg(Id),
    Abs(Id),
}

/// A graph of interned nodes; children always have smaller ids than parents.
#[derive(Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    /// Statements: each writes one value to one or more targets.
    outputs: Vec<(Vec<TokenStream>, Id)>,
}

impl Graph {
    /// An empty graph: one per emitted function, so sharing stays local.
    pub fn new() -> Self {
        Self::default()
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = self.nodes.len();
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    fn lower(&mut self, e: &Expr) -> Id {
        match e {
            Expr::Coef(c) => self.intern(Node::Coef(canonical(*c))),
            Expr::Sin(i) => self.intern(Node::Sin(*i)),
            Expr::Cos(i) => self.intern(Node::Cos(*i)),
            Expr::CosDiff(i, j) => {
                let (a, b) = ((*i).min(*j), (*i).max(*j));
                let cc = self.lower(&Expr::Mul(vec![Expr::Cos(a), Expr::Cos(b)]));
                let ss = self.lower(&Expr::Mul(vec![Expr::Sin(a), Expr::Sin(b)]));
                self.intern(Node::Add(cc, ss))
            }
            Expr::SinDiff(i, j) if i > j => {
                let d = self.lower(&Expr::SinDiff(*j, *i));
                self.intern(Node::Neg(d))
            }
            Expr::SinDiff(i, j) => {
                let sc = self.lower(&Expr::Mul(vec![Expr::Sin(*i), Expr::Cos(*j)]));
                let cs = self.lower(&Expr::Mul(vec![Expr::Cos(*i), Expr::Sin(*j)]));
                self.intern(Node::Sub(sc, cs))
            }
            Expr::RateSq(i) => {
                let w = self.intern(Node::Qd(*i));
                self.intern(Node::Mul(w, w))
            }
            Expr::RateAbs(i) => {
                let w = self.intern(Node::Qd(*i));
                let a = self.intern(Node::Abs(w));
                self.intern(Node::Mul(w, a))
            }
            Expr::Cos2(i) => {
                let cc = self.lower(&Expr::Mul(vec![Expr::Cos(*i), Expr::Cos(*i)]));
                let ss = self.lower(&Expr::Mul(vec![Expr::Sin(*i), Expr::Sin(*i)]));
                self.intern(Node::Sub(cc, ss))
            }
            Expr::Sin2(i) => {
                let sc = self.lower(&Expr::Mul(vec![Expr::Sin(*i), Expr::Cos(*i)]));
                self.intern(Node::Add(sc, sc))
            }
            Expr::CosSum(i, j) => {
                let (a, b) = ((*i).min(*j), (*i).max(*j));
                let cc = self.lower(&Expr::Mul(vec![Expr::Cos(a), Expr::Cos(b)]));
                let ss = self.lower(&Expr::Mul(vec![Expr::Sin(a), Expr::Sin(b)]));
                self.intern(Node::Sub(cc, ss))
            }
            Expr::SinSum(i, j) => {
                let (a, b) = ((*i).min(*j), (*i).max(*j));
                let sc = self.lower(&Expr::Mul(vec![Expr::Sin(a), Expr::Cos(b)]));
                let cs = self.lower(&Expr::Mul(vec![Expr::Cos(a), Expr::Sin(b)]));
                self.intern(Node::Add(sc, cs))
            }
            // A chain from the tip, so each P_k is one more term than P_{k+1}.
            Expr::SuffixCos2 { k, n } | Expr::SuffixSin2 { k, n } => {
                let cos = matches!(e, Expr::SuffixCos2 { .. });
                let i = k + 1;
                let double = if cos { Expr::Cos2(i) } else { Expr::Sin2(i) };
                let term = self.lower(&Expr::Mul(vec![Expr::Coef(Coef::Added(i)), double]));
                if i == *n {
                    term
                } else {
                    let below = if cos {
                        Expr::SuffixCos2 { k: i, n: *n }
                    } else {
                        Expr::SuffixSin2 { k: i, n: *n }
                    };
                    let below = self.lower(&below);
                    self.intern(Node::Add(below, term))
                }
            }
            Expr::Mul(fs) => {
                let mut acc = self.lower(&fs[0]);
                for f in &fs[1..] {
                    let f = self.lower(f);
                    acc = self.intern(Node::Mul(acc, f));
                }
                acc
            }
            Expr::Add(ts) => {
                let terms: Vec<(bool, Id)> = ts
                    .iter()
                    .map(|t| match t {
                        Expr::Neg(x) => (true, self.lower(x)),
                        _ => (false, self.lower(t)),
                    })
                    .collect();
                let (negative, id) = self.sum(terms);
                if negative {
                    self.intern(Node::Neg(id))
                } else {
                    id
                }
            }
            Expr::Neg(x) => {
                let x = self.lower(x);
                self.intern(Node::Neg(x))
            }
        }
    }

    /// Sums signed terms pairwise: the tree is log₂(n) deep, not n, which keeps
    /// rustc's recursion shallow for large `n` and rounds no worse than a chain.
    /// Returns `(negative, id)` with the sum equal to `±id`.
    fn sum(&mut self, mut terms: Vec<(bool, Id)>) -> (bool, Id) {
        while terms.len() > 1 {
            let mut next = Vec::with_capacity(terms.len().div_ceil(2));
            for pair in terms.chunks(2) {
                next.push(match *pair {
                    [(false, a), (false, b)] => (false, self.intern(Node::Add(a, b))),
                    [(false, a), (true, b)] => (false, self.intern(Node::Sub(a, b))),
                    [(true, a), (false, b)] => (false, self.intern(Node::Sub(b, a))),
                    [(true, a), (true, b)] => (true, self.intern(Node::Add(a, b))),
                    [single] => single,
                    _ => unreachable!("chunks of two"),
                });
            }
            terms = next;
        }
        terms[0]
    }

    /// Adds `target = expr;` to the function body.
    pub fn assign(&mut self, target: TokenStream, e: &Expr) {
        let id = self.lower(e);
        self.outputs.push((vec![target], id));
    }

    /// Adds `a = b = expr;` for a symmetric pair of matrix entries.
    pub fn assign_pair(&mut self, a: TokenStream, b: TokenStream, e: &Expr) {
        let id = self.lower(e);
        self.outputs.push((vec![a, b], id));
    }

    /// The body: `sin_cos` per angle used, `let` for every shared node, then the
    /// assignments in the order they were added.
    pub fn emit(&self) -> TokenStream {
        self.emit_body(true)
    }

    /// The same without the `sin_cos` calls: the caller has `s` and `c` in scope.
    pub fn emit_given_trig(&self) -> TokenStream {
        self.emit_body(false)
    }

    fn emit_body(&self, trig: bool) -> TokenStream {
        let mut uses = vec![0usize; self.nodes.len()];
        for (_, id) in &self.outputs {
            uses[*id] += 1;
        }
        for id in (0..self.nodes.len()).rev() {
            if uses[id] == 0 {
                continue;
            }
            match self.nodes[id] {
                Node::Mul(a, b) | Node::Add(a, b) | Node::Sub(a, b) => {
                    uses[a] += 1;
                    uses[b] += 1;
                }
                Node::Neg(a) | Node::Abs(a) => uses[a] += 1,
                _ => {}
            }
        }
        // A shared node gets a `let`; a negation only when what it negates is not
        // already a name (`-sd1_2` costs nothing to repeat).
        let mut bound = vec![false; self.nodes.len()];
        for id in 0..self.nodes.len() {
            bound[id] = match self.nodes[id] {
                Node::Sin(_) | Node::Cos(_) => true,
                Node::Coef(_) | Node::Qd(_) => false,
                Node::Neg(a) => uses[id] > 1 && !bound[a],
                _ => uses[id] > 1,
            };
        }
        let mut body = TokenStream::new();
        let used = |node: Node| self.index.get(&node).is_some_and(|&id| uses[id] > 0);
        let angles: Vec<usize> = (1..=self.max_angle())
            .filter(|&i| used(Node::Sin(i)) || used(Node::Cos(i)))
            .collect();
        // Arrays, not one `let` per value: thousands of nested `let` scopes
        // overflow rustc's stack when it writes debug info for large `n`.
        let len = idx(self.max_angle() + 1);
        // Without `trig`, `s` and `c` are the caller's.
        let angles = if trig { angles } else { Vec::new() };
        // Each coefficient field used, bound once.
        let mut fields: Vec<&str> = self
            .nodes
            .iter()
            .enumerate()
            .filter(|&(id, _)| uses[id] > 0)
            .filter_map(|(_, n)| match n {
                Node::Coef(c) => coef_field(*c).map(|(f, _)| f),
                _ => None,
            })
            .collect();
        fields.sort_unstable();
        fields.dedup();
        for f in fields {
            body.extend(coef_binding(f));
        }
        if angles.iter().any(|&i| used(Node::Sin(i))) {
            body.extend(quote! { let mut s = [0.0f64; #len]; });
        }
        if angles.iter().any(|&i| used(Node::Cos(i))) {
            body.extend(quote! { let mut c = [0.0f64; #len]; });
        }
        for i in angles {
            let at = idx(i);
            body.extend(match (used(Node::Sin(i)), used(Node::Cos(i))) {
                (true, true) => quote! { (s[#at], c[#at]) = q[#at].sin_cos(); },
                (true, false) => quote! { s[#at] = q[#at].sin(); },
                _ => quote! { c[#at] = q[#at].cos(); },
            });
        }
        let mut slots: Vec<Option<usize>> = vec![None; self.nodes.len()];
        let mut temps = TokenStream::new();
        let mut count = 0usize;
        for id in 0..self.nodes.len() {
            if uses[id] == 0 || !bound[id] || matches!(self.nodes[id], Node::Sin(_) | Node::Cos(_))
            {
                continue;
            }
            let value = self.expr(id, &slots, false);
            let at = idx(count);
            temps.extend(quote! { t[#at] = #value; });
            slots[id] = Some(count);
            count += 1;
        }
        if count > 0 {
            let len = idx(count);
            body.extend(quote! { let mut t = [0.0f64; #len]; #temps });
        }
        for (targets, id) in &self.outputs {
            let value = self.expr(*id, &slots, false);
            let first = &targets[0];
            body.extend(quote! { #first = #value; });
            // A symmetric entry copies its twin: no temporary, one evaluation.
            for other in &targets[1..] {
                body.extend(quote! { #other = #first; });
            }
        }
        body
    }

    fn max_angle(&self) -> usize {
        self.nodes
            .iter()
            .filter_map(|n| match n {
                Node::Sin(i) | Node::Cos(i) => Some(*i),
                _ => None,
            })
            .max()
            .unwrap_or(0)
    }

    /// The tokens of node `id`; `tight` asks for parentheses around a sum.
    fn expr(&self, id: Id, slots: &[Option<usize>], tight: bool) -> TokenStream {
        if let Some(slot) = slots[id] {
            let at = idx(slot);
            return quote! { t[#at] };
        }
        let e = |child: Id, tight: bool| self.expr(child, slots, tight);
        let sum = match self.nodes[id] {
            Node::Coef(c) => return coef_tokens(c),
            Node::Qd(i) => {
                let i = idx(i);
                return quote! { qd[#i] };
            }
            Node::Sin(i) => {
                let i = idx(i);
                return quote! { s[#i] };
            }
            Node::Cos(i) => {
                let i = idx(i);
                return quote! { c[#i] };
            }
            Node::Mul(a, b) => {
                let (a, b) = (e(a, true), e(b, true));
                return quote! { #a * #b };
            }
            Node::Neg(a) => {
                let a = e(a, true);
                return quote! { -#a };
            }
            Node::Abs(a) => {
                let a = e(a, true);
                return quote! { #a.abs() };
            }
            Node::Add(a, b) => {
                let (a, b) = (e(a, false), e(b, true));
                quote! { #a + #b }
            }
            Node::Sub(a, b) => {
                let (a, b) = (e(a, false), e(b, true));
                quote! { #a - #b }
            }
        };
        if tight {
            quote! { (#sum) }
        } else {
            sum
        }
    }
}

/// `α_max(i,j) l_i l_j` is symmetric: use the upper triangle's field.
fn canonical(c: Coef) -> Coef {
    match c {
        Coef::AlphaLL(i, j) if i > j => Coef::AlphaLL(j, i),
        other => other,
    }
}

/// An unsuffixed integer literal, for indices.
pub(crate) fn idx(i: usize) -> proc_macro2::Literal {
    proc_macro2::Literal::usize_unsuffixed(i)
}

/// The field of `self.c` holding a coefficient, and its index (0-based arrays;
/// `None` for a scalar). `Half` is a literal and has no field.
fn coef_field(c: Coef) -> Option<(&'static str, Option<usize>)> {
    let at = |i: usize| Some(i - 1);
    Some(match c {
        Coef::I00 => ("i00", None),
        Coef::AlphaL(i) => ("alpha_l", at(i)),
        Coef::Diag(i) => ("diag", at(i)),
        Coef::AlphaLL(..) => ("alpha_ll", None),
        Coef::GravityL(i) => ("gravity_l", at(i)),
        Coef::Drag(i) => ("drag", at(i)),
        Coef::Cm => ("c_m", None),
        Coef::Km => ("k_m", None),
        Coef::C(i) => ("damper", at(i)),
        Coef::K(i) => ("spring", at(i)),
        Coef::Half => return None,
        Coef::L(i) => ("l", at(i)),
        Coef::Added(i) => ("added", at(i)),
        Coef::AddedFrom(i) => ("added_from", at(i)),
        Coef::AddedI00 => ("added_i00", None),
        Coef::AddedDiag(i) => ("added_diag", at(i)),
    })
}

/// The local that a body binds to a coefficient field once, `p_<field>`:
/// reading `self.c.<field>[i]` thousands of times costs rustc's type checker
/// seconds at large `n` (each access goes through the generic struct).
fn coef_local(field: &str) -> proc_macro2::Ident {
    quote::format_ident!("p_{field}")
}

/// The `let` that binds a coefficient field for a body.
fn coef_binding(field: &str) -> TokenStream {
    let local = coef_local(field);
    let f = quote::format_ident!("{field}");
    match field {
        "alpha_ll" => quote! { let #local = &*self.coef.#f; },
        "i00" | "c_m" | "k_m" | "added_i00" => quote! { let #local = self.coef.#f; },
        _ => quote! { let #local = &self.coef.#f; },
    }
}

/// A coefficient's tokens, through its local.
fn coef_tokens(c: Coef) -> TokenStream {
    match (c, coef_field(c)) {
        (Coef::AlphaLL(i, j), _) => {
            let (i, j) = (idx(i - 1), idx(j - 1));
            quote! { p_alpha_ll[#i][#j] }
        }
        (_, None) => quote! { 0.5 },
        (_, Some((field, None))) => {
            let local = coef_local(field);
            quote! { #local }
        }
        (_, Some((field, Some(i)))) => {
            let (local, i) = (coef_local(field), idx(i));
            quote! { #local[#i] }
        }
    }
}

#[cfg(test)]
mod contract_tests {
    use super::*;
    use crate::emit::COEFFICIENT_FIELDS;

    #[test]
    fn every_field_the_graph_reads_is_in_the_contract() {
        let coefs = [
            Coef::I00,
            Coef::AlphaL(1),
            Coef::Diag(1),
            Coef::AlphaLL(1, 2),
            Coef::GravityL(1),
            Coef::Drag(1),
            Coef::Cm,
            Coef::Km,
            Coef::C(1),
            Coef::K(1),
            Coef::L(1),
            Coef::Added(1),
            Coef::AddedFrom(1),
            Coef::AddedI00,
            Coef::AddedDiag(1),
        ];
        for c in coefs {
            let (field, _) = coef_field(c).expect("a field");
            assert!(COEFFICIENT_FIELDS.contains(&field), "{field}");
        }
    }
}
