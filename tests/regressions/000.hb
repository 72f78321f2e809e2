# hand-written seed: names that stress mangling (C keywords and library names as entity
# names, names differing only by case or by '_', a 200-character name)
# ticks: 300
circuit while
clock 100 Hz

sensor a : u8
sensor A : s8
sensor unsigned : bits[4] @ 30 Hz
sensor x_y : bit
sensor xy : bit
sensor struct : record { int : u4, A : bit, a : bit }

signal NULL = a + 1
signal nxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx : s16 = A * 3
signal errno = nxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx > 100 or struct.A
signal strlen : bits[4] = rotl(unsigned, a) ^ unsigned

type static = enum { return, main, errno2 }
actuator out : static idle return expire 50 ms
type Fingers = twowire { open, close }
actuator goto : Fingers idle none

level switch {
  module int -> out {
    param hold = 200 ms
    mode retrig for hold set when x_y
    when x_y or mode
    output main
  }
  module while -> out {
    when xy and a > 10
    output errno2
  }
}
module return -> out {
  when NULL > 5
  output return
}
module main -> goto {
  when errno
  output if struct.a then open else close
}
module default -> goto.open {
  when held(any(strlen), 100 ms)
  output 1
}
module case -> goto {
  output stay
}
out <- int > while > return
goto <- default > main > case
