"""`python -m mdo.cli`: the `mdo` command without the console script."""

import sys

from mdo.cli import main

sys.exit(main())
