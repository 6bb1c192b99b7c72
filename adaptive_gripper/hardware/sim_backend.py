"""The simulation backend's names, re-exported: its code is in adaptive_gripper.sim.backend."""

from adaptive_gripper.sim.backend import create_backend, create_simulation, SimulatedGripper

__all__ = ['create_backend', 'create_simulation', 'SimulatedGripper']
