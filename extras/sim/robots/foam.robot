# gnbot on a foam sheet (linear_speed_3.csv): slower for the same command, and more asymmetric.
# Modelled as an effect on translation only: a per-wheel speed factor would slow the pivots as
# well, and the gyro-based motor calibration would then cancel it, while the data show the
# calibrated robot slower on foam.
include gnbot.robot
name foam
surface.name foam
surface.speed_factor 1
surface.forward_factor 0.900        # (derived) linear_speed_3 forward
surface.backward_factor 0.952       # (derived) linear_speed_3 backward
