# every node kind, arrays, a standalone monostable, packet rates, a split bundle
circuit kinds
clock 100 Hz
type Fingers = twowire { open, close }
type Dir = enum { none, left, right }
sensor a : bit
sensor b : bit
sensor n : u8
actuator turn : Dir idle none
actuator lamp : bit idle last
actuator grip : Fingers idle none
actuator flag : bit idle last
param gate = 200 ms
monostable startle retrig for gate set when a and b clear when not a refractory 1 s
level Base {
  module veer[i in 0..2] -> turn {
    when n > i * 10
    output if i == 1 then left else right
    packets every 100 ms phase 10 ms
  }
  module glow -> lamp {
    output 1
  }
  module dim -> lamp {
    when b
    output 1
  }
}
level Top {
  module flash -> lamp {
    when startle
    output 1
    packets once
  }
  module block -> lamp {
    when a
    output 1
  }
  module shut -> grip.open {
    when a
    output 1
  }
  module pinch -> grip.close {
    when b
    output 1
  }
  module hold -> grip {
    output stay
  }
  module hi -> flag {
    output 1
  }
  module lo -> flag {
    output 0
  }
}
turn <- veer[2..0]
lamp <- andnot(augment(flash, glow, dim), block)
grip.open <- shut > hold.open
grip.close <- pinch > hold.close
flag <- inhibit(hi, lo, hold 50 ms)
