# E0302: a negative duration is reported as negative, not as "shorter than one tick"
circuit neg
sensor x : bit
actuator a : bit idle last
module m -> a {
  param hold = -1 s
  mode retrig for hold set when x
  output mode
}
