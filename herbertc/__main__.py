"""`python -m herbertc` is the `herbertc` command."""
import sys

from .cli import main

sys.exit(main())
