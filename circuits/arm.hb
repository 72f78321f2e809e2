# Herbert's arm controller (AI-TR 1151 §3.4-3.5, figure 3-8): 14 behaviours in four
# levels over the hand of hand.hb.  Local snatches a can the crossed hand IRs see; Skim
# finds a surface and hops along it; Park deploys the arm from home and brings it back;
# Path lifts a can clear of the clutter before bringing it home.
#
# The commands are figure 3-10's ten directions (type Direction), the spatial knowledge
# figure 3-11's eight position predicates and the motion predicate of §3.5.  Figure 3-8
# (the priorities) is not in the stored text: each ordering in the chain at the end is
# derived from a sentence of §3.4-3.5, quoted beside it.  See docs/arm.md.
circuit arm
clock 100 Hz  # the hand's (hand.hb): the Cradle loop needs it; hand sensors update at 9.8 Hz, the mutant at 14.3 Hz

import "hand.hb"  # Grip and Cradle; the devices (beam, tips, wrist, the hand IRs, the predicates)

signal both_ir = ir_left and ir_right
signal one_ir = ir_left != ir_right

# OVER's (and EXTEND's) trigger: both IRs, and then either of them until neither sees --
# "OVER first raises the hand until the IR signal disappears" (§3.4).  Stopping when the
# first IR let go left the palm (1.2" below the IR heads) under the can's top, and EXTEND
# drove it into the can and knocked it over (docs/arm.md).  The monostable bridges one
# 100 Hz tick; it is retriggered while either IR is on.
monostable sighted for 10 ms set when both_ir or (sighted and (ir_left or ir_right))
signal hurdle = both_ir or sighted

level Local {
  # EGYPT: "freezes the arm in whatever awkward angular configuration it happens to be
  # in at the time" -- the zero-velocity default every other command overrides
  module egypt -> arm {
    output stop
  }

  # OVER: both front IRs see something: an ungraspable obstacle, raise the hand.  "OVER
  # first raises the hand until the IR signal disappears, then EXTEND gains control":
  # once both have seen it, OVER raises while either IR still does (`hurdle`).
  module over -> arm {
    when hurdle
    output up
  }

  # EXTEND: the IRs have seen something recently: drive straight out.  "OVER and EXTEND
  # have identical triggering conditions" (`hurdle`); the monostable moves the hand about
  # the farthest sensor range (4" at ~1.3"/s) after the IR signal has disappeared.
  module extend -> arm {
    param reach = 5 s
    mode retrig for reach set when hurdle
    when hurdle or mode
    output out
  }

  # BACK: one IR only (a laterally offset object): "briefly drives the hand backward and
  # down" -- a pulse of `hold` from the rising edge of the one-IR pattern.  Acting for as
  # long as one IR saw (follow = 1, the previous circuit) reversed every skimming approach
  # to a can near the plane in the one-IR band at the range's far edge (0.2-0.4" deep);
  # the motion predicate then ended the search.  Brief, the next approach goes on through
  # the band (the same IR still on: no new edge) until both IRs see it (docs/arm.md).
  module back -> arm {
    param hold = 500 ms
    param follow : u1 = 0
    mode retrig for hold set when rise(one_ir) or (one_ir and follow == 1)
    when (one_ir and follow == 1) or mode
    output down_in
  }

  # STOP: a rising or (depositing) falling edge of the finger beam locks the arm for
  # several seconds so that the fingers can close or open; using the edge keeps the hand
  # from being frozen forever by something between the fingers.  Long enough for the
  # motion predicate (sampled every 5 s) to see a whole still interval: that is what
  # starts HOME and hauls the can in (§3.5).
  module stop -> arm {
    param lock = 10 s
    mode pulse for lock set when rise(beam) or fall(beam)
    when mode
    output stop
  }
}

level Skim {
  # DESCEND: straight down to find a surface to explore.  Not while the arm is parked:
  # IN-YARD "is useful for behaviors which want to know whether the arm has been safely
  # parked yet" (§3.5) -- the gate is derived, not quoted.
  module descend -> arm {
    when not in_yard
    output down
  }

  # DIAGONAL: holding a can (the beam broken), descend with a slight outward component
  # matched to the workspace's diagonal, so the wrist rolls and the can is set down
  # rather than spiked
  module diagonal -> arm {
    when beam and not in_yard
    output diagonal
  }

  # BOUNCE: a tip switch: recoil upward, and keep recoiling for a while (the length of
  # the continuation sets the ~1/2" rise)
  module bounce -> arm {
    param rise_for = 400 ms
    mode retrig for rise_for set when tip
    when tip or mode
    output up
  }

  # SURFACE: after a contact, forward and slightly down; a watchdog: for a flat surface
  # the next contact retriggers it before it times out, over a gap it times out and
  # DESCEND takes over (figure 3-16).  4 s: a hop takes 2.6 s tip to tip; after a wrist
  # contact UNCRASH holds the first 1.5 s, and with 3 s the 1.5 s left did not carry a
  # hand whose palm had landed on a can's top far enough to bring the can between the
  # fingers before DESCEND put it down on the top again (docs/arm.md)
  module surface -> arm {
    param watchdog = 4 s
    mode retrig for watchdog set when tip or wrist
    when mode
    output skim
  }

  # UNCRASH: the wrist without the tips: the hand ran into something (or has just set a
  # can down): back away and rise
  module uncrash -> arm {
    param hold = 1500 ms
    mode retrig for hold set when wrist and not tip
    when (wrist and not tip) or mode
    output up_in
  }
}

level Park {
  # ENGARDE: after the arm has been parked a while, diagonally up to near the top of the
  # workspace, then straight out to the farther inner boundary (IN-SPACE); a refractory
  # period keeps it from restarting at once
  module engarde -> arm {
    param parked = 2 s
    param rest = 10 s
    mode retrig for 30 s set when held(at_home, parked) clear when in_space refractory rest
    when mode and not in_space
    output if above_space then out else up_out
  }

  # HOME: the hand has stopped away from home: retract along one of the four main
  # diagonals, for up to about a minute.  TR 1151's flaw kept: no satisfaction clause,
  # so the monostable is never reset and a parked hand is held at home until it expires.
  # "The decision to retract is based on the special motion predicate which is updated
  # every 5 seconds or so ... After a valid stop is detected": the stop is detected when
  # an update finds the hand stopped (`update = 1`: the predicate's rise).  Read as a
  # level (`update = 0`), a predicate still true from the hours the arm was parked
  # counted as a stop the moment ENGARDE lifted the hand out of its home zone, and HOME
  # took the arm back and held it for a minute: 6 of 34 ENGARDE starts in eight collect
  # trials (docs/creature.md; the grope experiment starts with no evidence and so never
  # met it).  On the update: 0 of 30.
  module home -> arm {
    param allow = 60 s
    param update : u8 = 1
    mode retrig for allow set when (if update == 1 then rise(arm_stopped) else arm_stopped) and not at_home
    when mode
    output if at_home then stop else if beyond_home then (if above_home then down_in else up_in)
        else (if above_home then down_out else up_out)
  }
}

level Path {
  # HOIST: on the same conditions as HOME, but first up to near the top of the
  # workspace, then straight back to its inner edge; outside the workspace it is silent
  # and HOME finishes the retraction
  module hoist -> arm {
    param allow = 60 s
    param update : u8 = 1  # as HOME's
    mode retrig for allow set when (if update == 1 then rise(arm_stopped) else arm_stopped) and not at_home
    when mode and not behind_space
    output if above_space then in else up
  }

  # EDGE: stop the hand beyond the far edge of the workspace (and hence retract)
  module edge -> arm {
    when beyond_space
    output stop
  }
}

# Figure 3-8's priorities, each from TR 1151's text:
#   hoist > home    "This is another case where a more specific behavior (HOIST)
#                   suppresses a general purpose behavior (HOME)."
#   home > edge     EDGE "stops the hand (and hence causes retraction)": the retraction
#                   it causes must be able to move the hand.
#   home > engarde  HOME "successfully parks the arm and then holds it at home for the
#                   remainder of the allotted time."
#   engarde > Skim  ENGARDE "helps the DESCEND behavior find a suitable surface" by
#                   placing the hand first.
#   edge > extend   EDGE "makes sure the hand does not go beyond the point where the
#                   HOIST strategy will operate properly."
#   stop > Local    STOP "locks the arm in the current configuration".
#   over > extend   "to assure the hand's safety we give the OVER module a higher priority"
#   extend > back   "the BACK module is inferior to the EXTEND module"
#   Local > Skim    skimming "hopefully brings a can within range of the IR sensors thus
#                   allowing the local grasping routine to run" -- except UNCRASH:
#   uncrash > extend  "if the robot continues to advance after UNCRASH terminates, the
#                   hand will prod the obstruction once again, but at a higher level":
#                   UNCRASH overrides whatever advances the hand, EXTEND included; with
#                   the hand beside a table's edge "the crossed IRs notice the table and
#                   then, with the aid of the wrist switch, the hand navigates back onto
#                   the top surface" (figure 3-15).  Under EXTEND, EXTEND held the hand
#                   against the table's side for its 5 s (docs/arm.md).  OVER stays
#                   above it (both raise the hand; the text orders neither).
#   uncrash > bounce > surface > diagonal > descend: BOUNCE "prevents the robot from
#                   jamming its fingers through table tops"; SURFACE leads until "DESCEND
#                   will take over once SURFACE times out"; "DIAGONAL ... overrides the
#                   more general purpose DESCEND"; UNCRASH's "backward component causes
#                   the finger beam sensor to clear the back edge of the can" after a
#                   deposit, when DIAGONAL would still press down.
#   egypt last      "The new command produced overrides this zero velocity default."
arm <- hoist > home > edge > engarde > stop > over > uncrash > extend > back > bounce > surface
    > diagonal > descend > egypt
