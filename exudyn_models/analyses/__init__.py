"""Analyses of a model: modes, frequency response (eq. (11)), transient runs, harmonic steady
states, shooting, random-road ensembles, profile runs. Each takes typed input and returns a
result object with ``to_dataset()``.
"""
