# §6.4's potential fields and theta-space: vector commands, patterns, vsum and theta
circuit theta
clock 10 Hz
sensor bearing : u8
sensor near : u8
actuator pull : vector[36] idle 0
actuator steer : theta[12] idle 0
actuator lamp : bit idle last
level Goal {
  module goal -> pull, steer {
    output pull = vec(0.6, bearing % 36)
    output steer = cosine(0.4, bearing % 12)
  }
}
level Avoid {
  module wall[i in 0..1] -> pull {
    when near > 20
    output vec(frac(near, 255), 9 + i * 18)
  }
  module fence -> steer {
    when near > 40
    output pattern(0, 2, 20, 4, 0, 0, 0, 0, 0, 4, 18, 2)
  }
}
pull <- theta(goal, vsum(wall[0], wall[1]), hold 200 ms)
steer <- theta(fence, goal)
module ahead -> lamp {
  output argmax(steer) == 0 and pull.mag > 0.5 and cell(steer, 1) < 3
}
