# vsum() adds vectors' x and y components; patterns are summed by theta().
circuit bad
clock 10 Hz
actuator heading : theta[8] idle 0
module goal -> heading {
  output cosine(0.5, 2)
}
module fence -> heading {
  output pattern(0, 2, 20, 4, 0, 0, 0, 0)
}
heading <- vsum(goal, fence)
