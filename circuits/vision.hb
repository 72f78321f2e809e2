# Herbert's visual guidance (AI-TR 1151 §4.3, figures 4-13..4-15): the Seek level
# (ALIGN, APPROACH, STARE, TAIL) and the Lock level (TUCK, POINT).
# "To grab a can, the robot simply moves itself so that the image of the object lies in
# the image of the workspace, then releases the arm.  The rest happens automatically
# thanks to the collective competence of the arm behaviors." (chapter 4)
# Seek and Lock are added to the tactical navigation's chains (navigation.hb, not
# edited): "Although the default behavior for the robot's base is to stay exactly where
# it is, this will change later when we add several levels of navigation to the
# system."  Chapter 4's robot, which only looks and aligns, is this circuit with those
# levels switched off (§2.3's per-board switches): `--disable-level Stall
# --disable-level Avoid --disable-level Thigmo` (the visual-centring experiment).
# All Seek sees is the striper's report, once a sweep: "I see a soda can at (110, 15,
# 60)" -- the image coordinates of the can's bottom and a typical raw disparity (§4.2).
# See docs/creature.md.
circuit vision
clock 20 Hz

import "devices/herbert.hb"              # can (the striper's report), at_home, sep; translate, rotate, arm
import "navigation.hb"                   # the base's chains: Stall, Avoid, Thigmo (§5.2)
import "devices/striper-calibration.hb"  # WS_LEFT/WS_RIGHT, APPROACH_X0/BIN, NEAR/FAR (herbertc striper --calibrate)

signal scan = updated(can)  # the tick a new sweep's report arrives
signal closed = sep < 3 in  # fingers closed (on a 2.6" can or on nothing)
# the LOVPs' best candidate, held until the next sweep -- disregarded while the fingers
# are closed (not in TR 1151): on the way home "the robot becomes interested in
# collecting more cans" only once it has set its can down (§5.3).  Without this, in the
# office a can seen on the way home had STARE stop the base, TUCK let the arm out with
# the hand still closed, and each return of the hand to its park set TAIL turning the
# robot round again: it shuttled along the corridor (seed 7: 42.5 s of TAIL in 300 s).
signal sighted = can.seen and not closed

# STARE's two monostables.  "If a can has been spotted recently (within the last two
# scans) ..." (2 x 32/30 s); "If the robot has continually observed something for long
# time, STARE gets bored and, for a while, disregards all objects sighted."
param observe = 30 s  # how long "a long time" is (not in TR 1151: chosen)
monostable recent for 2200 ms set when sighted and not bored
# "Continually observed": sightings no more than 6 s apart (chosen; not in TR 1151).  The
# striper's best candidate comes and goes between scans, and with `recent` (two scans)
# as the test a gap of three scans restarted the 30 s: in the office (a collect trial,
# base seed 78) the robot stared, aligned and approached at a desk's end for 200 s,
# never bored, at a can 2.7 ft in from the edge.
monostable watching for 6 s set when sighted and not bored
monostable bored for 30 s set when rise(held(watching, observe))  # 30 s from the moment it is bored

level Seek {
  # ALIGN: a space table over the image, "assigning certain regions of the image to a
  # left turn operator, and other regions to a right turn operator.  This partitioning
  # is based on the coordinates of the arm's workspace in the visual field ... If the
  # selected object appears inside the workspace, no motion is necessary."  Agent 0 owns
  # the scan lines left of the workspace's image, agent 1 those right of it.  "On each
  # scan of the light striper, ALIGN then activates the operator whose region includes
  # the object ... This in turn emits a brief rotation pulse ... The length of each
  # ballistic rotation is determined by the ALIGN module's monostable."  A pulse, not
  # retriggerable: one per new scan.  200 ms is the base's 5 deg minimum turn (§3.6).
  module align[k in 0..1] -> rotate {
    param turn = 200 ms
    mode pulse for turn set when scan and sighted and (if k == 0 then can.x < WS_LEFT else can.x > WS_RIGHT)
    when mode
    output if k == 0 then left else right
  }

  # APPROACH (figure 4-13): "Connected to each pixel location is a subsumption module
  # ... the applicability predicates simply test whether the associated pixel has been
  # marked as the best candidate can ... the transfer functions have access to the raw
  # disparity map".  One agent per pixel of APPROACH's response region (figure 4-14:
  # "only responds to cans in a small area around the workspace"): 32 laser deflections
  # by 8 bins of APPROACH_BIN scan lines.  Each compares the can's raw disparity with its
  # own pixel's thresholds, the raw disparities of a plane imaged at the workspace's far
  # and near boundaries (§4.3).  Within a row a larger disparity is a nearer surface, so
  # a can beyond the far plane (disparity below FAR) is advanced on and one nearer than
  # the near plane retreated from.  (The seed's inequalities, "if z < near then advance,
  # if z > far then retreat", read the other way round; advancing on a can already too
  # near cannot be what is meant.)  Inside the window the agent is quiescent, so "the
  # base stops moving".
  module approach[j in 0..31, i in 0..7] -> translate {
    let here = can.y == j and can.x >= APPROACH_X0 + APPROACH_BIN * i and can.x < APPROACH_X0 + APPROACH_BIN * (i + 1)
    when sighted and here and (can.disparity < FAR[j * 8 + i] or can.disparity > NEAR[j * 8 + i])
    output if can.disparity < FAR[j * 8 + i] then forward else back
  }

  # STARE: "If a can has been spotted recently (within the last two scans), this module
  # grabs control of the base's motors to keep it in the same place.  This lets the
  # light stripper get another look at a potentially interesting objects."  Bored, it
  # disregards sightings (the `recent` monostable is not set while `bored` runs).
  module stare -> translate, rotate {
    when recent
    output translate = hold
    output rotate = hold
  }

  # TAIL: "watches for the hand to be in the parked position with the fingers closed.
  # When this first occurs, TAIL directs the robot to ballistically turn around to face
  # the opposite direction."  Ballistic: a pulse of half a turn at the base's 25 deg/s.
  module tail -> rotate {
    param turn = 7200 ms
    mode pulse for turn set when rise(at_home and closed)
    when mode
    output left
  }
}

level Lock {
  # TUCK: "freezes the arm if the base has advanced or retreated recently" -- it reads
  # the base's translate wire (a tap) through a monostable.  When APPROACH falls quiet
  # "this causes TUCK to relinquish its hold on the arm resource, effectively signalling
  # the arm through the world that it is time for it to extend".
  module tuck -> arm {
    param recent = 2 s
    mode retrig for recent set when translate != Drive.hold
    when mode
    output stop
  }

  # POINT: "prohibits any movement of the base unless the robot's hand is at its home
  # location" -- so the arm, once out, is never sideswiped through things.
  module point -> translate, rotate {
    when not at_home
    output translate = hold
    output rotate = hold
  }
}

# Figure 4-15: Lock above Seek on the base; within Seek, ALIGN and APPROACH over STARE
# ("the lowest priority behavior is STARE").  Against navigation: POINT above everything
# (the arm out, nothing may move the base); TAIL's ballistic turn under TWIST only (it
# turns on the spot; cut short it would leave the robot facing the table it has just
# cleared); ALIGN, APPROACH and STARE under Avoid ("The light striper tells the robot to
# advance but the robot's proximity sensors detect an obstacle ahead and enforce a
# stop", §4.3) and over the wandering of Thigmo and TREK, which STARE is there to block
# ("STARE's purpose is to block any such commands which are not part of the robot's can
# centering routine").  Thigmo's LIMBO ("something in sight but nothing in the front
# half": the wall behind a robot facing a desk) is under them: over APPROACH it stopped
# the robot 35" short of a can on a desk, and the arm groped short of it.
# APPROACH's agents: "Since the visual preprocessing we currently perform will activate
# only a single module, the details of this network do not matter" -- the array in order.
translate <+ point
translate <+ approach > stare below Avoid
rotate <+ point
rotate <+ tail below twist
rotate <+ align > stare below Avoid
