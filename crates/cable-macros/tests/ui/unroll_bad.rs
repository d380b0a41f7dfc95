use cable_macros::cable_model;

cable_model!(n = 4, unroll = 0);
cable_model!(n = 4, unroll = some, name = Other);

fn main() {}
