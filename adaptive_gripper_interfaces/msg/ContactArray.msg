# All contacts of the part with the gripper at one instant.

std_msgs/Header header              # stamp of the sample; frame_id is the gripper frame
SupportContact[] contacts
