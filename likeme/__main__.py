"""``python -m likeme`` is the ``likeme`` command."""

import sys

from likeme.cli import main

sys.exit(main())
