# Vector commands are fused (vsum, theta), not suppressed.
circuit bad
clock 10 Hz
actuator goal : vector[16] idle 0
module seek -> goal {
  output vec(0.5, 3)
}
module avoid -> goal {
  output vec(0.25, 9)
}
goal <- seek > avoid
