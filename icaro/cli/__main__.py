"""``python -m icaro.cli``: the console script's :func:`icaro.cli.main`."""

import sys

from . import main

sys.exit(main())
