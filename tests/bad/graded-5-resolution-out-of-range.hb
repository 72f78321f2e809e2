# The product of two strengths must fit 31 bits: at most 15 fraction bits.
circuit graded_width
type Fine = graded[20]
actuator urge : Fine idle 0
module push -> urge {
  output 0.5
}
