# gnbot with a parametric servo model instead of the measured tables: one curve for both motors
# (dead band, slope at the band edge, tanh saturation), fitted by `fidelity --derive` to both motors
# of motor_sweep_same_wheels.csv. The fidelity check compares it with an independent sweep
# (motor_sweep_fifth.csv), so its rows are not circular.
include gnbot.robot
name equal_wheels
servo.both.dead_band_us 1443 1501   # (derived)
servo.both.slope 0.00971 0.00966    # (derived) pivot rad/s per us at the edges
servo.both.saturation 1.906 1.800   # (derived) pivot rad/s
servo.both.shape tanh
