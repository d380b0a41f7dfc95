use cable_macros::cable_model;

cable_model!(end = fixed);

fn main() {}
