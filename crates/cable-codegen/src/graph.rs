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

/// The model's field holding a coefficient (`self.c`, 0-based arrays).
fn coef_tokens(c: Coef) -> TokenStream {
    let at = |i: usize| idx(i - 1);
    match c {
        Coef::I00 => quote! { self.c.i00 },
        Coef::AlphaL(i) => {
            let i = at(i);
            quote! { self.c.alpha_l[#i] }
        }
        Coef::Diag(i) => {
            let i = at(i);
            quote! { self.c.diag[#i] }
        }
        Coef::AlphaLL(i, j) => {
            let (i, j) = (at(i), at(j));
            quote! { self.c.alpha_ll[#i][#j] }
        }
        Coef::GravityL(i) => {
            let i = at(i);
            quote! { self.c.gravity_l[#i] }
        }
        Coef::Drag(i) => {
            let i = at(i);
            quote! { self.c.drag[#i] }
        }
        Coef::Cm => quote! { self.c.c_m },
        Coef::Km => quote! { self.c.k_m },
        Coef::C(i) => {
            let i = at(i);
            quote! { self.c.c[#i] }
        }
        Coef::K(i) => {
            let i = at(i);
            quote! { self.c.k[#i] }
        }
        Coef::Half => quote! { 0.5 },
        Coef::L(i) => {
            let i = at(i);
            quote! { self.c.l[#i] }
        }
        Coef::Added(i) => {
            let i = at(i);
            quote! { self.c.added[#i] }
        }
        Coef::AddedFrom(i) => {
            let i = at(i);
            quote! { self.c.added_from[#i] }
        }
        Coef::AddedI00 => quote! { self.c.added_i00 },
        Coef::AddedDiag(i) => {
            let i = at(i);
            quote! { self.c.added_diag[#i] }
        }
    }
}
