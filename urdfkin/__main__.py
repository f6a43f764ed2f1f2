"""``python -m urdfkin ...`` runs the ``urdfkin`` command."""

import sys

from urdfkin.cli import main

sys.exit(main())
