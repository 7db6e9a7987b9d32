"""matplotlib for Spall's plot scripts, or a clear message when it is missing.

Each plot script calls pyplot() before anything else: without matplotlib it
stops with exit status 1 and a message that names the interpreter and how
to get one that has it, instead of a traceback. (spall itself runs the
scripts only with an interpreter that has matplotlib, see
doc/user-guide.md; this is for running them by hand.)
"""

import os
import sys


def pyplot():
    """matplotlib.pyplot with the Agg backend (no display needed)."""
    try:
        import matplotlib
    except ImportError:
        script = sys.argv[0]
        sys.exit("%s: NO PLOT MADE: matplotlib is not installed for %s; "
                 "run the script with an interpreter that has it (on "
                 "Debian: apt install python3-matplotlib, then "
                 "/usr/bin/python3 %s ...)"
                 % (os.path.basename(script), sys.executable, script))
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
