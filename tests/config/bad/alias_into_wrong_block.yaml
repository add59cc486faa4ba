vehicle: &v
  mass: 80
propeller: *v
