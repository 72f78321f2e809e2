# Patterns over 8 headings sent to a resource of 12: theta-space sums one set of headings.
circuit bad
clock 10 Hz
sensor near : u8
actuator heading : theta[12] idle 0
signal coarse : theta[8] = cosine(frac(near, 255), 2)
module goal -> heading {
  output coarse
}
module fence -> heading {
  output pattern(0, 2, 20, 4, 0, 0, 0, 0, 0, 4, 18, 2)
}
heading <- theta(goal, fence)
