# Lewis & Maciejewski (1994), Fig. 3: three 1 m links of 0.8, 0.1, 0.1 kg, thin rods
#
# The same kinematics as the paper preset with the mass moved toward the
# base.  Format: ftanalyze-robot(5).
name    paper-heavy
length  1    1    1
mass    0.8  0.1  0.1
