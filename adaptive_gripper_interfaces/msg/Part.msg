# A part to grasp: one of the paper's four test parts, or a custom cylinder or prism.

uint8 SHAPE_UNSET=0     # take the shape from the preset
uint8 SHAPE_CYLINDER=1
uint8 SHAPE_PRISM=2     # convex polygon section extruded along the part's axis

string preset                     # "T1", "T2", "C", "P" (see the paper's Table I) or "" for a custom part
uint8 shape                       # one of SHAPE_*
float64 radius                    # cylinder radius, m (cylinders only)
float64 length                    # length l along the part's axis, m
geometry_msgs/Point[] section     # prism section vertices in the part frame, m (x and y used)
