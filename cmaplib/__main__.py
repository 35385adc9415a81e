"""``python -m cmaplib`` is the ``cmap`` command line."""

import sys

from .cli import main

sys.exit(main())
