"""``python -m aeroflutter.cli``: the ``aeroflutter`` command."""

import sys

from aeroflutter.cli import main

sys.exit(main())
