length 1 2
mass 1/3 0
com 0.1 0.2
inertia 0 1e-3
