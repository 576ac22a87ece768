"""Measures of one response: peak loads, HIC (eq. (9)), contact intervals, period and chaos
detection, the scalar summary of a transient run.
"""
