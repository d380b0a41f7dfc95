//! The seabed's contact on a cable's nodes: their contact areas from the
//! parameters, and the planar model's contact energy and dissipated power
//! (the contact law itself is [`crate::physics::seabed`]).

use crate::model::params::CableParams;
use crate::physics::seabed::node_area;

/// Every node's contact area ([`node_area`]), node `j` at index `j − 1`.
pub fn node_areas(p: &CableParams) -> Vec<f64> {
    let l: Vec<f64> = p.links.iter().map(|k| k.length).collect();
    let d: Vec<f64> = p.links.iter().map(|k| k.diameter).collect();
    let end = p.seabed.and_then(|b| b.end_area);
    (1..=p.n()).map(|j| node_area(&l, &d, j, end)).collect()
}

/// The planar model's contact energy and dissipated power at `(q, q̇)`
/// (zeros without a seabed). Allocates: for frames and checks, and for the
/// dissipated work's integrand until it shares the recursion's sweep.
pub fn planar_energy_and_power(p: &CableParams, q: &[f64], qd: &[f64]) -> (f64, f64) {
    let Some(bed) = &p.seabed else {
        return (0.0, 0.0);
    };
    let n = p.n();
    let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in 1..=n {
        (s[i], c[i]) = q[i].sin_cos();
    }
    let lengths: Vec<f64> = p.links.iter().map(|l| l.length).collect();
    let areas = node_areas(p);
    let chain = crate::physics::seabed::PlanarChain {
        lengths: &lengths,
        areas: &areas,
    };
    let (mut energy, mut power) = (0.0, 0.0);
    chain.contacts(bed, q, qd, &s, &c, |_, contact| {
        energy += contact.energy;
        power += contact.dissipated;
    });
    (energy, power)
}
