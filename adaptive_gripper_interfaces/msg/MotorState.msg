# The DC motor driving the gripper, as its motor driver reports it.

std_msgs/Header header
float64 voltage         # applied armature voltage, V
float64 current         # armature current, A
float64 velocity        # output shaft velocity (after the gear), rad/s
float64 position        # output shaft position (after the gear), rad
float64 current_limit   # the driver's current limit in force, A
bool limiting           # the current limiter is active
bool stalled            # current held at the limit without progress
string fault            # the drive's latched faults in words, '' when healthy (reset clears)
