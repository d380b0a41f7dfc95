use cable_macros::cable_model;

cable_model!(n = 0, end = loose, colour = red);

fn main() {}
