"""``python -m planar2t``: the same command line as ``planar2t``."""

import sys

from .cli import main

if __name__ == "__main__":  # importing the module (pkgutil.walk_packages, pdoc) runs nothing
    sys.exit(main())
