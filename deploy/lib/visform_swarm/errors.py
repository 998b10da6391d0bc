"""Errors the launcher reports as one line and an exit code."""

EXIT_OK = 0
EXIT_FAILED = 1      # the run failed: world error, audit violations
EXIT_USAGE = 2       # bad command line, bad scenario, missing program
EXIT_CUT_SHORT = 124  # `up --timeout` stopped the run before the world reached its duration (as timeout(1))
EXIT_INTERRUPTED = 130


class UsageError(Exception):
    """Bad input: printed as `swarm: <message>`, exit code 2."""
