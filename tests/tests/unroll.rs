//! The recursion's layouts (`unroll = full`, or a loop over blocks of links)
//! are the same operations in the same order: every layout gives the same bits
//! as the others and as `DynamicCable`'s loops, whatever the block size and
//! remainder, for both ends and with ocean physics.

use cable_macros::cable_model;
use cable_runtime::{CableModel, DynamicCable, End};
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
