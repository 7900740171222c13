"""``python -m wpgen``: the same command line as the ``wpgen`` script."""

from wpgen.cli import main

if __name__ == "__main__":  # not when a worker process of `wpgen regress` re-imports the main module
    main()
