"""``python -m vgnav``: the ``vgnav`` command."""

import sys

from vgnav.cli import main

sys.exit(main())
