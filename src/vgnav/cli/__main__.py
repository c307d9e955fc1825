"""``python -m vgnav.cli``: the ``vgnav`` command."""

import sys

from vgnav.cli import main

sys.exit(main())
