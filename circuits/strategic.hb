# Herbert's Strategic level (AI-TR 1151 §5.3, figures 5-5, 5-12, 5-13): ORIENT, BALK and
# LOST bring the robot home through doors by the compass, "like a migratory bird, to get
# home the robot always travels south".  Added into the hand's chain (hand.hb) and the
# tactical navigation's (navigation.hb) without editing either; the hand's closing
# prompts TAIL (vision.hb) to turn the robot round, "instead of generating a whole new
# set of behaviors for this case".  See docs/creature.md.
circuit strategic
clock 100 Hz  # the hand's

import "hand.hb"        # the hand's chain (LOST goes into it), sep
import "navigation.hb"  # the base's chains; raw (the OR of the two IR rings)

param home_vector : u8 = 128  # the home direction in compass counts: south

# heading relative to the home vector, -128..127 counts (1.40625 deg each)
signal off = s8(compass - home_vector)

# ---- the door detector.  "If there is both a narrow aperture (3-5 readings) and a wide
# aperture (> 8 readings), the robot has discovered a door.  The second clause in this
# definition was added to prevent the robot from responding inappropriately in close
# quarters, such as when traversing a corridor."  An aperture is a run of free (vacant) readings
# round the ring of the local IR scan (raw: figure 5-7 left).  rotl(x, 1)[i] is x[i-1],
# rotr(x, k)[i] is x[i+k]: bit i of `narrow3` is a run of exactly 3 free readings i..i+2
# with something seen at i-1 and at i+3.
signal vacant = ~raw
signal run3 = vacant & rotr(vacant, 1) & rotr(vacant, 2)
signal run5 = run3 & rotr(vacant, 3) & rotr(vacant, 4)
signal run9 = run5 & rotr(vacant, 5) & rotr(vacant, 6) & rotr(vacant, 7) & rotr(vacant, 8)
signal narrow3 = rotl(raw, 1) & run3 & rotr(raw, 3)
signal narrow4 = rotl(raw, 1) & run3 & rotr(vacant, 3) & rotr(raw, 4)
signal narrow5 = rotl(raw, 1) & run5 & rotr(raw, 5)
signal narrow = (narrow3 | narrow4 | narrow5) != 0
signal wide = run9 != 0
signal door = narrow and wide
# A door beside the robot (not in TR 1151): the narrow aperture spans the sensors abeam
# (3 and 4 on the left, 11 and 12 on the right), as an opening does in a wall the robot
# is following.  A concave corner's diagonal, the gap between a counter's face and a
# wall, a chair's legs, also make a narrow aperture beside a wide one, and in the office
# such places outnumbered real door arrivals 132 to 10 (six 300 s runs, the detector
# recomputed from their IR columns); with the aperture abeam, 30 to 5.  LOST, whose
# every false sighting sends an empty-handed robot home, reads this one; ORIENT and BALK,
# which act only on the way home, read `door`.
const N3_BESIDE = 0x0c0c  # a 3-reading run starting at 2, 3 (left) or 10, 11 (right)
const N4_BESIDE = 0x0e0e  # a 4-reading run starting at 1..3 or 9..11
const N5_BESIDE = 0x0f0f  # a 5-reading run starting at 0..3 or 8..11
signal beside = ((narrow3 & N3_BESIDE) | (narrow4 & N4_BESIDE) | (narrow5 & N5_BESIDE)) != 0
signal door_beside = beside and wide
# "Both behaviors are activated by the presence of a nearby door": the door is seen only
# now and then as the robot moves past it (the beams sparkle, §5.1), so a sighting is
# held for a moment (not in TR 1151: chosen).
param nearby = 1 s
monostable at_door for nearby set when door
monostable at_door_beside for nearby set when door_beside

# ---- inbound mode.  "Since this usually occurs immediately after the hand has grasped a
# can, these two behaviors monitor the separation of the fingers to determine whether it
# is time to go home": closed on a 2.6" can or on nothing (LOST's closing).
signal inbound = sep < 3 in
# "the alignment threshold used by BALK must be set fairly loose (e.g. +/- 30 degrees)"
signal aligned = off >= -21 and off <= 21
# ORIENT aims closer than BALK lets go (not in TR 1151: +-10 deg, twice the base's
# minimum turn), so the robot leaves the door pointing home, not 30 deg off it
signal on_course = off >= -7 and off <= 7
# "The tolerance on this test is set fairly broad (+/- 55 degrees)": the robot has come
# from the direction of home when it is heading within 55 deg of directly away from it
signal from_home = off > 88 or off < -88

level Strategic {
  # ORIENT: "attempt to align itself with the home vector as it passes through a door"
  module orient -> rotate {
    when at_door and inbound and not on_course
    output if off > 0 then left else right
  }

  # BALK: "prevents the robot from moving unless it is roughly in line with the home
  # vector"
  module balk -> translate {
    when at_door and inbound and not aligned
    output hold
  }

  # LOST: "every time the robot approaches a door the LOST behavior checks whether the
  # robot has come from the direction of home ... If the robot has approached a door from
  # the wrong direction, the LOST module forces the hand to close for a length of time.
  # ... At each door on the way home, the monostable inside LOST is reset and the hand
  # remains closed."  On the way home the robot heads toward home, so at every door it is
  # not coming from home and the monostable is renewed.  The length must span the walk
  # to the next door (not in TR 1151: 90 s chosen).  "Every time the robot approaches a
  # door" is one event per arrival: the rise of the held sighting `at_door`, not of each
  # flicker of the detector.  Standing at home just past the door (LIMBO's halt) the
  # robot keeps the door in view, and the raw detector flickers with the beams: on each
  # flicker's rise LOST was renewed and the empty hand stayed closed for good (office
  # seed 7, 300 s: 134 rises of `door`, 63 of `at_door` held 1 s, 12 held 4 s).  20 s
  # (chosen; TR 1151 gives "a length of time"): TAIL's 7.2 s half turn and ORIENT's turn
  # home at the same door, then the hand opens again.  With 90 s, every false sighting
  # kept the empty hand closed, and sightings disregarded, for a minute and a half (office,
  # seeds 1 and 2, 300 s: hand closed 266 and 129 s; with 20 s, 135 and 83 s).
  module lost -> hand {
    param hold = 20 s
    # renew = 1: the seed's renewal at every door on the way home.  0 (not in TR 1151):
    # LOST acts only outbound, with the fingers open -- carrying a can the fingers are
    # closed on it whatever LOST does; renewal only prolongs an empty hand's return, and
    # in the office furniture legs read as doors and kept renewing it.  Measured effect
    # mixed (300 s runs, changed together with SIGHT's settle: LOST drove the hand 248 ->
    # 183 s on seed 2, 247 -> 272 s on seed 7); docs/creature.md.
    param renew : u8 = 0
    # at_home (not in TR 1151): a robot whose arm is out stands still (POINT), so it is
    # approaching no door; the detector's flicker beside a counter closed the hand on
    # the arm's way to a can (office, seed 2).
    mode retrig for hold set when rise(at_door_beside) and at_home and not from_home and (renew == 1 or not inbound)
    when mode
    output close
  }
}

# "The commands generated by ORIENT and BALK override the Thigmo level of the controller
# but defer to the Avoid level."  LOST under DEPOSIT (a tactile stimulus still opens the
# hand at home) and over GRAB (which would open an empty hand).
rotate <+ orient above Thigmo
translate <+ balk below Avoid
hand <+ lost below deposit
