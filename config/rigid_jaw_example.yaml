# Rigid non-parallel jaw of Section 3.1: the paper's numerical example, in SI units (m).
# Used by `adaptive-gripper analyze` when no --params file is given. Every key is required
# but f7 (friction between the part and link 7's face, used by `analyze --model coulomb`;
# left out, it is f1).
H: 0.035       # height of the hinge N of active link 7 above the base (35 mm)
b1: 0.026      # horizontal distance of N behind the basing stop S (26 mm)
c: 0.021       # height parameter of link 7's active face in eq. 15 (21 mm)
h: 0.006       # height of the basing stop S (6 mm)
b: 0.020       # half the distance between walls 8 and 9 (20 mm)
e: 0.005       # width of active link 7 (5 mm)
f1: 0.2        # friction factor along the stop S
f2: 0.2        # friction factor part / base
f7: 0.2        # friction factor part / link 7's face (the two-face bound of --model coulomb)
f3: 0.2        # friction factor part / walls (the f of eq. 10; not stated by the paper,
               # 0.2 as f1 and f2 reproduces its R_min = 4.0 mm)
k_f: 1.3       # safety factor on friction (eqs. 11, 14)
k_b: 1.0       # safety factor against upsetting a prism (not stated by the paper)
a_max: 0.080   # largest initial gap between part and stop (80 mm)
l_min: 0.035   # shortest part length (35 mm)
l_max: 0.040   # longest part length (40 mm)
R_nom: 0.010   # nominal radius for the adaptive factors (10 mm)
