"""``python -m panelbot``: the model summary (:mod:`panelbot.cli.summary`)."""

import sys

from panelbot.cli.summary import main

if __name__ == "__main__":
    sys.exit(main())
