# Only 0 and 1 are integer strengths.
circuit graded_int
sensor near : u8
actuator urge : graded[8] idle 0
module push -> urge {
  when near > 3
  output 2 * frac(near, 100)
}
