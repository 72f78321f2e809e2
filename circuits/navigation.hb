# Herbert's tactical navigation (AI-TR 1151 §5.2, figure 5-5, lower three levels):
# Stall (TREK, STUCK, TWIST; UNSTICK added), Avoid (BLOCK, VEER; PERSIST, UNWEDGE, BRAKE
# and SHY added) and Thigmo (LIMBO, RETRACE, HUG; SEEK added).
# Between the urge to avoid obstacles and the urge to stay within sight of them the
# robot follows walls at a set distance (figures 5-9, 5-10).  See docs/navigation.md.
circuit navigation
clock 20 Hz

import "devices/herbert.hb"  # the IR rings, stalled; translate (Drive), rotate (Turn)

# ------------------------------------------------------------------ IR clean-up (fig. 5-7)
# OR the vertically aligned pairs: the top ring fills in what the bottom ring misses.
signal raw = ir_bottom | ir_top
# A reading counts only when an adjacent sensor corroborates it: bright-light false
# triggers and cosine drop-outs are angularly localised (figure 5-7 right).
signal near = ir_bottom_near | ir_top_near
# ... or, for the forward two, when it is close (the nearest range bin): a post, a bin or
# a door leaf's edge fills one beam only, and pruned it was not there for BLOCK and VEER
# until the robot touched it (not in TR 1151; docs/navigation.md, "Generated layouts").
# Not the flanks: in a 26" doorway sensors 1 and 14 read both jambs close.
const FRONT2 = 0b1000000000000001  # sensors 0 and 15: "the forward two sensor positions"
signal seen = (raw & (rotl(raw, 1) | rotr(raw, 1))) | (near & FRONT2)

# Sectors of figure 5-9.  Avoid reads the cleaned map `seen`; Thigmo reads `raw` (the
# plain OR of figure 5-7 left, "adequate for most purposes"): seeking needs every hint
# of an edge, and a wall's end is often seen by one sensor only.
const FRONT4 = 0b1100000000000011      # sensors 0, 1, 14, 15: the front quadrant (VEER)
const FRONT_HALF = 0b1111000000001111  # sensors 0..3, 12..15
const LEFT_SIDE = 0b0000000011111111   # sensors 0..7
const RIGHT_SIDE = 0b1111111100000000  # sensors 8..15
param hug_front : u16 = 0xe007         # HUG's "front portion": the front 6 sensors (see HUG)
signal in_quadrant = (seen & FRONT4) != 0
# A reading no neighbour corroborates: something small (a corner, a post, a leaf's edge).
signal lone = raw & ~(rotl(raw, 1) | rotr(raw, 1))
# ... and a lone reading just abeam (4, 11): a small thing being circled (SHY_POINT), so
# that HUG turns toward it while TREK drives, not in place (not in TR 1151).  Off by
# default: -P circle_points=1 turns SHY_POINT and this on (docs/navigation.md: convex
# corners passed at 6 in instead of 3, but door.toml passed 8/20 instead of 13/20).
param circle_points : bit = 0
signal in_front_half = (raw & FRONT_HALF) != 0 or (circle_points == 1 and (lone[4] or lone[11]))
signal open_zone = raw == 0
# A face close on one flank and ahead of abeam: sensor 1 or 2 at the nearest bin, or 3
# when 2 sees the same thing (a face running forward, not a jamb or a corner abeam).
signal near_left = near[1] or near[2] or (near[3] and raw[2])
signal near_right = near[14] or near[13] or (near[12] and raw[13])
signal between = near_left and near_right                 # in a doorway: both jambs close
signal behind = near[6] or near[7] or near[8] or near[9]  # something close behind (UNWEDGE)

# VEER's free-space map (§5.2): grow every obstacle by one sensor position on each side,
# then remove lone pixels of free space; what is left are gaps the robot fits through.
signal grown = grow(seen)
signal gaps = ~grown
signal free = gaps & (rotl(gaps, 1) | rotr(gaps, 1))

# A stall that began within 10 s of the end of the previous one (TWIST_MORE).
monostable unstalled for 10 s set when fall(stalled)
monostable restalled for 12 s set when rise(stalled) and unstalled

level Stall {
  # TREK: the primary source of motion; constantly urges the robot forward.
  module trek -> translate {
    output forward
  }

  # STUCK: the base exerts itself but the robot does not move (an obstacle the IRs
  # missed, figure 5-2): back up for a while.
  # Only a stall while driving forward (or standing) sets it: a stall while backing is
  # the robot backing into something, and backing on then scraped it along a wall.
  module stuck -> translate {
    param backup = 1500 ms
    mode retrig for backup set when stalled and translate != back
    when mode
    output back
  }

  # UNSTICK (not in TR 1151): stalled while backing up -- it backed into something the
  # rear beams did not stop it for -- so drive forward for a while instead.
  module unstick -> translate {
    param ahead = 1 s
    mode retrig for ahead set when stalled and translate == back
    when mode
    output forward
  }

  # TWIST: waits for the robot to start backing up, then turns it briefly right so the
  # next advance misses the barricade.  It cannot read STUCK (§1.3); it sees the backing
  # start through the world: the stall clears the moment the drive reverses.  A pulse:
  # not retriggerable, a fixed jog.
  module twist -> rotate {
    param jog = 800 ms
    mode pulse for jog set when fall(stalled)
    when mode
    output right
  }

  # TWIST_MORE (not in TR 1151): the same jog, three times as long, when this stall
  # began less than 10 s after the last one ended: the short jog did not miss the
  # barricade (a desk top above both rings, met again and again, figure 5-2).
  module twist_more -> rotate {
    param jog = 2400 ms
    mode pulse for jog set when fall(stalled) and restalled
    when mode
    output right
  }
}

level Avoid {
  # BLOCK: the robot cannot pass an aperture less than 3 IR readings wide, so it stops
  # when either forward sensor, or both of the adjacent ones, are blocked -- in the
  # cleaned map, like VEER: a stop that VEER cannot see is a deadlock nothing breaks.
  module block -> translate {
    when seen[0] or seen[15] or (seen[1] and seen[14])
    output hold
  }

  # VEER: applicable when anything is in the front quadrant; the transfer function is a
  # space table (figure 5-6): one turning agent per pixel of the free-space map, those on
  # the left saying "go left", those on the right "go right".  The fixed suppression
  # network below lets the free pixel nearest the front win.  Each agent stretches its
  # own vote for `hold` (a retriggerable mode memory, figure 2-4): a wall seen at a
  # glancing angle "sparkles" in and out of the front beams, and a 0.2 s jog per flash
  # (the base's 5 deg minimum turn) does not turn the robot off a converging course.
  # The vote is kept even if its pixel fills meanwhile: at a door's mouth, with a jamb
  # flickering on each side, votes cleared that way had the robot swing left and right
  # on the spot for the rest of the run.
  module veer[i in 0..15] -> rotate {
    param hold = 1 s
    mode retrig for hold set when in_quadrant and free[i]
    when mode or (in_quadrant and free[i])

    output if i < 8 then left else right
  }

  # PERSIST (not in TR 1151): once the robot has stood still for 1.5 s (translate holds)
  # with something in the front quadrant, keep turning the way it was turning.  (Without
  # the 1.5 s, every brief BLOCK stop turned the robot on, and on the course it missed
  # the narrow corridor: 11/20 reached instead of 18/20.)  VEER's nearest free pixel flips from
  # side to side as the robot turns in a concave corner or a door's mouth (the jamb, the
  # leaf and the wall take turns in the beams), and the robot swung +-15 deg for the rest
  # of the run; TR 1151's robot "rotated back and forth a number of times before finding
  # a clear direction of travel" -- and found one.  Each reads the rotate wire through a
  # 300 ms mode memory (a register, so not a cycle), as TUCK watches the base.
  module persist_left -> rotate {
    param keep = 300 ms
    mode retrig for keep set when rotate == left
    when mode and in_quadrant and held(translate == hold, 1500 ms)
    output left
  }

  module persist_right -> rotate {
    param keep = 300 ms
    mode retrig for keep set when rotate == right
    when mode and in_quadrant and held(translate == hold, 1500 ms)
    output right
  }

  # UNWEDGE: stood still for 5 s (BLOCK, BRAKE or LIMBO holding translate): back up for
  # a while, as STUCK does after a stall.  A robot wedged in a corner or against a jamb
  # is not stalled -- nothing drives it forward -- so STUCK never fires; turning in place
  # alone does not free a body that is a couple of inches off the line through a door.
  module unwedge -> translate {
    param backup = 1500 ms
    mode pulse for backup set when held(translate == hold, 5 s) and not behind
    when mode
    output back
  }

  # BRAKE: a face that close on one flank, ahead of abeam, is one the robot would
  # scrape driving on while SHY (or VEER) turns it away, so it stops and turns in place
  # (a disc turning on the spot touches nothing).  Not with both flanks close: that is
  # a doorway, and the way through is forward.
  module brake -> translate {
    when (near_left or near_right) and not between
    output hold
  }

  # SHY: "if the robot is too close, VEER will reorient it outward" (figure 5-10: it
  # "shies away").  VEER sees only the front quadrant.  Following the leading edge at
  # the gray sensors (56 deg) is an inward spiral round a convex corner (a box line's
  # end, a door jamb), and the corner passes along the flank in the dead zones between
  # beams.  So a front-half flank sensor 1..3 (left) or 12..14 (right) at its nearest
  # range bin turns the robot away from that side.  (Not 4 and 11: what is behind
  # abeam recedes as the robot drives, and shying from it fought HUG.)  Agent i watches
  # the pair i, 15 - i; the pair nearest the nose wins, and within a pair the left flank
  # (turn right, as VEER).
  module shy[i in 1..3] -> rotate {
    when near[i] or near[15 - i]

    output if near[i] then right else left
  }

  # SHY_POINT (not in TR 1151; only with -P circle_points=1): a lone reading on a front flank (sensors 1..3, 12..14)
  # turns the robot away, as SHY does at the nearest bin.  Behind it (sensor 4, 11)
  # HUG turns it back: the robot keeps a small thing abeam (90 deg) instead of at the
  # gray sensors, and circles it at the distance it had instead of spiralling in.
  module shy_point[i in 1..3] -> rotate {
    when circle_points == 1 and (lone[i] or lone[15 - i])

    output if lone[i] then right else left
  }
}

# The robot backed up a moment ago (RETRACE, STUCK or UNWEDGE: any `back` on translate).
param retrace_wait = 4 s  # -P retrace_wait=50ms (one tick): the seed's RETRACE, after every loss
monostable backed for retrace_wait set when translate == back

level Thigmo {
  # LIMBO: something in sight but nothing in the front half: the robot is driving away
  # from the only thing in sight.  Stop before it is lost.  (With nothing in sight at
  # all RETRACE backs up once, SEEK turns toward where something was, and then TREK
  # bumbles on until something turns up.)
  module limbo -> translate {
    when not open_zone and not in_front_half

    output hold
  }

  # RETRACE: all readings vanished at once (a sharply convex corner): back up for a
  # while to re-establish contact.  Entering an open zone means losing contact that had
  # lasted a while: a bright-light false trigger that comes and goes in open space is
  # not contact, and backing up after each one left the robot rocking on the spot.
  module retrace -> translate {
    param backup = 1 s
    mode pulse for backup set when fall(held(not open_zone, 500 ms)) and not backed
    when mode
    output back
  }

  # HUG: nothing in the front portion (the front 6 sensors): turn toward the closest
  # object, a space table over the back 10 sensors whose agents are active where
  # something is seen; the leading edge (nearest the front) wins.  "Nothing in the front
  # portion" is judged on the cleaned map, as the Avoid level judges: one beam reaching
  # through a doorway to the far side is not an object ahead, and when it kept HUG
  # quiet the robots followed the far side past the door (door 38 -> 51 of 60 seeds).  With the edge at
  # sensor 3 or 12 HUG turns while TREK drives, so a robot too far from a wall
  # "spirals inward" (figure 5-10); behind that LIMBO stops it and HUG turns in place.
  # (-P hug_front=0xf00f makes the front portion the front half: HUG then turns only
  # in place; docs/navigation.md has both sets of figures.)
  module hug[i in 3..12] -> rotate {
    when (seen & bits16(hug_front)) == 0 and raw[i]

    output if i < 8 then left else right
  }

  # SEEK: all readings gone (an open zone) though something was in sight a moment ago:
  # stand still and turn toward the side it was on.  RETRACE's backing up alone seldom
  # brought a wall's end back into view: a jamb is a 4 in face and two corners, and
  # the robots drove on past the doorway with nothing in sight.  Two monostables
  # remember which side saw something last (as QUENCH's pair does, §3.6); with both,
  # the right-hand one wins, as in VEER's ties.
  module seek_stop -> translate {
    param memory = 2 s
    mode retrig for memory set when not open_zone
    when mode and open_zone
    output hold
  }

  module seek_left -> rotate {
    param memory = 2 s
    mode retrig for memory set when (raw & LEFT_SIDE) != 0
    when mode and open_zone
    output left
  }

  module seek_right -> rotate {
    param memory = 2 s
    mode retrig for memory set when (raw & RIGHT_SIDE) != 0
    when mode and open_zone
    output right
  }
}

# Figure 5-5's suppressor network.  The Stall level's recovery reflexes (STUCK, TWIST)
# act only after the base has physically met something the IR levels missed, so they
# dominate; above TREK, Thigmo's RETRACE subsumes Avoid on translation (it must back the
# robot out through the stops of BLOCK, BRAKE and LIMBO, and SEEK waits for its backing
# to end).  The stops all send `hold`, so their order does not change the command; LIMBO
# is under BLOCK and BRAKE so that a level added between Avoid and Thigmo (vision.hb's
# Seek: "the robot's proximity sensors detect an obstacle ahead and enforce a stop",
# §4.3) goes under Avoid's stops and over LIMBO's.  On rotation VEER and HUG are never applicable together; SHY sits between them:
# turning away from a flank that close beats turning toward it; SEEK acts only when
# nothing at all is in sight.
# Space tables: nearest the front first, the right-hand agent of each symmetric pair
# first.  Figure 5-6 (agents 2 and 14 free, agent 2 wins, the robot turns right) numbers
# its ring differently; here the two nearest free pixels either side of the nose are
# 2 (56 deg left) and 13 (56 deg right), and 13 wins: the robot turns right, as in the
# seed (tests/test_navigation_tables.py).
translate <- stuck > unstick > unwedge > retrace > block > brake > limbo > seek_stop > trek
rotate <- twist_more > twist > persist_right > persist_left
    > veer[15, 0, 14, 1, 13, 2, 12, 3, 11, 4, 10, 5, 9, 6, 8, 7] > shy[1, 2, 3] > shy_point[1, 2, 3]
    > hug[12, 3, 11, 4, 10, 5, 9, 6, 8, 7] > seek_right > seek_left
