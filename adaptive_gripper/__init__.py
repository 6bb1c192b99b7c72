"""adaptive_gripper: in-hand locating of parts by an adaptive gripper (Portman, Slutski, Edan)."""

__version__ = '0.1.0'
