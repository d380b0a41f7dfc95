use cable_macros::cable_model;

cable_model!(n = 100000);

fn main() {}
