# An augmentation cluster's k counts intersection points per output wire: at least 1.
circuit oversample_range
sensor a : u8
actuator urge : graded idle 0
module p -> urge {
  output frac(a, 255)
}
module q -> urge {
  output 0.25
}
urge <- augment(p, q, oversample 0)
