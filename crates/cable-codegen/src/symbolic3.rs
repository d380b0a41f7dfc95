//! docs/model3d.md's equations for a fixed `n`, link by link, as text for
//! people and snapshots: what `accelerations` computes, in the order it
//! computes it.

use std::fmt::Write;

/// The 3D model's equations for `spec.links` links.
pub fn render_equations(spec: &crate::ModelSpec) -> String {
    let n = spec.links;
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(
        w,
        "# {}: the cable in space, {n} links, q = [P0, e1..e{n}] ({} numbers), q̇ = [Ṗ0, ė1..ė{n}]",
        spec.name,
        3 * (n + 1)
    );
    let _ = writeln!(
        w,
        "# e_i unit (normalised), ė_i ⟂ e_i (projected); ω_i = e_i × ė_i; e_0 = (0, 0, −1), ω_0 = 0"
    );
    let _ = writeln!(
        w,
        "# P_i = P_(i−1) + l_i e_i,  G_i = P_(i−1) + (l_i/2) e_i,  v_Gi = v_P(i−1) + (l_i/2) ė_i"
    );
    let _ = writeln!(w, "\n## Applied forces, from the platform down");
    for i in 1..=n {
        let _ = writeln!(
            w,
            "φ{i} = atan2(|e{p} × e{i}|, e{p}·e{i});  spring couple τs{i} = −k{i}·φ{i}·(e{p} × e{i})/|e{p} × e{i}|;  damper τd{i} = −c{i}·(ω{i} − ω{p})",
            p = i - 1
        );
        let below = if i < n {
            format!(" − τs{} − τd{}", i + 1, i + 1)
        } else {
            String::new()
        };
        let _ = writeln!(
            w,
            "τ{i} = τs{i} + τd{i}{below} − γ{i}·(l{i}²/4)·|ω{i}|·ω{i} − m^a{i}·(e{i}·v_G{i})·(e{i} × v_G{i})"
        );
        let _ = writeln!(
            w,
            "F{i} = −w{i}·g·ẑ + D{i}(v_G{i} − U(−z_G{i})·û, e{i}) + m^a{i}·((ė{i}·v_G{i})·e{i} + (e{i}·v_G{i})·ė{i})"
        );
    }
    let _ = writeln!(
        w,
        "F_c = −w_c·g·ẑ − ½ρw·C_dA·|w|·w,  w = v_P{n} − U(−z_P{n})·û"
    );
    let _ = writeln!(
        w,
        "# D_i: Morison drag, −½ρw·C_dn·d·l·|w_n|·w_n − ½ρw·C_dt·π·d·l·|w_t|·w_t on w's parts normal and along e_i (0 with the paper's drag, γ = 0 with Morison's)"
    );
    let _ = writeln!(
        w,
        "\n## Backward sweep: f_i = A_i·a_P(i−1) + b_i, the force node P(i−1) exerts on the part below"
    );
    let _ = writeln!(w, "A{} = (m_c + m^a_c)·1,  b{} = −F_c", n + 1, n + 1);
    for i in (1..=n).rev() {
        let a = i + 1;
        let _ = writeln!(
            w,
            "n1_{i} ⟂ e{i} (branch-free basis), n2_{i} = e{i} × n1_{i};  D{i}_jk = (m{i} + m^a{i})·l{i}²/3·δ_jk + l{i}²·nj_{i}ᵀ·A{a}·nk_{i} = L·Δ·Lᵀ"
        );
        let _ = writeln!(
            w,
            "h{i}_k = ((m{i} + m^a{i})·l{i}/2)·nk_{i} + l{i}·A{a}·nk_{i};  β{i}_k = (τ{i} × e{i})·nk_{i} + (l{i}/2)·F{i}·nk_{i} − l{i}·nk_{i}·b{a} + l{i}²·|ė{i}|²·nk_{i}ᵀ·A{a}·e{i}"
        );
        let _ = writeln!(
            w,
            "A{i} = A{a} + (m{i} + m^a{i})·1 − m^a{i}·e{i}·e{i}ᵀ − h{i}ᵀ·D{i}⁻¹·h{i};  b{i} = b{a} − F{i} + h{i}ᵀ·D{i}⁻¹·β{i} − |ė{i}|²·((m{i}·l{i}/2)·e{i} + l{i}·A{a}·e{i})"
        );
    }
    let _ = writeln!(w, "\n## Platform");
    let _ = writeln!(
        w,
        "heave: (M + A1_zz)·ÿ = F_wave(t) − c_m·ẏ − k_m·y − (g·(Σ w + w_c) − b1_z),  P̈0 = (0, 0, −ÿ), y = −z_P0;  or P̈0 prescribed"
    );
    let _ = writeln!(w, "\n## Forward sweep");
    for i in 1..=n {
        let _ = writeln!(
            w,
            "c{i} = D{i}⁻¹·(β{i} − h{i}·P̈{p});  ë{i} = c{i}_1·n1_{i} + c{i}_2·n2_{i} − |ė{i}|²·e{i};  P̈{i} = P̈{p} + l{i}·ë{i}",
            p = i - 1
        );
    }
    o
}
