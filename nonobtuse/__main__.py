"""``python -m nonobtuse``: the command line; with no arguments, the demo into ./nonobtuse-demo/."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["demo", "--out", "nonobtuse-demo"]))
