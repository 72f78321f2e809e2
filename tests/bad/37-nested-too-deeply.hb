# E0005: 33 levels of (x + 1); the backends compile at most 32 (name an inner part instead)
circuit deep
sensor x : s8
actuator a : s8 idle last
module m -> a {
  output (((((((((((((((((((((((((((((((((x + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1) + 1)
}
