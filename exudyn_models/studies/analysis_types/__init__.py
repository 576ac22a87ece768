"""The analyses a study runs, one module each: its typed case (a frozen dataclass with
``to_dict``, ``from_dict``, ``key`` and ``run``: what a worker runs), its study-file form (the
tables it reads, what a sweep may change, the cases of a grid point) and, beside them,
``CASE_TYPE`` and ``STUDY_FORM``, by which :mod:`exudyn_models.studies.cases` and
:mod:`exudyn_models.studies.study_file` find them through the registry
(:mod:`exudyn_models.studies.registry`, whose entry names the module).

A new analysis is one module here (its case fields, its case, its form) and one registry entry.
"""
