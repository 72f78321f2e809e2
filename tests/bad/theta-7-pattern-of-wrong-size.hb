# A pattern rates every heading of its type: theta[8] takes 8 ratings, not 12.
circuit bad
clock 10 Hz
actuator heading : theta[8] idle 0
module fence -> heading {
  output pattern(0, 2, 20, 4, 0, 0, 0, 0, 0, 4, 18, 2)
}
