# gnbot carrying the Sharp sensor of ir_robot2.csv (the default gnbot's own sensor).
include gnbot.robot
name ir_robot2
