# One body in one world (issue 20): a small circuit that drives the base, the arm and the
# hand together.  It turns the base left once (the 5 deg minimum turn of §3.6); once the
# striper has seen a can it raises the hand clear of the table, reaches out, comes down
# until the finger beam breaks, grasps (GRAB, §3.3), lifts the can and backs away with
# it.  Not a behaviour of TR 1151: a test of the body (tests/world_body).
circuit reach
clock 20 Hz

type CanReport = record { seen : bit, x : u8, y : u8, disparity : u8 }
sensor arm_x : u8 unit 0.25 in @ 14.3 Hz  # fingertip centre forward of the body
sensor arm_y : u8 unit 0.25 in @ 14.3 Hz  # fingertip height above the floor
sensor beam : bit @ 9.8 Hz
sensor sep : u7 unit 0.0625 in @ 14.3 Hz  # finger separation
sensor can : CanReport                    # the striper's report, once per sweep

type Turn = enum { left, right, hold }
type Drive = enum { forward, back, hold }
type Move = enum { stop, up, down, out, in }
type Fingers = twowire { open, close }

actuator rotate : Turn idle hold
actuator translate : Drive idle hold
actuator arm : Move idle stop
actuator hand : Fingers idle none

param reach : u8 = 80                            # how far out to reach before coming down (1/4": 20 in)
param clear : u8 = 140                           # hand height to reach out at (1/4": 35 in)
param lifted : u8 = 152                          # carry height (1/4": 38 in)
signal settled = held(1, 1 s)                    # the turn is over
monostable sighted for 60 s set when can.seen    # the striper has seen a can
signal holding = held(beam, 2 s) and sep < 3 in  # fingers closed on something for a while

module turn -> rotate {
  when not held(1, 200 ms)
  output left
}

module rise -> arm {
  when settled and sighted and arm_x < reach and arm_y < clear
  output up
}

module extend -> arm {
  when settled and sighted and arm_x < reach and arm_y >= clear
  output out
}

module descend -> arm {
  when settled and arm_x >= reach and not beam
  output down
}

module wait -> arm {
  when beam
  output stop
}

module lift -> arm {
  when holding and arm_y < lifted
  output up
}

module carry -> translate {
  when holding and arm_y >= lifted
  output back
}

module grab -> hand {
  output if beam then close else open
}

arm <- lift > wait > descend > extend > rise
