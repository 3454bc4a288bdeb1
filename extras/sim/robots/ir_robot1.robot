# gnbot carrying the Sharp sensor of ir_robot1.csv (inverse curve fitted 10..65 cm; the 78 and
# 100 cm points saw something other than the wall and are not used).
include gnbot.robot
name ir_robot1
ir.k_v_cm 21.35                     # (derived)
ir.c_v 0.171                        # (derived)
ir.peak_v 3.10                      # (derived)
ir.peak_cm 5                        # (derived)
ir.contact_v 1.95                   # (derived)
ir.noise_v 0.025                    # (derived)
