# The default virtual GNBot: "robot 2" of the thesis (equal wheels) on the lab table, built from the
# real measurements in extras/data/gnbot (CC BY-SA 4.0, see its README.md). Numbers marked
# (derived) come from `fidelity --derive`, which computes them from the data; the unit test
# sim_robot_files_test checks that this file still agrees with it. Format: README.md here.
name gnbot
seed 1
sim.step_us 1000

# --- geometry ---
wheel.radius_cm 3.4                 # assumed: not in the data (only converts units, see README)
wheel.separation_cm 9.08            # (derived) linear_speed_1+2 against the simulated experiment
body.radius_cm 7
caster.x_cm -5
caster.flip_deg 0

# --- servos: SpringRC SM-S4303R, the measured sweep of this robot ---
# Rates in the file are the robot's yaw rate (rad/s, DMP sign: clockwise positive) while only that
# wheel turns; both motors read positive for short pulses. The servos are mirrored: short pulses
# turn the left wheel forward and the right wheel backward.
servo.left.table ../../data/gnbot/motor_sweep_same_wheels.csv pulse_us yaw_rate_rad_s motor=left
servo.right.table ../../data/gnbot/motor_sweep_same_wheels.csv pulse_us yaw_rate_rad_s motor=right
servo.both.units pivot_rad_s
servo.both.units_wheel_radius_cm 3.4   # the sweep was measured with these wheels...
servo.both.units_separation_cm 9.08    # ...and this separation
servo.both.table_zero_below 0.01       # the gyro's last bits inside the dead band read as 0
servo.both.table_smooth_us 12          # local line over +-12 us (4 samples a side): the sweep's
                                       # measurement noise is not part of the servo
servo.left.mount 1
servo.right.mount -1
servo.both.lag_ms 23                   # (derived) yaw_step_response_2/3
servo.both.frame_ms 20                 # 50 Hz frames
servo.left.frame_phase_ms 0
servo.right.frame_phase_ms 1.5         # the Servo library pulses one servo after the other

# --- ground: lab table ---
surface.name table
surface.speed_factor 1
surface.forward_factor 0.988        # (derived) linear_speed_1+2, forward
surface.backward_factor 1.012       # (derived) linear_speed_1+2, backward
surface.slip 0.01                   # assumed: 1 % random wheel-speed error...
surface.slip_time_s 0.5             # ...correlated over 0.5 s

# --- Sharp GP2Y0A21YK0F: robot 2's sensor (ir_robot2.csv) ---
ir.model inverse
ir.k_v_cm 20.26                     # (derived) least squares 10..65 cm
ir.c_v 0.187                        # (derived)
ir.peak_v 3.11                      # (derived) highest reading, below 10 cm
ir.peak_cm 6                        # (derived)
ir.contact_v 1.82                   # (derived) at 1 cm
ir.far_cm 80                        # datasheet range; flat beyond
ir.tail_v -1                        # -1: the curve's value at far_cm
ir.noise_v 0.028                    # (derived) mean min-max spread / 2.85
ir.period_ms 38.3                   # datasheet 38.3 +- 9.6 ms
ir.period_spread_ms 0
ir.period_jitter_ms 0.5
ir.max_incidence_deg 70             # assumed
ir.incidence_error 0.03             # assumed
ir.mount_x_cm 5                     # assumed: sensor face 5 cm ahead of the axle
ir.mount_y_cm 0
ir.mount_angle_deg 0
ir.max_range_cm 300
adc.vref_v 5
adc.noise_counts 0.5

# --- MPU6050 (register model; datasheet figures, bias assumed) ---
gyro.enabled 1
gyro.address 0x68
gyro.who_am_i 0x68
gyro.bias_dps 1.5 -0.8 2.3          # assumed: initial zero-rate offsets (datasheet: up to +-20)
gyro.noise_density_dps_per_sqrt_hz 0.005
gyro.sensitivity_error 0.01         # assumed (datasheet +-3 %)
gyro.dmp_transient 1                # the DMP start-up drift seen on the real robots

# --- pins (the GNBot sketch; IR on A0 here, A8 on the original Mega wiring) ---
pins.left_servo 7
pins.right_servo 6
pins.ir_channel 0
pins.button 12
