"""``python -m ridebio.cli``."""
import sys

from ridebio.cli.program import main

sys.exit(main())
