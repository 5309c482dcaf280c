"""``python -m planar2t``: the same command line as ``planar2t``."""

import sys

from .cli import main

sys.exit(main())
