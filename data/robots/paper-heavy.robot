# The arm of Lewis & Maciejewski (1994), Fig. 3: three links of 1 m, the mass
# moved toward the base (0.8, 0.1, 0.1 kg), thin uniform rods.
# Format: ftanalyze-robot(5).
name    paper-heavy
length  1    1    1
mass    0.8  0.1  0.1
