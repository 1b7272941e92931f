#!/usr/bin/env bash
# The wheels that the GPU machine's image lacks (it has torch, numpy, opencv, tensorboard, imageio,
# pillow, psutil, pyyaml, tqdm, scipy, joblib; benchmarks/gpu_check.py needs the rest), for its Python 3.12,
# into .whl/ (ignored by git, carried to the machine by the device tool's `carry: [".whl"]`).
#
#   bash benchmarks/gpu_wheels.sh                 # here, once (pip download, ~3 MB)
#   then on the GPU machine (the device tool's command):
#   python3 -m pip install -q --no-index --no-deps --no-compile --target /tmp/site .whl/*.whl \
#     && PYTHONPATH=/tmp/site:. PYTHONUNBUFFERED=1 python3 -m benchmarks.gpu_check --out "$OUT"
set -euo pipefail
cd "$(dirname "$0")/.."
grep -qx '/.whl/' .git/info/exclude 2>/dev/null || { mkdir -p .git/info; echo '/.whl/' >> .git/info/exclude; }
rm -rf .whl && mkdir -p .whl
# pure-Python wheels, and the two compiled ones (pymunk, cffi) for CPython 3.12 on x86-64 Linux
pip_download() { python3 -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
  --platform manylinux_2_28_x86_64 --platform manylinux_2_17_x86_64 --platform manylinux2014_x86_64 -d .whl "$@"; }
pip_download gymnasium==1.4.0 farama-notifications==0.0.6 cloudpickle==3.1.1 hydra-core==1.3.2 omegaconf==2.3.0 \
  hydra-joblib-launcher==1.2.0 pymunk==7.4.0 cffi==2.1.1 pycparser==2.23
# omegaconf 2.3 needs antlr4 4.9.*, published as a source archive only: built here (pure Python)
python3 -m pip wheel -q --no-deps -w .whl antlr4-python3-runtime==4.9.3
ls .whl
