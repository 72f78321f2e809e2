# Herbert's Swivel level (AI-TR 1151 §3.6, figure 3-13): the arm works in one vertical
# plane, so the base turns in place to centre a can the crossed hand IRs see on one
# side.  Composed over the arm (arm.hb, with the hand) without editing it.
#
# The base takes one of three discrete commands per degree of freedom (increase,
# decrease, don't change); FREEZE and LIMP are the two default "don't change"
# behaviours.  The base's minimum turn (~5 deg, more than the ~3 deg centring needs),
# its backlash and stiction are in the world (world/base.py).  See docs/arm.md.
circuit swivel
clock 100 Hz

import "arm.hb"  # the arm's four levels and the hand's two

# "the activation of just the left sensor tells us that the can is offset to the right"
signal left_only = ir_left and not ir_right
signal right_only = ir_right and not ir_left
signal one_side = left_only or right_only

# QUENCH's pair of monostables: has either IR been on recently?
param recent = 3 s
monostable left_recent for recent set when ir_left
monostable right_recent for recent set when ir_right

level Swivel {
  # FREEZE: the base does not translate
  module freeze -> translate {
    output hold
  }

  # LIMP: the base does not rotate
  module limp -> rotate {
    output hold
  }

  # TWIST: once it is sure the can is on one side only (a long delay, which also gives
  # BACK time to stop the hand's advance), the rising edge of that recognition sets a
  # monostable that bounds the turn; turn towards the side the can is on, and stop if
  # the can is lost (seen by neither IR)
  module twist -> rotate {
    param sure = 600 ms
    param turn = 200 ms
    mode pulse for turn set when rise(held(one_side, sure))
    when mode and (ir_left or ir_right)
    output if left_only then right else if right_only then left else hold
  }

  # QUENCH: both IRs on recently (not necessarily together): the direction of asymmetry
  # has changed -- lock the base for a while.  Only a long interval in which neither IR
  # is on releases it: the lock is retriggered while either IR is on.
  module quench -> rotate {
    param lock = 4 s
    mode retrig for lock set when (left_recent and right_recent) or (mode and (ir_left or ir_right))
    when mode
    output hold
  }
}

# "QUENCH ... locks the base in place" over TWIST; both override LIMP's default
# (figure 3-13: "the TWIST and QUENCH modules ... override the default behavior")
rotate <- quench > twist > limp
