# E0411: thirteen modules mixed by augmentation: the winner wire would need 2**13 labels
circuit many
clock 10 Hz
sensor s : bits[13]
actuator lamp : bit idle 0
module m0 -> lamp { when s[0] output 1 }
module m1 -> lamp { when s[1] output 1 }
module m2 -> lamp { when s[2] output 1 }
module m3 -> lamp { when s[3] output 1 }
module m4 -> lamp { when s[4] output 1 }
module m5 -> lamp { when s[5] output 1 }
module m6 -> lamp { when s[6] output 1 }
module m7 -> lamp { when s[7] output 1 }
module m8 -> lamp { when s[8] output 1 }
module m9 -> lamp { when s[9] output 1 }
module m10 -> lamp { when s[10] output 1 }
module m11 -> lamp { when s[11] output 1 }
module m12 -> lamp { when s[12] output 1 }
lamp <- augment(m0, augment(m1, augment(m2, augment(m3, augment(m4, augment(m5, augment(m6, augment(m7, augment(m8, augment(m9, augment(m10, augment(m11, m12))))))))))))
