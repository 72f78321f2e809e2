# The whole creature (AI-TR 1151): the hand (hand.hb), the arm and Swivel (arm.hb,
# swivel.hb), the tactical navigation (navigation.hb), vision (vision.hb: Seek and Lock)
# and the Strategic level (strategic.hb), composed as their files leave them: each higher
# level adds nodes to the chains below it (subsumption by addition, §2.2;
# docs/language.md, "Composing a robot").  The seed's 41 behaviours, plus navigation's
# additions documented as not in the seed (docs/navigation.md).  See docs/creature.md.
circuit herbert
clock 100 Hz  # the hand's and the arm's; navigation's and vision's durations are re-derived at this clock

import "hand.hb"        # Grip, Cradle
import "navigation.hb"  # Stall, Avoid, Thigmo
import "vision.hb"      # Seek (ALIGN, APPROACH, STARE, TAIL), Lock (TUCK, POINT)
import "swivel.hb"      # the arm (arm.hb: Local, Skim, Park, Path) and Swivel (FREEZE, LIMP, TWIST, QUENCH)
import "strategic.hb"   # Strategic (ORIENT, BALK, LOST)

# The arm: TUCK on top of arm.hb's whole chain (§4.3: it "freezes the arm if the base has
# advanced or retreated recently"; in vision.hb alone it is the arm's only driver).
arm <+ tuck
arm <+ sight below tuck

# Swivel on the base.  swivel.hb's own `rotate <- quench > twist > limp` and navigation's
# rotate chain are both imported; naming Swivel's modules here settles it (the imported
# chain is not built, its modules go where these lines put them; docs/language.md).
# TWIST and QUENCH on top of everything, POINT included: they are the arm's own use of the
# base, small turns in place while the hand is out, which POINT would otherwise forbid
# (§3.6 and §4.3 do not say how the two meet; this is the reading that lets both work).
# FREEZE and LIMP, the "don't change" defaults, at the bottom of their chains.
rotate <+ inhibit(yard, swivel::quench > swivel::twist)
rotate <+ limp below seek_left
translate <+ freeze below trek

# A can in the image of the arm's workspace: inside ALIGN's slice (vision.hb), where ALIGN
# no longer turns the base, within the last two scans.  SIGHT reads it (§4.3: "a module
# which froze the arm unless a can was sighted in the workspace"); how far away it is,
# APPROACH and TUCK see to (the base stops when the can is between the planes).
monostable centred for 2200 ms set when vision::sighted and not vision::bored and can.x >= WS_LEFT and can.x <= WS_RIGHT

level Interlock {
  # YARD (not in TR 1151): with the arm parked, Swivel's hand IRs see whatever the parked
  # hand faces -- a dark wall the body IRs let the robot come within inches of -- and
  # QUENCH, retriggered while either IR is on, locked the base's rotation for good: BLOCK
  # held translation, VEER could not turn, and the robot stood at the wall for the rest
  # of the run (office seed 7: 4.3 of 5 minutes).  YARD inhibits TWIST and QUENCH while
  # the arm is in its yard; centring a can with the base is for a deployed arm.
  module yard -> rotate {
    when in_yard
    output hold
  }

  # SIGHT (not in TR 1151; §4.3 proposes it: "we could add a module which froze the arm
  # unless a can was sighted in the workspace.  This method, unfortunately, would also
  # require adding another special purpose interlock for releasing the arm at the
  # deposit site").  TUCK lets the arm out whenever the base has been still for 2 s, and
  # the base is still often without a can in view -- BALK and LIMBO at doors and in open
  # space -- so the arm "ends up pawing at empty air", and POINT holds the base while it
  # does: in the office (seed 1, 300 s) the robot stood for its last 120 s with the arm
  # out.  SIGHT keeps a parked arm parked unless a can was seen within the last two scans
  # in the image of the workspace (`centred`: inside ALIGN's slice; with any
  # sighting, STARE's `recent`, the arm went out while ALIGN was still turning the base
  # and for table legs beside the desk, and groped at nothing for 100-120 s -- office,
  # seeds 1 and 2), or the fingers are closed (carrying) and the base has stood still
  # for `settle`: the release at the deposit site, where LIMBO's halt "persists
  # indefinitely and eventually releases the arm interlock" (§5.3) -- not at each
  # BALK stop while ORIENT turns the robot at a door.  An arm already out is left to
  # finish.
  module sight -> arm {
    param settle = 10 s
    when at_home and not centred and not (closed and held(translate == Drive.hold, settle))
    output stop
  }
}
