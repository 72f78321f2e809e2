# A constant heading outside 0..N-1 of vector[16].
circuit bad
clock 10 Hz
sensor near : u8
actuator goal : vector[16] idle 0
module seek -> goal {
  output vec(frac(near, 255), 16)
}
module avoid -> goal {
  output vec(1.5, 12)
}
goal <- vsum(seek, avoid)
