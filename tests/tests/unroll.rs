//! The recursion's layouts (`unroll = full`, or a loop over blocks of links)
//! are the same operations in the same order: every layout gives the same bits
//! as the others and as `DynamicCable`'s loops, whatever the block size and
//! remainder, for both ends, with ocean physics and with the seabed.

use cable_macros::cable_model;
use cable_runtime::model::node_positions;
use cable_runtime::model::params::{CableParams, Seabed};
use cable_runtime::physics::contact::planar_power;
use cable_runtime::simulate::dissipated_power;
use cable_runtime::{CableModel, DynamicCable, End, ParamError};
use cable_tests::{Rng, random_ocean_params, random_params};

// n = 21: 19 links between the first and the last; blocks of 4 leave 3 over,
// 19 fills one block exactly, 20 is more than there are (no loop at all).
cable_model!(n = 21, dense = false, unroll = full, name = Full21);
cable_model!(n = 21, dense = false, unroll = 1, name = Blocks21x1);
cable_model!(n = 21, dense = false, unroll = 4, name = Blocks21x4);
cable_model!(n = 21, dense = false, unroll = 19, name = Blocks21x19);
cable_model!(n = 21, dense = false, unroll = 20, name = Blocks21x20);
cable_model!(
    n = 12,
    end = fixed,
    dense = false,
    unroll = 5,
    name = Fixed12x5
);
cable_model!(
    n = 9,
    ocean = true,
    dense = false,
    unroll = 3,
    name = Ocean9x3
);
cable_model!(n = 2, dense = false, unroll = 1, name = Blocks2x1);
cable_model!(
    n = 12,
    end = fixed,
    dense = false,
    seabed = true,
    unroll = 5,
    name = Seabed12x5
);
cable_model!(n = 7, seabed = true, unroll = full, name = SeabedFree7);
cable_model!(
    n = 9,
    ocean = true,
    seabed = true,
    dense = false,
    unroll = 3,
    name = OceanSeabed9x3
);

/// Every model's `q̈` at random states, bit for bit against `DynamicCable`.
fn same_bits(models: &[Box<dyn CableModel>], dynamic: &DynamicCable, rng: &mut Rng) {
    let n = dynamic.links();
    for _ in 0..25 {
        let (q, qd) = rng.state(n);
        let mut want = vec![0.0; n + 1];
        dynamic.accelerations(0.3, &q, &qd, &mut want);
        for (m, model) in models.iter().enumerate() {
            let mut got = vec![f64::NAN; n + 1];
            model.accelerations(0.3, &q, &qd, &mut got);
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    g.to_bits() == w.to_bits() && g.is_finite(),
                    "model {m}, n = {n}, q̈[{i}]: {g:e} against DynamicCable's {w:e}"
                );
            }
        }
    }
}

#[test]
fn every_layout_gives_the_same_bits_free_end() {
    let mut rng = Rng::new(21);
    for _ in 0..4 {
        let p = random_params(21, End::Free, &mut rng);
        let models: Vec<Box<dyn CableModel>> = vec![
            Box::new(Full21::new(&p).unwrap()),
            Box::new(Blocks21x1::new(&p).unwrap()),
            Box::new(Blocks21x4::new(&p).unwrap()),
            Box::new(Blocks21x19::new(&p).unwrap()),
            Box::new(Blocks21x20::new(&p).unwrap()),
        ];
        same_bits(&models, &DynamicCable::new(&p).unwrap(), &mut rng);
    }
    let p = random_params(2, End::Free, &mut rng);
    let two: Vec<Box<dyn CableModel>> = vec![Box::new(Blocks2x1::new(&p).unwrap())];
    same_bits(&two, &DynamicCable::new(&p).unwrap(), &mut rng);
}

#[test]
fn every_layout_gives_the_same_bits_fixed_end_and_ocean() {
    let mut rng = Rng::new(12);
    for _ in 0..4 {
        let p = random_params(12, End::Fixed, &mut rng);
        let fixed: Vec<Box<dyn CableModel>> = vec![Box::new(Fixed12x5::new(&p).unwrap())];
        same_bits(&fixed, &DynamicCable::new(&p).unwrap(), &mut rng);
        let p = random_ocean_params(9, End::Free, &mut rng);
        let ocean: Vec<Box<dyn CableModel>> = vec![Box::new(Ocean9x3::new(&p).unwrap())];
        same_bits(&ocean, &DynamicCable::new(&p).unwrap(), &mut rng);
    }
}

/// `p` with a sloped seabed through the middle of the nodes at `q`: half
/// of `P_1..P_n` below it, half above; friction on, unequal along and across.
fn bed_through(p: &CableParams, q: &[f64], rng: &mut Rng) -> CableParams {
    let n = p.n();
    let slope = rng.range(-0.3, 0.3);
    let mut nodes = vec![[0.0; 2]; n + 1];
    node_positions(p, q, &mut nodes);
    // Node j is in the bed when its depth under the plane through the
    // hang-off's equilibrium, −(z − slope x), passes the bed's depth.
    let mut depths: Vec<f64> = nodes[1..].iter().map(|[x, z]| slope * x - z).collect();
    depths.sort_by(f64::total_cmp);
    let mut p = p.clone();
    p.seabed = Some(Seabed {
        depth: depths[n / 2],
        slope: [slope, 0.0],
        friction: 0.5,
        friction_axial: 0.3,
        friction_velocity: rng.range(0.01, 2.0),
        ..Seabed::default()
    });
    p
}

/// At random states with a bed through the nodes, a `seabed = true` model
/// gives `DynamicCable`'s `q̈`, energy and dissipated power to the bit; the
/// contact is on (`q̈` differs from the run without the bed).
fn same_bits_on_a_bed<M: CableModel>(base: impl Fn(&mut Rng) -> CableParams, rng: &mut Rng) {
    let (mut touched, mut powered) = (0, 0);
    for _ in 0..40 {
        let p0 = base(rng);
        let n = p0.n();
        let (q, qd) = rng.state(n);
        let p = bed_through(&p0, &q, rng);
        let (model, dynamic) = (M::new(&p).unwrap(), DynamicCable::new(&p).unwrap());
        let mut want = vec![0.0; n + 1];
        let mut got = vec![f64::NAN; n + 1];
        dynamic.accelerations(0.3, &q, &qd, &mut want);
        model.accelerations(0.3, &q, &qd, &mut got);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!(
                g.to_bits() == w.to_bits() && g.is_finite(),
                "n = {n}, q̈[{i}]: {g:e} against DynamicCable's {w:e}"
            );
        }
        assert_eq!(model.energy(&q, &qd), dynamic.energy(&q, &qd));
        assert_eq!(
            dissipated_power(&model, 0.3, &q, &qd).to_bits(),
            dissipated_power(&dynamic, 0.3, &q, &qd).to_bits()
        );
        // The contact's power from the recursion's own pass over the nodes is
        // the one a run's separate evaluation gave, and the q̈ is the same.
        let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        let want_power = planar_power(&p, &q, &qd, &mut s, &mut c);
        for (name, m) in [
            ("model", &model as &dyn CableModel),
            ("DynamicCable", &dynamic),
        ] {
            let mut again = vec![f64::NAN; n + 1];
            let power = m.accelerations_and_contact_power(0.3, &q, &qd, &mut again);
            assert_eq!(
                power.to_bits(),
                want_power.to_bits(),
                "{name}'s contact power, n = {n}"
            );
            assert!(
                again
                    .iter()
                    .zip(&got)
                    .all(|(a, g)| a.to_bits() == g.to_bits())
            );
        }
        if want_power != 0.0 {
            powered += 1;
        }
        let mut free = vec![0.0; n + 1];
        M::new(&p0).unwrap().accelerations(0.3, &q, &qd, &mut free);
        if free != got {
            touched += 1;
        }
    }
    assert!(
        powered >= 35,
        "the contact took power in only {powered} of 40 states"
    );
    assert!(
        touched >= 35,
        "the bed changed q̈ in only {touched} of 40 states"
    );
}

#[test]
fn seabed_models_give_dynamic_cables_bits_in_contact() {
    let mut rng = Rng::new(60);
    same_bits_on_a_bed::<Seabed12x5>(|r| random_params(12, End::Fixed, r), &mut rng);
    same_bits_on_a_bed::<SeabedFree7>(|r| random_params(7, End::Free, r), &mut rng);
    same_bits_on_a_bed::<OceanSeabed9x3>(|r| random_ocean_params(9, End::Free, r), &mut rng);
    // The paper's drag and no added mass through the ocean code path.
    same_bits_on_a_bed::<OceanSeabed9x3>(|r| random_params(9, End::Free, r), &mut rng);
}

/// Given no seabed, a `seabed = true` model runs without contact: the bits
/// of `DynamicCable` and of the model generated without it.
#[test]
fn seabed_models_without_a_bed_are_the_plain_models() {
    let mut rng = Rng::new(7);
    for _ in 0..4 {
        let p = random_params(12, End::Fixed, &mut rng);
        let models: Vec<Box<dyn CableModel>> = vec![
            Box::new(Seabed12x5::new(&p).unwrap()),
            Box::new(Fixed12x5::new(&p).unwrap()),
        ];
        same_bits(&models, &DynamicCable::new(&p).unwrap(), &mut rng);
    }
}

/// Each model refuses what it was not generated for: a seabed without
/// `seabed = true`, ocean physics without `ocean = true`.
#[test]
fn models_refuse_a_seabed_or_ocean_physics_they_lack() {
    let mut rng = Rng::new(3);
    let p = random_params(12, End::Fixed, &mut rng);
    let (q, _) = rng.state(12);
    let bed = bed_through(&p, &q, &mut rng);
    assert!(matches!(
        Fixed12x5::new(&bed),
        Err(ParamError::SeabedUnsupported)
    ));
    let ocean = random_ocean_params(12, End::Fixed, &mut rng);
    assert!(matches!(
        Seabed12x5::new(&ocean),
        Err(ParamError::Unsupported { .. })
    ));
    let p = random_params(12, End::Free, &mut rng);
    assert!(matches!(
        Seabed12x5::new(&p),
        Err(ParamError::EndMismatch { .. })
    ));
}
