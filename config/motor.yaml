# DC gearmotor of the simulated gripper (pure model: adaptive_gripper/hardware/motor.py). SI units.
#
# Where the values come from: the paper's prototype used "a DC motor (10A, 12V)" and gives nothing
# else. The numbers below are those of a generic 12 V permanent-magnet brushed motor of the
# RS-385/RS-540 can size as printed in hobby and industrial catalogue data sheets (about 1 ohm
# terminal resistance, so a stall current of 12 A that the 10 A driver limit caps; k = 0.02 V s/rad,
# i.e. about 5700 rpm no-load at 12 V; a no-load current of about 0.2 A from brush and bearing
# friction), behind a 750:1 spur gearbox of 70 % efficiency, which gives the output about
# 0.8 rad/s (7.6 rpm) unloaded: the slow, strong closing stroke of a small gripper.
motor:
  supply_voltage: 12.0        # V, the supply the driver chops
  max_current: 10.0           # A, the driver's hardware limit ("10A" in the paper)
  resistance: 1.0             # ohm, armature terminal resistance
  inductance: 0.0004          # H, armature inductance (electrical time constant 0.4 ms)
  torque_constant: 0.02       # N m/A, Kt
  back_emf_constant: 0.02     # V s/rad, Ke (equal to Kt in SI for an ideal motor)
  gear_ratio: 750.0           # motor turns per output turn, N
  efficiency: 0.7             # gearbox efficiency, eta
  rotor_inertia: 1.0e-6       # kg m^2, rotor (reflected to the output as J N^2)
  viscous_friction: 2.0e-6    # N m s/rad, at the rotor
  coulomb_friction: 0.002     # N m, at the rotor (about 0.1 A of no-load current)
