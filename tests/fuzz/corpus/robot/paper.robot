# Lewis & Maciejewski (1994), Figs. 1-2: three 1 m links of 1/3 kg, thin rods
#
# The arm of sections IV-VI: all links 1 m long, masses exactly 1/3 kg, thin
# uniform rods (centre of mass at mid-link, I = m l^2 / 12 about it), so com
# and inertia are left to their defaults.  Format: ftanalyze-robot(5).
name    paper
length  1    1    1
mass    1/3  1/3  1/3
