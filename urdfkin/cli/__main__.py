"""``python -m urdfkin.cli ...`` runs the ``urdfkin`` command too (as ``python -m urdfkin`` does)."""

import sys

from urdfkin.cli import main

sys.exit(main())
