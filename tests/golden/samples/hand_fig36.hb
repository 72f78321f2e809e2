# A frozen copy of circuits/hand.hb (figure 3-6) for the diff tests: circuits/hand.hb gets tuned.
# Grip grasps whatever is between the fingers; Cradle regulates the grip force.
circuit hand
clock 100 Hz

type Fingers = twowire { open, close }  # open/close wires: 01 squeeze, 10 draw apart, 11 stay, 00 don't care

sensor beam : bit @ 9.8 Hz      # infrared beam across the back of the fingers
sensor tips : bits[4] @ 9.8 Hz  # the four fingertip switches
sensor wrist : bit @ 9.8 Hz     # backward torque on the finger assembly
sensor force : s8 @ 14.3 Hz     # grip force from the finger servo error: + squeezing, - forcing apart

actuator hand : Fingers idle none expire 150 ms

# figure 3-7: only these coarse regions are above the noise
const LO = 24
const HI = 96
signal force_hi = force > LO   # squeezing noticeably
signal force_lo = force < -LO  # forcing apart noticeably
signal abs_force_hi = force > HI or force < -HI
signal tip = any(tips)

level Grip {
  # CLAW: stay wherever the fingers happen to be
  module claw -> hand {
    output stay
  }

  # GRAB: anything that breaks the finger beam is a can; otherwise get ready
  module grab -> hand {
    output if beam then close else open
  }

  # DEPOSIT: a tactile stimulus opens the hand, and keeps it opening for a while
  # after the stimulus vanishes so that GRAB does not regrasp at once
  module deposit -> hand {
    param hold = 1 s
    mode retrig for hold set when wrist or tip
    when wrist or tip or mode
    output open
  }
}

level Cradle {
  # EXCESS: dangerous force: drive the fingers the way that relieves it, and keep
  # driving past the threshold (monostable)
  module excess -> hand {
    param hold = 300 ms
    mode retrig for hold set when abs_force_hi
    when abs_force_hi or mode
    output if force > 0 then open else close
  }

  # CRUSH: squeezing for a while: assert `open` too, so a close becomes stay (11)
  # while an open command passes through unaltered
  module crush -> hand.open {
    when held(force_hi, 500 ms)
    output 1
  }

  # SPREAD: the same for the opening force, on the `close` wire
  module spread -> hand.close {
    when held(force_lo, 500 ms)
    output 1
  }
}

hand <- excess > crush > spread > deposit > grab > claw hold 120 ms
