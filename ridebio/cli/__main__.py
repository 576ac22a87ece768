"""``python -m ridebio.cli``."""
from ridebio.cli.program import run

run()
