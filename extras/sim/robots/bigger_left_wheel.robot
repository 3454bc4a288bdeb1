# gnbot with a bigger left wheel: same servos (the gnbot tables), left wheel radius x 1.162, the
# ratio of the left motor's rates in motor_sweep_bigger_left_wheel.csv to motor_sweep_same_wheels.csv
# (`fidelity --derive`).
include gnbot.robot
name bigger_left_wheel
wheel.left_radius_cm 3.951          # (derived) 3.4 x 1.162
