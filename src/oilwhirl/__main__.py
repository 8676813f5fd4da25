"""``python -m oilwhirl``: the same as the ``oilwhirl`` command."""

import sys

from oilwhirl.cli import main

sys.exit(main())
