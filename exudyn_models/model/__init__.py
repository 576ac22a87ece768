"""The model: parameter sets (Section 3), force laws (eqs. (3)-(7), contacts), components,
their compositions per vehicle, static equilibrium and the linearization (eq. (1)).
"""
