use cable_macros::cable_model;

cable_model!(n = 4, dimensions = 4, name = Bad4);
cable_model!(n = 4, dimensions = "3", name = BadText);
cable_model!(n = 4, dimensions = 3, end = fixed, ocean = true, name = PlanarKeys);

fn main() {}
