"""The paper's reproduction: its stated numbers, Sections 3.1-3.3's figures and statement
tables, the road-start study, and report.md.
"""
