# Herbert's hand controller (figure 3-6, §3.3): two levels of competence.
# Grip grasps whatever is between the fingers; Cradle regulates the grip force.
circuit hand
clock 100 Hz

import "devices/herbert.hb"  # beam, tips, wrist, force; the hand (type Fingers)

# figure 3-7: only these coarse regions are above the noise
const LO = 20                  # 2 lb
const HI = 60                  # 6 lb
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
    param hold = 100 ms
    mode retrig for hold set when abs_force_hi
    when abs_force_hi or mode
    output if force > 0 then open else close
  }

  # CRUSH: squeezing for a while (200 ms): assert `open` too, so a close becomes stay (11)
  # while an open command passes through unaltered
  module crush -> hand.open {
    when held(force_hi, 200 ms)
    output 1
  }

  # SPREAD: the same for the opening force, on the `close` wire
  module spread -> hand.close {
    when held(force_lo, 200 ms)
    output 1
  }
}

hand <- excess > crush > spread > deposit > grab > claw
