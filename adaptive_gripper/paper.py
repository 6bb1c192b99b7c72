"""
What the paper measured: Table I of Portman, Slutski and Edan, location times on the prototype.

The plastic prototype (one 12 V / 10 A DC motor) located each test part from 30 mm; the times
are in s. Only the ratio of the schemes is comparable with the simulation, whose gripper is
lighter and faster.
"""

#: Table I: location time in s, per scheme and part.
TABLE_I = {'basic': {'T1': 15.0, 'T2': 14.0, 'C': 7.0, 'P': 11.0},
           'joint_b_fixed': {'T1': 8.0, 'T2': 10.0, 'C': 5.0, 'P': 8.0}}

#: The mean reduction of the location time with joint B fixed: 1 - 7.75 / 11.75.
MEAN_REDUCTION = 1.0 - sum(TABLE_I['joint_b_fixed'].values()) / sum(TABLE_I['basic'].values())
