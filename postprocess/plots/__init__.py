"""Figures: the command line's, the paper's (Figs. 2-16), a journey's and the road-start study's.
"""
