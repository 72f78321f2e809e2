# A cell of theta[12] has 5 bits (0..31): a rating of 40 does not fit.
circuit bad
clock 10 Hz
actuator heading : theta[12] idle 0
module fence -> heading {
  output pattern(0, 2, 40, 4, 0, 0, 0, 0, 0, 4, 18, 2)
}
