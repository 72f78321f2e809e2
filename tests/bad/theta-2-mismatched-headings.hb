# Patterns over 32 headings sent to a resource of 16: theta-space sums one set of headings.
circuit bad
clock 10 Hz
sensor near : u8
actuator goal : vector[16] idle 0
signal fine : vector[32] = vec(frac(near, 255), 8)
module seek -> goal {
  output fine
}
module avoid -> goal {
  output vec(0.5, 12)
}
goal <- theta(seek, avoid)
