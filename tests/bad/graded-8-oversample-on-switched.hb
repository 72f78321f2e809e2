# Oversampling is an augmentation cluster's (graded) option; OR-ing two-wire bundles has no k.
circuit oversample_switched
sensor near : bit
type Turn = twowire { left, right }
actuator turn : Turn idle none
module l1 -> turn {
  output left
}
module l2 -> turn {
  when near
  output right
}
turn <- augment(l2, l1, oversample 10)
