use cable_macros::cable_model;

cable_model!(n = "ten");

fn main() {}
