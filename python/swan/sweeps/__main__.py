"""``python3 -m swan.sweeps SPEC.yaml``: the sweep command line (:mod:`swan.sweeps.cli`)."""
import sys

from .cli import main

sys.exit(main())
