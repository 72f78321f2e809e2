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

# ------------------------------------------------------------------ arm (§3.2, §3.4-3.5)
sensor ir_left : bit @ 9.8 Hz     # left crossed hand IR: mounted on the left, looks right (figure 3-5)
sensor ir_right : bit @ 9.8 Hz    # right crossed hand IR
# figure 3-11: the only spatial knowledge the arm's behaviours use
sensor at_home : bit @ 14.3 Hz       # the ~4" square parking zone in front of the body
sensor in_yard : bit @ 14.3 Hz       # the looser zone round it: the arm is parked
sensor above_home : bit @ 14.3 Hz    # half-plane: higher than home
sensor beyond_home : bit @ 14.3 Hz   # half-plane: farther out than home
sensor beyond_space : bit @ 14.3 Hz  # past the workspace's far edge
sensor above_space : bit @ 14.3 Hz   # near the top of the workspace
sensor in_space : bit @ 14.3 Hz      # past the farther of the two inner boundaries
sensor behind_space : bit @ 14.3 Hz  # nearer the body than the inner edge
sensor arm_stopped : bit  # §3.5's motion predicate: moved < 1/2" in the last ~5 s

# figure 3-10's ten directions (world/arm.py gives their vectors); stop is EGYPT's
type Direction = enum { stop, up, down, out, in, up_out, up_in, down_out, down_in, skim, diagonal }
actuator arm : Direction idle stop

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

# ------------------------------------------------------------------ fingers (§3.2)
sensor sep : u7 unit 0.0625 in @ 14.3 Hz       # finger separation, 1/16" counts (TAIL: fingers closed)

# ------------------------------------------------------------------ laser striper (§4.2)
# "I see a soda can at (110, 15, 60)": the image coordinates of the can's bottom (scan
# line, laser deflection) and a typical raw disparity; one report per sweep (32/30 s).
type CanReport = record { seen : bit, x : u8, y : u8, disparity : u8 }
sensor can : CanReport @ 0.9375 Hz
