"""Study designs that write files and figures: harmonic sweeps, branch runs, the seat map and the
journey report.
"""
