# The RoboClaw backend (`-p backend:=roboclaw`): the controller, its wiring and units. SI units.
# `-p serial.port:=...` and `-p serial.baud:=...` override port and baud; `-p backend_config:=FILE`
# takes another file. See docs/hardware/README.md. The drive the controller powers (gear ratio,
# the motor's Kt, gearbox efficiency, nominal supply, current limit) is the mechanism's design
# file's (config/design/<design>.yaml, `drive`), not this file's.
roboclaw:
  port: /dev/ttyACM0          # the controller's USB serial device (or a pty of the emulator)
  baud: 115200                # bit/s: packet serial (USB ignores it; TTL serial needs it set)
  address: 128                # packet-serial address, 0x80 .. 0x87
  read_timeout: 0.01          # s a reply is waited for (basicmicro's default; a controller answers in < 1 ms)
  retries: 2                  # attempts per command before the link counts as lost
  serial_timeout: 0.2         # s: the controller stops both channels without a packet this long
  motor_channel: 1            # 1 (M1) or 2 (M2): the channel of the gripper's gearmotor
  invert: false               # true: positive duty opens the jaws
  encoder_counts_per_rev: 48  # quadrature counts per motor-shaft revolution
  min_supply: 6.0             # V: below it the supply counts as lost (power_loss)
  stroke: [0.0, 1.2]          # rad of gear output: open .. closed (the encoder zero is open),
                              # within the design file's linkage.motor_range
  status_every: 10            # control ticks between reads of the supply and the error word
  stop_switch: ''             # S4 or S5: the input a switch at the stop S is wired to, read every
                              # tick in the error word ('': none; docs/hardware/README.md)
  joint_b:
    channel: 2                # the other channel drives joint B's brake solenoid (0: no brake)
    lock_duty: 1.0            # duty fraction that engages the brake (0 frees it)
