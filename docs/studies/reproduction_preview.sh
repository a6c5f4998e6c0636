#!/bin/bash
# Preview of the default workflow's aggregates from the runs a partial default run has
# finished (docs/reproduction-preview.md): R=<its results/runs/uvlm>, O=<output folder>.
set -e
# Usage: bash docs/studies/reproduction_preview.sh [RUNS_DIR] [OUT_DIR] [EQUILIBRIA.nc]
R=${1:-results/runs/uvlm}
O=${2:-results/preview}
EQ=${3:-results/analysis/equilibria.nc}
mkdir -p $O
bif=$(ls $R/U~*_a0~0.01_h0~0.0_g~0.0_k2~500.0_T~20.0.nc $R/U~*_a0~-0.01_h0~0.0_g~0.0_k2~500.0_T~20.0.nc)
python -m analysis summarise --runs $bif --dims U branch --out $O/bifurcation.nc
dyn=$(ls $R/*_T~100.0.nc)
python -m analysis summarise --runs $dyn --dims U --out $O/dynamics.nc
gust=$(ls $R/U~*_a0~0.01_h0~0.0_g~*_k2~500.0_T~20.0.nc | python -c "
import sys, re
files = sys.stdin.read().split()
speeds = {float(re.search(r'U~([0-9.]+?)_', f).group(1)) for f in files if '_g~0.0_' not in f}
print(' '.join(f for f in files if float(re.search(r'U~([0-9.]+?)_', f).group(1)) in speeds))")
python -m analysis summarise --runs $gust --dims U gust_amplitude --out $O/gust.nc
stiff=$(ls $R/U~22.0_a0~0.01_h0~0.0_g~0.0_k2~*_T~20.0.nc $R/U~24.0_a0~0.01_h0~0.0_g~0.0_k2~*_T~20.0.nc)
python -m analysis summarise --runs $stiff --dims U k_alpha2 --out $O/stiffness.nc
pairs=""
for twin in $R/U~*_a0~0.01_h0~1e-06_g~0.0_k2~500.0_T~20.0.nc; do
  ref=${twin/h0~1e-06/h0~0.0}
  [ -f "$ref" ] && pairs="$pairs $ref $twin"
done
python -m analysis lyapunov-table --pairs $pairs --out $O/lyapunov.nc
python -m analysis reproduce --bifurcation $O/bifurcation.nc --dynamics $O/dynamics.nc --gust $O/gust.nc \
  --stiffness $O/stiffness.nc --lyapunov $O/lyapunov.nc --equilibria $EQ \
  --csv $O/reproduction.csv --md $O/reproduction.md
python -m analysis figures \
  --job "bifurcation --bifurcation $O/bifurcation.nc --equilibria $EQ --label 'Fig. 7' --out $O/fig07_bifurcation.png" \
  --job "lco_amplitudes --bifurcation $O/bifurcation.nc --U-range 18 25 --label 'Fig. 8' --out $O/fig08_lco_amplitudes.png" \
  --job "orbit_diagram --bifurcation $O/bifurcation.nc --dynamics $O/dynamics.nc --out $O/orbit_diagram.png" \
  --job "gust_jump_map --gust $O/gust.nc --out $O/gust_jump_map.png"
