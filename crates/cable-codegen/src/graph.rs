//! Lowering of [`Expr`] into a hash-consed expression graph, so that common
//! subexpressions are shared, and emission of the graph as straight-line Rust.
//!
//! `sin θ_i` and `cos θ_i` become one `sin_cos` call per angle; `cos(θ_i − θ_j)` and
//! `sin(θ_i − θ_j)` are expanded into products of those and shared between the
//! entries that use them.

use std::collections::HashMap;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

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
    names: Vec<Option<String>>,
    index: HashMap<Node, Id>,
    outputs: Vec<(TokenStream, Id)>,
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
        self.names.push(None);
        self.index.insert(node, id);
        id
    }

    fn named(&mut self, node: Node, name: String) -> Id {
        let id = self.intern(node);
        self.names[id].get_or_insert(name);
        id
    }

    fn lower(&mut self, e: &Expr) -> Id {
        match e {
            Expr::Coef(c) => self.intern(Node::Coef(canonical(*c))),
            Expr::Sin(i) => self.named(Node::Sin(*i), format!("s{i}")),
            Expr::Cos(i) => self.named(Node::Cos(*i), format!("c{i}")),
            Expr::CosDiff(i, j) => {
                let (a, b) = ((*i).min(*j), (*i).max(*j));
                let cc = self.lower(&Expr::Mul(vec![Expr::Cos(a), Expr::Cos(b)]));
                let ss = self.lower(&Expr::Mul(vec![Expr::Sin(a), Expr::Sin(b)]));
                self.named(Node::Add(cc, ss), format!("cd{a}_{b}"))
            }
            Expr::SinDiff(i, j) if i > j => {
                let d = self.lower(&Expr::SinDiff(*j, *i));
                self.intern(Node::Neg(d))
            }
            Expr::SinDiff(i, j) => {
                let sc = self.lower(&Expr::Mul(vec![Expr::Sin(*i), Expr::Cos(*j)]));
                let cs = self.lower(&Expr::Mul(vec![Expr::Cos(*i), Expr::Sin(*j)]));
                self.named(Node::Sub(sc, cs), format!("sd{i}_{j}"))
            }
            Expr::RateSq(i) => {
                let w = self.intern(Node::Qd(*i));
                self.named(Node::Mul(w, w), format!("w{i}sq"))
            }
            Expr::RateAbs(i) => {
                let w = self.intern(Node::Qd(*i));
                let a = self.intern(Node::Abs(w));
                self.intern(Node::Mul(w, a))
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
                let mut acc = self.lower(&ts[0]);
                for t in &ts[1..] {
                    acc = match t {
                        Expr::Neg(x) => {
                            let x = self.lower(x);
                            self.intern(Node::Sub(acc, x))
                        }
                        _ => {
                            let x = self.lower(t);
                            self.intern(Node::Add(acc, x))
                        }
                    };
                }
                acc
            }
            Expr::Neg(x) => {
                let x = self.lower(x);
                self.intern(Node::Neg(x))
            }
        }
    }

    /// Adds `target = expr;` to the function body.
    pub fn assign(&mut self, target: TokenStream, e: &Expr) {
        let id = self.lower(e);
        self.outputs.push((target, id));
    }

    /// Adds `a = b = expr;` for a symmetric pair of matrix entries.
    pub fn assign_pair(&mut self, a: TokenStream, b: TokenStream, e: &Expr) {
        let id = self.lower(e);
        self.outputs.push((a, id));
        self.outputs.push((b, id));
    }

    /// The body: `sin_cos` per angle used, `let` for every shared node, then the
    /// assignments in the order they were added.
    pub fn emit(&self) -> TokenStream {
        let mut uses = vec![0usize; self.nodes.len()];
        for &(_, id) in &self.outputs {
            uses[id] += 1;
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
        let mut angles: Vec<usize> = self
            .nodes
            .iter()
            .enumerate()
            .filter(|&(id, _)| uses[id] > 0)
            .filter_map(|(_, n)| match n {
                Node::Sin(i) | Node::Cos(i) => Some(*i),
                _ => None,
            })
            .collect();
        angles.sort_unstable();
        angles.dedup();
        for i in angles {
            let (s, c) = (format_ident!("s{i}"), format_ident!("c{i}"));
            let at = idx(i);
            let (sin_used, cos_used) = (
                self.index.get(&Node::Sin(i)).is_some_and(|&id| uses[id] > 0),
                self.index.get(&Node::Cos(i)).is_some_and(|&id| uses[id] > 0),
            );
            body.extend(match (sin_used, cos_used) {
                (true, true) => quote! { let (#s, #c) = q[#at].sin_cos(); },
                (true, false) => quote! { let #s = q[#at].sin(); },
                _ => quote! { let #c = q[#at].cos(); },
            });
        }
        let mut temp = 0usize;
        let mut idents: Vec<Option<proc_macro2::Ident>> = vec![None; self.nodes.len()];
        for id in 0..self.nodes.len() {
            if uses[id] == 0 || !bound[id] {
                continue;
            }
            let ident = match &self.names[id] {
                Some(name) => format_ident!("{}", name),
                None => {
                    temp += 1;
                    format_ident!("t{}", temp)
                }
            };
            if !matches!(self.nodes[id], Node::Sin(_) | Node::Cos(_)) {
                let value = self.expr(id, &idents, false);
                body.extend(quote! { let #ident = #value; });
            }
            idents[id] = Some(ident);
        }
        for (target, id) in &self.outputs {
            let value = self.expr(*id, &idents, false);
            body.extend(quote! { #target = #value; });
        }
        body
    }

    /// The tokens of node `id`; `tight` asks for parentheses around a sum.
    fn expr(&self, id: Id, idents: &[Option<proc_macro2::Ident>], tight: bool) -> TokenStream {
        if let Some(ident) = &idents[id] {
            return quote! { #ident };
        }
        let e = |child: Id, tight: bool| self.expr(child, idents, tight);
        let sum = match self.nodes[id] {
            Node::Coef(c) => return coef_tokens(c),
            Node::Qd(i) => {
                let i = idx(i);
                return quote! { qd[#i] };
            }
            Node::Sin(i) => {
                let s = format_ident!("s{i}");
                return quote! { #s };
            }
            Node::Cos(i) => {
                let c = format_ident!("c{i}");
                return quote! { #c };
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
        if tight { quote! { (#sum) } } else { sum }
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
    }
}
