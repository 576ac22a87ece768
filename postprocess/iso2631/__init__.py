"""ISO 2631: Part 1 (frequency weighting, weighted RMS, MTVV, VDV, SEAT) and Part 5 (lumbar
response, acceleration dose, S_ed and R).
"""
