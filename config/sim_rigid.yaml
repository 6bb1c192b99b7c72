# The rigid non-parallel jaw of Section 3.1 (paper Figs. 2-4) in the pybullet simulation, SI units.
# Its geometry (H, b1, c, h, b, e) and friction factors (f1 stop, f2 base, f3 walls) come from the
# rigid-jaw design file (config/rigid_jaw_example.yaml by default, the paper's example), loaded by
# adaptive_gripper.theory.rigid_jaw.load_params: the hinge N of active link 7 at (-b1, H); link 7's
# face at the signed distance h - c from N along its normal (eq. 15); the stop S of height h; the
# walls 8 and 9 at y = -b and y = +b.
design: rigid
design_file: ''               # '' for the packaged rigid_jaw_example.yaml
simulation:
  time_step: 0.001
  solver_iterations: 60
  solver_residual: 0.0001
  gravity: 9.81
  tilt: 0.35                  # rad about X: the weight presses the part on wall 8 (y = -b)
  settle_time: 0.15
  contact_tolerance: 0.0002
  merge_distance: 0.0005
  render_size: [640, 480]
  cylinder_sides: 32          # a cylinder collides as a prism of this many sides: 32 (with
                              # true_size) rolls like a cylinder; 12 rocks over its edges
  true_size: true             # hulls made smaller by pybullet's 1 mm margin: every part's
                              # contact faces where its nominal outline says
  friction_anchor: true       # the part's contacts hold where they stick (Bullet's friction
                              # anchors): a wedged part stays, as Coulomb friction says
jaw1:
  guide_length: 0.20
  wall_height: 0.05
reach:                        # what fits in the open jaw, checked when a part is spawned
  max_height: 0.045           # m
  max_width: 0.060            # m
  max_offset: 0.120           # m (the analytic area ends at a_max = 0.08)
friction:
  part: 1.0
  active_link: 0.2            # link 7's face (not in the analysis; the parts' plastic)
part_density: 1050.0
link7:
  alpha_open: 0.05            # rad, face angle with the base in the open pose (motor angle 0)
  alpha_range: 1.45           # rad, largest face angle (end stop)
  face_length: 0.17           # m along the face from the foot of N's normal
  thickness: 0.006            # m
  density: 1050.0
