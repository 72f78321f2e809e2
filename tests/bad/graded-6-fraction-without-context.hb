# A fraction is a graded value; an integer signal has no use for it.
circuit graded_frac
sensor near : u8
actuator speed : u8 idle 0
module push -> speed {
  output near * 0.5
}
