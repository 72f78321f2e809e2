# The whole creature, composed: the hand (hand.hb), navigation (navigation.hb) and
# vision (vision.hb: Seek and Lock, added into navigation's chains) as their files leave
# them, and one more level that adds nodes to the chains without editing any of them
# (subsumption by addition, §2.2; docs/language.md, "Composing a robot").
# Strategic (§5.3), in part: ORIENT and BALK bring the robot home through doors once it
# holds a can; LOST closes the hand when a door is approached from the wrong side, which
# makes the robot behave as if it had a can (and TAIL, in vision.hb, turn round once the
# hand is parked closed).  The door detector is simplified (see `door`).  The arm
# (arm.hb, swivel.hb) is not composed here yet: TUCK is the arm's only driver.
circuit herbert
clock 100 Hz  # the hand's; navigation.hb's durations are re-derived at this clock

import "hand.hb"
import "navigation.hb"
import "vision.hb"  # Seek (ALIGN, APPROACH, STARE, TAIL), Lock (TUCK, POINT)
import "swivel.hb"  # the arm (arm.hb: Local, Skim, Park, Path) and Swivel (FREEZE, LIMP, TWIST, QUENCH)

param home : u8 = 0  # the home vector, in compass counts (0: north)

# heading relative to home, -128..127 counts (1.40625 deg each): + is clockwise of home
signal off = s8(compass - home)
# "a narrow aperture (3-5 readings) and a wide aperture (> 8 readings)"; here: something
# on both flanks while the front quadrant is open (not TR 1151's form)
signal door = any(raw & 0b0000000001111000) and any(raw & 0b0001111000000000) and not in_quadrant
signal aligned = off >= -21 and off <= 21  # within 30 deg of home (BALK's loose threshold)
signal from_home = off > 88 or off < -88   # heading more than 125 deg away from home

level Strategic {
  # ORIENT: at a door, with a can in the hand, turn toward home
  module orient -> rotate {
    when door and beam and not aligned
    output if off > 0 then left else right
  }

  # BALK: at a door, with a can, do not move until roughly in line with home
  module balk -> translate {
    when door and beam and not aligned
    output hold
  }

  # LOST: a door approached from the wrong direction: close the hand for a while
  module lost -> hand {
    param hold = 5 s
    mode retrig for hold set when door and from_home
    when mode
    output close
  }
}

rotate <+ orient above Thigmo  # overrides Thigmo, defers to Avoid (§5.3)
translate <+ balk below Avoid
hand <+ lost below deposit  # between DEPOSIT and GRAB

# The arm: TUCK on top of arm.hb's whole chain (§4.3: it "freezes the arm if the base has
# advanced or retreated recently").
arm <+ tuck
# Swivel on the base.  swivel.hb's own `rotate <- quench > twist > limp` and navigation's
# rotate chain are both imported; naming Swivel's modules here settles it (the imported
# chain is not built, its modules go where these lines put them).  TWIST and QUENCH on top
# of everything, POINT included: they are the arm's own use of the base -- small turns in
# place while the hand is out, which POINT would otherwise forbid.  FREEZE and LIMP,
# the "don't change" defaults, at the bottom of their chains.
rotate <+ swivel::quench > swivel::twist
rotate <+ limp below seek_left
translate <+ freeze below trek
