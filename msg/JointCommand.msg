# A position command for the fish's joints, in radians.
# Used on /fish/cpg_command, /fish/compensation and /fish/servo_command.
# name[i] must be one of joint1..joint4; position[i] is that joint's angle (or offset).
# header.stamp is the control tick (sim time) the command is for.
Header header
string[] name
float64[] position
