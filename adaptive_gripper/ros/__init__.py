"""
ROS 2 glue of adaptive_gripper: message conversions, parameters and client helpers.

The nodes in :mod:`adaptive_gripper.nodes` stay thin: they wire publishers, services and timers
and hand the work to the pure core (grasp controller, locating observer, stage machine) through
the conversions here.
"""
