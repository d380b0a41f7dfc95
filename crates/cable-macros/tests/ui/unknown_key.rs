use cable_macros::cable_model;

cable_model!(links = 4);

fn main() {}
