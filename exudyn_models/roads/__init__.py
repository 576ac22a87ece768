"""Road inputs: the base motion x_g(t) under each wheel. Isolated irregularities (eq. (8)),
harmonic and random roads (eqs. (10), (12), one or two correlated tracks), measured profiles.
"""
