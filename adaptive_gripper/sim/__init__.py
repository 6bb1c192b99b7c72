"""The simulated grippers: their descriptions (URDF, configuration) and the in-process grasp."""
