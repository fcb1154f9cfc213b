#!/usr/bin/env bash
# The benchmark-only environment for benchmarks/compare.py: PySPH 1.0b2 from PyPI, built on
# this machine (Cython extensions; about 15 CPU-minutes on 2 cores), in .venv-bench so that
# none of it touches the project's own environment.
set -euo pipefail
cd "$(dirname "$0")/.."
python -m venv .venv-bench
.venv-bench/bin/pip install -q "numpy<2.3" cython mako setuptools wheel cyarray compyle pytools
.venv-bench/bin/pip install -q --no-build-isolation pysph==1.0b2
.venv-bench/bin/python -c "import pysph; print('PySPH', pysph.__version__)"
