use cable_macros::cable_model;

cable_model!(n = 4, dense = maybe);

fn main() {}
