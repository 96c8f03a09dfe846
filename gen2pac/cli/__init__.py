"""Command line: click commands only, one module per command (parse, call, print). Heavy modules load
inside the commands, so ``gen2pac --help`` does not import numpy, toppra or pinocchio. Nothing
imports cli."""

from __future__ import annotations

import sys

try:  # Ctrl-C while the command line loads: the same one line as later, not a traceback
    import click

    from gen2pac import __version__
    from gen2pac.cli.calibrate import calibrate
    from gen2pac.cli.import_ import import_command
    from gen2pac.cli.common import EXIT_PLANNING, EXIT_USER, Commands, handle_errors  # noqa: F401  (the names cli had)
    from gen2pac.cli.listing import robots, targets
    from gen2pac.cli.plan import plan, summary_lines  # noqa: F401
    from gen2pac.cli.simulate import simulate
    from gen2pac.cli.stream import stream_command
except KeyboardInterrupt:
    sys.stderr.write("error: interrupted; nothing was written\n")
    sys.exit(130)


@click.group(cls=Commands, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="gen2pac")
def main() -> None:
    """gen2pac: time-optimal robot moves on the acceleration parameterisation of Bezak's thesis
    (2012), planned by an NLP (the default, --method timeopt) or the thesis's genetic algorithm
    (--method thesis), re-timed with TOPP-RA under joint torque limits and written as controller
    programs (DENSO PAC for WINCAPS III, PacScript, KUKA KRL, ABB RAPID, CSV).

    \b
    Typical use:
      gen2pac plan --robot vs6556g --out project/
      gen2pac robots        # robots and their limits
      gen2pac targets       # controller outputs
    """


for _command in (plan, import_command, simulate, calibrate, robots, targets, stream_command):
    main.add_command(_command)
