"""What every layer stands on: the error family, input checks, arithmetic back ends, JSON and
cost limits. Pure Python and numpy; Exudyn is loaded only by the symbolic back end, on first use.
"""
