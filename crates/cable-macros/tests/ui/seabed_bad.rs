use cable_macros::cable_model;

cable_model!(n = 4, seabed = yes, bottom = true);
cable_model!(n = 4, dimensions = 3, seabed = true, name = Space4);

fn main() {}
