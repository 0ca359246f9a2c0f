# The arm of Lewis & Maciejewski (1994), Figs. 1 and 2: three links of 1 m,
# 1/3 kg each, thin uniform rods (centre of mass at mid-link, I = m l^2 / 12).
# Format: ftanalyze-robot(5).
name    paper
length  1    1    1
mass    1/3  1/3  1/3
