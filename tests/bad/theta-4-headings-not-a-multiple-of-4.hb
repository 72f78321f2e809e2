# vector[N] needs N a multiple of 4 (a quarter turn is a heading) in 4..360.
circuit bad
clock 10 Hz
actuator goal : vector[18] idle 0
module seek -> goal {
  output vec(0.5, 3)
}
