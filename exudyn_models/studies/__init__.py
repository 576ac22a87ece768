"""Studies: typed cases with stable keys, the study file (TOML) reader, journeys, and the
resumable dask engine with its store.
"""
