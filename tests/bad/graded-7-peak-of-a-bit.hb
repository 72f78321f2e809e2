# A peak mode memory follows a utility (a strength); a bit predicate is a retriggerable monostable's.
circuit peak_bit
sensor light : u8
actuator urge : graded idle 0
module seek -> urge {
  mode peak for 1 s set when light > 20
  when mode > 0
  output mode
}
