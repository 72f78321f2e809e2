# Herbert's devices (AI-TR 1151 chapters 3-5): every sensor and actuator resource of
# the robot, and the command types they share, declared once.  Each subsystem file
# (hand.hb, navigation.hb, ...) imports this file and uses the devices it needs; the
# ones it does not use are not part of its circuit (docs/language.md, "Composing a
# robot").  No clock here: the importing circuit's clock governs.
circuit devices

# ------------------------------------------------------------------ hand (§3.3)
type Fingers = twowire { open, close }  # open/close wires: 01 squeeze, 10 draw apart, 11 stay, 00 don't care

sensor beam : bit @ 9.8 Hz      # infrared beam across the back of the fingers
sensor tips : bits[4] @ 9.8 Hz  # the four fingertip switches
sensor wrist : bit @ 9.8 Hz     # backward torque on the finger assembly
sensor force : s8 @ 14.3 Hz     # grip force from the finger servo error, 0.1 lb a count: + squeezing

actuator hand : Fingers idle none

# ------------------------------------------------------------------ base (§5.1)
# The body IR rings.  Bit i is the sensor at (i + 0.5) * 22.5 deg counter-clockwise
# from straight ahead: bits 0 and 15 are the forward pair, 0..7 the left side, 8..15
# the right.  The top ring's 0 and 15 are behind the hand (always 0).
sensor ir_bottom : bits[16]  # ~2 ft
sensor ir_top : bits[16]     # ~1 ft
# The same rings' nearest range bin (signal at least 4x the detection level: about a
# quarter of a sensor's range, closer for dark surfaces).  TR 1151 uses only the
# outermost limit; BRAKE and SHY in navigation.hb are the only readers of these
# (docs/navigation.md).
sensor ir_bottom_near : bits[16]
sensor ir_top_near : bits[16]
sensor stalled : bit  # the base is driving but the robot is not moving (§5.1)

type Drive = enum { forward, back, hold }
type Turn = enum { left, right, hold }
actuator translate : Drive idle hold
actuator rotate : Turn idle hold

# ------------------------------------------------------------------ compass (§5.3)
sensor compass : u8 unit 1.40625 deg @ 10 Hz  # bearing clockwise from north, 256 counts a turn

# ------------------------------------------------------------------ arm (§3.2, figure 3-11)
# What the Seek and Lock levels (vision.hb) read and drive; world/hand_sensors.py has the
# encodings and rates.
sensor at_home : bit @ 14.3 Hz                 # the hand is parked (figure 3-11's AT-HOME)
sensor sep : u7 unit 0.0625 in @ 14.3 Hz       # finger separation, 1/16" counts
type Direction = enum { stop, up, down, out, in, up_out, up_in, down_out, down_in, skim, diagonal }
actuator arm : Direction idle stop             # hand velocity direction (figure 3-10)

# ------------------------------------------------------------------ laser striper (§4.2)
# "I see a soda can at (110, 15, 60)": the image coordinates of the can's bottom (scan
# line, laser deflection) and a typical raw disparity; one report per sweep (32/30 s).
type CanReport = record { seen : bit, x : u8, y : u8, disparity : u8 }
sensor can : CanReport @ 0.9375 Hz
