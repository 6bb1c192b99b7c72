# A rigid non-parallel jaw of our own, about twice the paper's example, for parts 70-80 mm long
# (SI units, m). Try: adaptive-gripper analyze --params docs/theory/rigid_jaw_large.yaml
H: 0.070       # hinge N of active link 7, height above the base
b1: 0.045      # hinge N, horizontal distance behind the stop S
c: 0.040       # height parameter of link 7's active face (eq. 15)
h: 0.010       # height of the stop S
b: 0.040       # half the wall distance (walls 80 mm apart)
e: 0.010       # width of active link 7
f1: 0.15       # friction along the stop (a smoother stop face)
f2: 0.25       # friction part / base
f3: 0.2        # friction part / walls
k_f: 1.25      # safety factor on friction
k_b: 1.0       # safety factor against upsetting a prism
a_max: 0.120   # largest initial gap to the stop
l_min: 0.070
l_max: 0.080
R_nom: 0.020
