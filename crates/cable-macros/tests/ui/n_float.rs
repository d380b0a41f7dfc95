use cable_macros::cable_model;

cable_model!(n = 2.5);

fn main() {}
