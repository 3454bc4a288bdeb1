# gnbot with a bigger right wheel: the same wheel ratio as bigger_left_wheel (1.162), on the right.
# No sweep of this robot was used to build it; the fidelity check compares it with the early sweep
# motor_sweep_fourth.csv, whose right motor saturates about 16 % higher than its left.
include gnbot.robot
name bigger_right_wheel
wheel.right_radius_cm 3.951         # (derived) 3.4 x 1.162
