//! The generator's output: freshness of the checked-in models, no branches in
//! emitted functions, and snapshots of the equations and of the code.

use cable_codegen::{
    BLOCK_LINKS, EndKind, FULL_UNROLL_MAX, ModelSpec, Unroll, generate, generate_file,
    render_equations,
};
use proc_macro2::{TokenStream, TokenTree};

fn spec(n: usize, end: EndKind) -> ModelSpec {
    ModelSpec::new(n, end).unwrap()
}

/// Fails when regenerating would change a file made from the registry (the
/// checked-in models, their `mod.rs`, the CLI's compiled-in models), naming
/// the file and the command to run.
#[test]
fn files_made_from_the_registry_are_fresh() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let files = cable_codegen::registry::files().unwrap();
    assert!(
        files.len() >= 4,
        "the checked-in models, mod.rs and the CLI's list"
    );
    let stale: Vec<String> = files
        .iter()
        .filter(|f| {
            std::fs::read_to_string(format!("{root}/{}", f.path))
                .ok()
                .as_deref()
                != Some(f.text.as_str())
        })
        .map(|f| format!("{} is stale: run `{}`", f.path, f.command))
        .collect();
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}

fn keywords(tokens: TokenStream, found: &mut Vec<String>) {
    for t in tokens {
        match t {
            TokenTree::Ident(i) => {
                let s = i.to_string();
                if matches!(s.as_str(), "for" | "while" | "loop" | "if" | "match") {
                    found.push(s);
                }
            }
            TokenTree::Group(g) => keywords(g.stream(), found),
            _ => {}
        }
    }
}

/// The bodies of every `fn` in `tokens`, at any depth.
fn function_bodies(tokens: TokenStream, bodies: &mut Vec<(String, TokenStream)>) {
    let mut name: Option<String> = None;
    let mut after_fn = false;
    for t in tokens {
        match t {
            TokenTree::Ident(i) if i == "fn" => after_fn = true,
            TokenTree::Ident(i) if after_fn => {
                name = Some(i.to_string());
                after_fn = false;
            }
            TokenTree::Group(g) if g.delimiter() == proc_macro2::Delimiter::Brace => {
                match name.take() {
                    Some(f) => bodies.push((f, g.stream())),
                    None => function_bodies(g.stream(), bodies),
                }
            }
            _ => {}
        }
    }
}

/// Emitted functions are straight-line: no loops, no conditionals, with and
/// without ocean physics (whose drag law is picked at run time, in the runtime)
/// and the seabed (whose presence is the runtime's test too).
#[test]
fn emitted_functions_have_no_branches() {
    for n in [1, 2, 3, 7, 40] {
        for (end, ocean, seabed) in [
            (EndKind::Free, false, false),
            (EndKind::Fixed, false, false),
            (EndKind::Free, true, false),
            (EndKind::Fixed, true, false),
            (EndKind::Fixed, false, true),
            (EndKind::Free, true, true),
        ] {
            let mut bodies = Vec::new();
            let spec = spec(n, end).with_ocean(ocean).with_seabed(seabed);
            function_bodies(generate(&spec), &mut bodies);
            for (name, body) in &bodies {
                let mut found = Vec::new();
                keywords(body.clone(), &mut found);
                assert!(found.is_empty(), "n={n}: `{name}` contains {found:?}");
            }
            let names: Vec<&str> = bodies.iter().map(|(n, _)| n.as_str()).collect();
            for f in [
                "new",
                "mass_matrix",
                "coriolis",
                "accelerations",
                "gravity",
                "drag",
            ] {
                assert!(
                    names.contains(&f),
                    "n={n}: `{f}` not scanned; found {names:?}"
                );
            }
        }
    }
}

/// Past [`FULL_UNROLL_MAX`] links the recursion is a loop over blocks of
/// written-out links: two counted loops (the backward and the forward sweep)
/// and no other branch, in `accelerations` only, and code that no longer grows
/// with `n` (160 and 320 links leave the same remainder of 14 over blocks of 16).
#[test]
fn large_models_loop_over_blocks_of_links() {
    let tokens = |n: usize, unroll: Unroll| {
        let s = ModelSpec::with_dense(n, EndKind::Free, false)
            .unwrap()
            .with_unroll(unroll);
        let mut bodies = Vec::new();
        function_bodies(generate(&s), &mut bodies);
        bodies
    };
    let size = |body: &TokenStream| body.to_string().len();
    let accelerations = |bodies: &[(String, TokenStream)]| {
        bodies
            .iter()
            .find(|(f, _)| f == "accelerations")
            .map(|(_, b)| b.clone())
            .expect("accelerations")
    };
    assert_eq!(
        ModelSpec::with_dense(FULL_UNROLL_MAX, EndKind::Free, false)
            .unwrap()
            .recursion_block(),
        None
    );
    let mut sizes = Vec::new();
    for n in [160, 320] {
        assert_eq!(
            ModelSpec::with_dense(n, EndKind::Free, false)
                .unwrap()
                .recursion_block(),
            Some(BLOCK_LINKS)
        );
        let bodies = tokens(n, Unroll::Auto);
        for (name, body) in &bodies {
            let mut found = Vec::new();
            keywords(body.clone(), &mut found);
            let want: &[&str] = if name == "accelerations" {
                &["for", "for"]
            } else {
                &[]
            };
            assert_eq!(found, want, "n={n}: `{name}`");
        }
        sizes.push(size(&accelerations(&bodies)));
    }
    // The constants differ (block counts, the remainder's indices), not the statements.
    let (s160, s320) = (sizes[0] as f64, sizes[1] as f64);
    assert!((s320 / s160 - 1.0).abs() < 0.02, "{s160} → {s320}");
    let full = size(&accelerations(&tokens(320, Unroll::Full)));
    assert!(
        s320 * 8.0 < full as f64,
        "blocked {s320} against fully unrolled {full}"
    );
}

/// The scan itself can fail: a body with a loop is caught.
#[test]
fn branch_scan_catches_a_loop() {
    let mut found = Vec::new();
    keywords(
        quote::quote! { { let mut x = 0; for i in 0..3 { x += i; } } },
        &mut found,
    );
    assert_eq!(found, ["for"]);
}

#[test]
fn equations_snapshots() {
    for n in [2, 3, 4] {
        for end in [EndKind::Free, EndKind::Fixed] {
            insta::assert_snapshot!(
                format!("equations_{}_n{n}", end.name()),
                render_equations(&spec(n, end))
            );
        }
    }
}

/// The added mass's entries of `I(q)`, for review.
#[test]
fn ocean_equations_snapshot() {
    insta::assert_snapshot!(
        "equations_ocean_free_n3",
        render_equations(&spec(3, EndKind::Free).with_ocean(true))
    );
}

/// The ocean model's code, for review: added mass in the recursion, the drag
/// law and the added mass's velocity terms from the runtime.
#[test]
fn generated_ocean_code_snapshot() {
    insta::assert_snapshot!(
        "code_ocean_free_n2",
        generate_file(&spec(2, EndKind::Free).with_ocean(true)).unwrap()
    );
}

/// The seabed model's code, for review: the drag law from the runtime and
/// the contact's generalised forces added to it before the sweep.
#[test]
fn generated_seabed_code_snapshot() {
    insta::assert_snapshot!(
        "code_seabed_fixed_n2",
        generate_file(&spec(2, EndKind::Fixed).with_seabed(true)).unwrap()
    );
}

/// The seabed's term is named in the equations, only for a seabed model.
#[test]
fn seabed_equations_name_the_contact_term() {
    let term = "T += T^b(q, q̇)";
    let with = render_equations(&spec(3, EndKind::Fixed).with_seabed(true));
    assert!(with.contains(term), "{with}");
    assert!(!render_equations(&spec(3, EndKind::Fixed)).contains(term));
}

/// The 3D model's equations and code at n = 2, for review.
#[test]
fn spatial_snapshots() {
    let spec = ModelSpec::spatial(2).unwrap();
    insta::assert_snapshot!("equations_space_n2", render_equations(&spec));
    insta::assert_snapshot!("code_space_n2", generate_file(&spec).unwrap());
}

#[test]
fn generated_code_snapshot() {
    insta::assert_snapshot!(
        "code_free_n2",
        generate_file(&spec(2, EndKind::Free)).unwrap()
    );
}

/// docs/model.md's notation, entry by entry, with the lower link's α (misprint 2).
#[test]
fn equations_use_models_notation() {
    let text = render_equations(&spec(4, EndKind::Free));
    for line in [
        "I[1][3] = α3·l1·l3·cos(θ1 − θ3)",
        "I[0][2] = −α2·l2·sin(θ2)",
        "I[2][2] = (m2/3 + μ2)·l2²",
        "C[3][4] = −c4",
        "K[1][1] = k1 + k2",
        "G[4] = α^w4·g·l4·sin(θ4)",
        "T[2] = −γ2·l2²/4·θ̇2·|θ̇2|",
    ] {
        assert!(
            text.lines().any(|l| l == line),
            "missing `{line}` in\n{text}"
        );
    }
}

/// With ocean physics the paper's entries stay and the added mass's join them.
#[test]
fn ocean_equations_add_the_added_mass() {
    let text = render_equations(&spec(4, EndKind::Free).with_ocean(true));
    for line in [
        "I[0][0] = (M + m_c + Σ_k mk + B1/2) − ½·P0",
        "I[0][2] = −α2·l2·sin(θ2) − ½·l2·(B2·sin(θ2) + R2·cos(θ2) − P2·sin(θ2))",
        "I[1][3] = α3·l1·l3·cos(θ1 − θ3) + ½·l1·l3·(B3·cos(θ1 − θ3) + P3·cos(θ1 + θ3) + R3·sin(θ1 + θ3))",
        "I[4][4] = (m4/3 + μ4)·l4² + (B5/2 + m^a4/3)·l4²",
        "K[1][1] = k1 + k2",
    ] {
        assert!(
            text.lines().any(|l| l == line),
            "missing `{line}` in\n{text}"
        );
    }
}
