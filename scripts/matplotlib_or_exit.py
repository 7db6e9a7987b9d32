"""matplotlib for Spall's plot scripts, or a clear message when it is missing;
and what the scripts share: saving a PNG atomically, reading spall's CSV
tables.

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


def save_png(figure, filename):
    """Write @p figure to @p filename through a temporary name and a rename,
    so that an interrupted run never leaves half a file."""
    import matplotlib.pyplot as plt
    temporary = filename + ".tmp"
    try:
        figure.savefig(temporary, format="png", dpi=120)
        os.replace(temporary, filename)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    plt.close(figure)


def number(text):
    """A cell of a spall CSV file; None if empty."""
    return float(text) if text.strip() else None


def read_rows(filename):
    """The rows of a spall CSV file as dicts by column name (without the
    " [unit]" part)."""
    import csv
    with open(filename, newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        return [dict(zip(header, row)) for row in reader]
