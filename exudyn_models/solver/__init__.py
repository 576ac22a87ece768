"""The Exudyn system built from a model, and the one integration path every analysis uses.
"""
