#!/usr/bin/env bash
# Create the separate environment for benchmarks/flc_peers.py.
#
# pyfuzzylite 8 pins NumPy < 2, so the peers get their own virtual environment instead of
# holding the project's NumPy back. fuzzyarm itself is installed editable without its
# dependencies; numba, SciPy and matplotlib come in NumPy-1-compatible versions.
#
#   bash benchmarks/setup_peers.sh && bench-env/bin/python benchmarks/flc_peers.py
set -euo pipefail
cd "$(dirname "$0")/.."
ENV="${BENCH_ENV:-bench-env}"
python3 -m venv "$ENV"
"$ENV/bin/python" -m pip install --quiet --upgrade pip
"$ENV/bin/python" -m pip install --quiet "numpy<2" "pyfuzzylite>=8,<9" simpful scikit-fuzzy networkx \
    numba scipy matplotlib pyyaml tqdm
"$ENV/bin/python" -m pip install --quiet --no-deps -e .
"$ENV/bin/python" -c "import fuzzylite, numpy, numba; print('peer env ready: fuzzylite', \
fuzzylite.__version__, '| numpy', numpy.__version__, '| numba', numba.__version__)"
