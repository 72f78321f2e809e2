# navigation.hb with graded arbitration on rotation (TR 1151 §6.4; docs/graded.md): the
# same sensing, the same translate network, but the turning agents send strengths and
# are fused by valve suppressors instead of switched suppressors, and the base turns at
# a rate (D = L - R times its turn speed) instead of left / right / hold.
# VEER, SHY and HUG are graded agents (strength grows with the bearing of what they turn
# toward or away from; VEER's vote is a peak-follower mode memory that ramps down); the
# Stall level's reflexes, PERSIST and SEEK send full strength, so they act exactly as
# they do through switched suppressors (a dominant at strength 1 replaces the inferior).
# Each side of a space table is one agent (the nearest pixel chooses its strength), not
# one per pixel: a chain of valves names every module it mixes, and 40 would need 2**40
# winner labels (E0411).  SHY_POINT (off by default in navigation.hb) is left out.
circuit navigation_graded
clock 20 Hz

import "devices/herbert.hb"  # the IR rings, stalled; translate (Drive)

# The graded turn: two unary bundles, D = left - right drives the base's rotation rate
# (world/robots/herbert.toml binds steer to base.rotate; docs/graded.md).
type Steer = graded { left, right }
actuator steer : Steer idle 0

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
signal in_front_half = (raw & FRONT_HALF) != 0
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

# ------------------------------------------------------------------ graded space tables
# The nearest free pixel on each side of the nose (VEER) and the nearest seen pixel on
# each side behind the front portion (HUG), as a distance k from the nose: pixel k on
# the left, 15 - k on the right; 16 when there is none.  A pixel k is at
# (k + 0.5) * 22.5 deg off the nose.
signal free_left = first(free & LEFT_SIDE)
signal free_right = if free[15] then 0 else if free[14] then 1 else if free[13] then 2
    else if free[12] then 3 else if free[11] then 4 else if free[10] then 5 else if free[9] then 6
    else if free[8] then 7 else 16
signal edge_left = first(raw & 0x00f8)  # sensors 3..7
signal edge_right = if raw[12] then 3 else if raw[11] then 4 else if raw[10] then 5
    else if raw[9] then 6 else if raw[8] then 7 else 16
signal hug_quiet = (seen & bits16(hug_front)) == 0
param hug_span : u8 = 8  # HUG's strength: (2k + 1) / hug_span (see HUG)

level Stall {
  # TREK, STUCK, UNSTICK: as in navigation.hb.
  module trek -> translate {
    output forward
  }

  module stuck -> translate {
    param backup = 1500 ms
    mode retrig for backup set when stalled and translate != back
    when mode
    output back
  }

  module unstick -> translate {
    param ahead = 1 s
    mode retrig for ahead set when stalled and translate == back
    when mode
    output forward
  }

  # TWIST, TWIST_MORE: the same jogs at full strength (they replace whatever is below).
  module twist -> steer {
    param jog = 800 ms
    mode pulse for jog set when fall(stalled)
    when mode
    output right(1)
  }

  module twist_more -> steer {
    param jog = 2400 ms
    mode pulse for jog set when fall(stalled) and restalled
    when mode
    output right(1)
  }
}

level Avoid {
  module block -> translate {
    when seen[0] or seen[15] or (seen[1] and seen[14])
    output hold
  }

  # VEER, graded: one agent a side.  Its utility is the bearing of the nearest free
  # pixel on its side, (k + 1) / 4 for k = 0..3 and 1 beyond: a gap just off the nose
  # is a nudge, one abeam a full-rate turn.  The vote is a peak-follower mode memory
  # (§6.4): it follows a rise at once and ramps down over `hold` after the pixel
  # fills, instead of holding a full-strength vote for 1 s.  As in navigation.hb the
  # right-hand agent dominates a tie; through a valve the left one's vote still leaks
  # through in proportion to 1 - (the right's strength).
  module veer_right -> steer {
    param hold = 1 s
    let u = if in_quadrant and free_right < 8 and free_right <= free_left then frac(free_right + 1, 4)
        else 0
    mode peak for hold set when u
    when mode > 0 or u > 0
    output right(max(mode, u))
  }

  module veer_left -> steer {
    param hold = 1 s
    let u = if in_quadrant and free_left < 8 and free_left < free_right then frac(free_left + 1, 4)
        else 0
    mode peak for hold set when u
    when mode > 0 or u > 0
    output left(max(mode, u))
  }

  # PERSIST: as in navigation.hb, reading which bundle of the turn is the stronger.
  module persist_left -> steer {
    param keep = 300 ms
    mode retrig for keep set when steer.left > steer.right
    when mode and in_quadrant and held(translate == hold, 1500 ms)
    output left(1)
  }

  module persist_right -> steer {
    param keep = 300 ms
    mode retrig for keep set when steer.right > steer.left
    when mode and in_quadrant and held(translate == hold, 1500 ms)
    output right(1)
  }

  module unwedge -> translate {
    param backup = 1500 ms
    mode pulse for backup set when held(translate == hold, 5 s) and not behind
    when mode
    output back
  }

  module brake -> translate {
    when (near_left or near_right) and not between
    output hold
  }

  # SHY, graded: a flank sensor 1..3 (12..14) at its nearest range bin turns the robot
  # away at strength 1, 0.75, 0.5 (the nearer the nose, the harder).  Both flanks send
  # at once, one bundle each: D = left - right, a face on each side cancels.
  module shy -> steer {
    let r : graded = if near[1] then 1 else if near[2] then 0.75 else if near[3] then 0.5 else 0
    let l : graded = if near[14] then 1 else if near[13] then 0.75 else if near[12] then 0.5 else 0
    when r > 0 or l > 0
    output Steer(l, r)
  }
}

param retrace_wait = 4 s
monostable backed for retrace_wait set when translate == back

level Thigmo {
  # LIMBO, RETRACE: as in navigation.hb.
  module limbo -> translate {
    when not open_zone and not in_front_half

    output hold
  }

  module retrace -> translate {
    param backup = 1 s
    mode pulse for backup set when fall(held(not open_zone, 500 ms)) and not backed
    when mode
    output back
  }

  # HUG, graded: nothing in the front portion; turn toward the nearest seen sensor
  # behind it at a rate proportional to its bearing, (2k + 1) / hug_span: with 8, the
  # bearing / 90 deg, full rate from sensor 4 (11) back.  (With 16, bearing / 180 deg,
  # the robot standing in LIMBO turned so slowly that the edges on its two sides took
  # turns and it rocked on the spot: 5 of 10 tuning layouts locked, against 1 with 8;
  # docs/graded.md.)  The right-hand agent dominates, as in the switched space table.
  module hug_right -> steer {
    when hug_quiet and edge_right < 8 and edge_right <= edge_left
    output right(frac(2 * edge_right + 1, hug_span))
  }

  module hug_left -> steer {
    when hug_quiet and edge_left < 8
    output left(frac(2 * edge_left + 1, hug_span))
  }

  # SEEK: as in navigation.hb, at full strength.
  module seek_stop -> translate {
    param memory = 2 s
    mode retrig for memory set when not open_zone
    when mode and open_zone
    output hold
  }

  module seek_left -> steer {
    param memory = 2 s
    mode retrig for memory set when (raw & LEFT_SIDE) != 0
    when mode and open_zone
    output left(1)
  }

  module seek_right -> steer {
    param memory = 2 s
    mode retrig for memory set when (raw & RIGHT_SIDE) != 0
    when mode and open_zone
    output right(1)
  }
}

# Translation: figure 5-5's suppressor network, as in navigation.hb.  Rotation: the same
# order of precedence, each `>` a valve (D = D2 + D1 (1 - S2), S = S2 + S1 (1 - S2)).
translate <- stuck > unstick > unwedge > retrace > limbo > block > brake > seek_stop > trek
steer <- twist_more > twist > persist_right > persist_left > veer_right > veer_left > shy
    > hug_right > hug_left > seek_right > seek_left
