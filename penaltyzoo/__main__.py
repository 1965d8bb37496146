"""``python -m penaltyzoo``: the same command line as the ``penaltyzoo`` script."""

import sys

from penaltyzoo.cli import main

sys.exit(main())
