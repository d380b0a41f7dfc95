use cable_macros::cable_model;

cable_model!(n = 4, ocean = 1, added_mass = true);

fn main() {}
