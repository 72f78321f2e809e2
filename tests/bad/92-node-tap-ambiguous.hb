# a node tap on a module that dominates a node on each wire of a split two-wire bundle
circuit bad
type Turn = twowire { left, right }
sensor a : bit
sensor b : bit
actuator turn : Turn idle none
actuator lamp : bit idle 0
module l1 -> turn { when a output left }
module l2 -> turn { when b output right }
turn.left <- suppress(l2.left, l1.left)
turn.right <- suppress(l2.right, l1.right)
module watch -> lamp { output turn@l2 == left }
