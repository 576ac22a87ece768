"""Exposure: a seat's sums in one record, a journey's day per seat, and the daily exposure
guidance of ISO 2631-1 Annexes B and C and Directive 2002/44/EC.
"""
