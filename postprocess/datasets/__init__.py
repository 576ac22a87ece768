"""Self-describing xarray Datasets and the history data files (NetCDF, CSV).
"""
