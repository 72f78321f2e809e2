# docs/language.md's worked example ("Composing a robot"): a level in its own file over
# the hand of hand.hb, with no edit to hand.hb
circuit homing
import "../../circuits/hand.hb"  # the hand, its sensors, its chain excess > ... > grab > claw

level Homing {
  module lost -> hand {
    param hold = 5 s
    mode retrig for hold set when beam and wrist
    when mode
    output close
  }
}
hand <+ lost below deposit  # excess > crush > spread > deposit > LOST > grab > claw
