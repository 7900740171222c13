"""``python -m wpgen``: the same command line as the ``wpgen`` script."""

from wpgen.cli import app

app(prog_name="wpgen")
