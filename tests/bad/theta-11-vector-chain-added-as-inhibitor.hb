# A level added to a vector chain as an inhibitor: vectors are fused (vsum, theta), never inhibited.
circuit add
clock 10 Hz
actuator pull : vector[8] idle 0
module a -> pull { output vec(0.5, 1) }
module b -> pull { output vec(0.5, 2) }
pull <- vsum(a, b)
level More {
  module c -> pull { output vec(0.5, 3) }
}
pull <+ c as inhibitor
