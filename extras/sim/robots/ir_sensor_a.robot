# gnbot carrying the Sharp sensor of ir_sensor_a.csv (inverse curve fitted 10..65 cm).
include gnbot.robot
name ir_sensor_a
ir.k_v_cm 21.31                     # (derived)
ir.c_v 0.152                        # (derived)
ir.peak_v 3.07                      # (derived)
ir.peak_cm 5                        # (derived)
ir.contact_v 1.73                   # (derived)
ir.noise_v 0.026                    # (derived)
