"""``python -m satrise ARGS``: the ``satrise`` command line (the Rust CLI, same output and
exit code), e.g. ``python -m satrise run --out out`` or ``python -m satrise gains --help``."""

from __future__ import annotations

import sys

from satrise._satrise import cli_main


def main(argv: list[str] | None = None) -> int:
    """Runs the CLI with ``argv`` (default: ``sys.argv[1:]``) and returns its exit code."""
    code, out, err = cli_main(list(sys.argv[1:] if argv is None else argv))
    sys.stderr.write(err)
    sys.stderr.flush()
    sys.stdout.write(out)
    sys.stdout.flush()
    return code


if __name__ == "__main__":
    sys.exit(main())
