use cable_macros::cable_model;

cable_model!(n = 4, end = loose);

fn main() {}
