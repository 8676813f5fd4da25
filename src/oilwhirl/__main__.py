"""``python -m oilwhirl``: the same as the ``oilwhirl`` command."""

import sys

from .cli import main

sys.exit(main())
