use cable_macros::cable_model;

cable_model!(n = 2, n = 3);

fn main() {}
