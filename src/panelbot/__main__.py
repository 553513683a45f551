"""``python -m panelbot``: the model summary (:mod:`panelbot.cli.summary`).

The command is imported only when this file runs as the program, so importing
``panelbot.__main__`` (as tools that list a package's modules do) loads no CLI code.
"""

import sys

if __name__ == "__main__":
    from panelbot.cli.summary import main

    sys.exit(main())
