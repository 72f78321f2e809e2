# E0101 alone: the quantity beside an unknown name gets no follow-on E0301 ("no unit context"),
# and a quantity on the left takes its unit from the right (`3 in < reach`)
circuit units
sensor reach : u8 unit 0.25 in
actuator a : bit idle last
signal near = 3 in < reach
signal far = reech > 30 in
module m -> a {
  output near or far
}
