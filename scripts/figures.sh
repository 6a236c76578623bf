#!/usr/bin/env bash
# Issue 5 figures: execute every notebook in notebooks_export/ headless with Debian's Python and Jupyter.
# The notebooks read only CSV (results/paper_runs, results/bench) and write PNGs to results/figures/;
# the executed notebooks go to notebooks_export/html/.  Run: bash scripts/figures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS

pkgs=(python3-matplotlib python3-pandas jupyter-nbconvert python3-nbconvert python3-ipykernel python3-nbformat)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "figures: installing ${missing[*]}"
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Debian's interpreter, not the pyenv python3 on PATH: a private kernelspec for /usr/bin/python3.
export PATH=/usr/bin:$PATH PYDEVD_DISABLE_FILE_VALIDATION=1
kdir=$(mktemp -d)
trap 'rm -rf "$kdir"' EXIT
/usr/bin/python3 -m ipykernel install --prefix "$kdir" --name vsplan-debian-py3 \
  --display-name "Python 3 (/usr/bin/python3)" >/dev/null 2>&1
export JUPYTER_PATH="$kdir/share/jupyter${JUPYTER_PATH:+:$JUPYTER_PATH}"
# The kernel nbconvert will start, as jupyter_client resolves it (same as `jupyter kernelspec list`).
argv0=$(/usr/bin/python3 -c '
from jupyter_client.kernelspec import KernelSpecManager
m = KernelSpecManager()
for name, d in sorted(m.find_kernel_specs().items()):
    print("figures: kernelspec", name, d, file=__import__("sys").stderr)
print(m.get_kernel_spec("vsplan-debian-py3").argv[0])')
if [[ $argv0 != /usr/bin/python3* ]]; then
  echo "figures: kernel runs $argv0, not /usr/bin/python3" >&2
  exit 1
fi

mkdir -p notebooks_export/html results/figures
for nb in notebooks_export/*.ipynb; do
  echo "figures: executing $nb"
  /usr/bin/jupyter-nbconvert --to html --execute --ExecutePreprocessor.timeout=300 \
    --ExecutePreprocessor.kernel_name=vsplan-debian-py3 --output-dir notebooks_export/html "$nb"
done
echo "figures: $(ls results/figures/*.png | wc -l) PNGs in results/figures/, HTML in notebooks_export/html/" \
  "($((SECONDS - start)) s)"
