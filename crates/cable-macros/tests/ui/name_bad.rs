use cable_macros::cable_model;

cable_model!(n = 4, name = 3);

fn main() {}
