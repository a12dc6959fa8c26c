#!/usr/bin/env bash
# Generates the Python API reference of `satrise` from its numpydoc docstrings, as HTML, with
# pdoc (https://pdoc.dev; in scripts/test-requirements.txt).
# Usage: bash scripts/python-api-docs.sh [OUT_DIR]   (default target/python-api; open
#        OUT_DIR/satrise.html). PYTHON selects the interpreter (default target/test-venv's,
#        else python3); satrise must be installed in it (pip install ./crates/satrise-py).
# The HTML is a build output: it is not committed.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/python-api}
py=${PYTHON:-}
if [ -z "$py" ]; then
    if [ -x target/test-venv/bin/python ]; then py=target/test-venv/bin/python; else py=python3; fi
fi
if ! "$py" -c "import pdoc" 2>/dev/null; then
    echo "python-api-docs.sh: pdoc is missing for $py (pip install pdoc)" >&2
    exit 2
fi
if ! "$py" -c "import satrise" 2>/dev/null; then
    echo "python-api-docs.sh: satrise is not installed for $py (pip install ./crates/satrise-py)" >&2
    exit 2
fi
# -d numpy: render Parameters/Returns/Raises/Examples sections; satrise.plot is documented
# too (it imports matplotlib only when a figure is made).
"$py" -m pdoc --docformat numpy --no-search --output-directory "$out" satrise
echo "wrote $out/satrise.html"
