# A strength is a fraction from 0 to 1; 1.5 is out of range.
circuit graded_range
actuator urge : graded idle 0
module push -> urge {
  output 1.5
}
