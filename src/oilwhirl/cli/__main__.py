"""``python -m oilwhirl.cli``: the same as the ``oilwhirl`` command."""

import sys

from . import main

sys.exit(main())
