#!/usr/bin/env bash
# The liquid step against OpenFOAM's icoFoam (Debian's openfoam, v1912; the solver family CFDEMcoupling
# builds on), side by side in one run: the paper's grid (60 x 60 x 200 cells of 1 mm), dt = 5e-4 s, the
# same Gaussian downward jet as the initial field (bench/fluid_step.cpp), no-slip walls, p = 0 at the top.
# icoFoam: PISO with 2 correctors, p by GAMG to 1e-6 with relTol 0.05 (0 on the final corrector), U by
# smoothSolver/symGaussSeidel to 1e-5. cohesim: one projection per step, multigrid-preconditioned CG to an
# RMS divergence of 1e-4 1/s (the default), 1e-6 and 1e-8 1/s (icoFoam's continuity error). Both report their
# continuity error per step (OpenFOAM's "sum local"); the last column is the ratio of the times per step.
# Usage: bench/peers/openfoam/icofoam_step.sh [WORK_DIR] [STEPS=20]   (needs: apt-get install openfoam)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
BENCH=${BENCH:-$ROOT/build/bench/bench_fluid_step}
WORK=${1:-$(mktemp -d /tmp/cohesim-icofoam.XXXXXX)}
STEPS=${2:-20}
command -v icoFoam >/dev/null || { echo "error: icoFoam not installed (apt-get install openfoam)" >&2; exit 2; }
[[ -x $BENCH ]] || { echo "error: $BENCH not built; run ./setup.sh" >&2; exit 2; }
export WM_PROJECT_DIR=/usr/share/openfoam
# glibc's mmap path for OpenFOAM's large temporaries costs it ~40% on one process (shared/STACK.md).
export GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=4294967296

make_case() {
  local d=$1
  mkdir -p "$d/system" "$d/constant" "$d/0"
  local header='FoamFile { version 2.0; format ascii; class dictionary; object'
  cat > "$d/system/blockMeshDict" <<DICT
$header blockMeshDict; }
convertToMeters 0.001;
vertices ((0 0 0) (60 0 0) (60 60 0) (0 60 0) (0 0 200) (60 0 200) (60 60 200) (0 60 200));
blocks (hex (0 1 2 3 4 5 6 7) (60 60 200) simpleGrading (1 1 1));
boundary (
  walls { type wall; faces ((0 3 2 1) (0 4 7 3) (2 6 5 1) (1 5 4 0) (3 7 6 2)); }
  top { type patch; faces ((4 5 6 7)); }
);
DICT
  cat > "$d/system/controlDict" <<DICT
$header controlDict; }
application icoFoam; startFrom startTime; startTime 0; stopAt endTime;
endTime $(awk -v n="$STEPS" 'BEGIN { printf "%.6g", n * 5e-4 }'); deltaT 5e-4;
writeControl timeStep; writeInterval 100000; purgeWrite 0; writeFormat binary; runTimeModifiable false;
DICT
  cat > "$d/system/fvSchemes" <<DICT
$header fvSchemes; }
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss limitedLinearV 1; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
DICT
  cat > "$d/system/fvSolution" <<DICT
$header fvSolution; }
solvers {
  p { solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0.05; }
  pFinal { \$p; relTol 0; }
  U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-5; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
DICT
  cat > "$d/system/decomposeParDict" <<DICT
$header decomposeParDict; }
numberOfSubdomains 2; method simple; coeffs { n (1 1 2); }
DICT
  cat > "$d/constant/transportProperties" <<DICT
$header transportProperties; }
nu 8.442857e-07;
DICT
  cat > "$d/0/p" <<DICT
FoamFile { version 2.0; format ascii; class volScalarField; object p; }
dimensions [0 2 -2 0 0 0 0]; internalField uniform 0;
boundaryField { walls { type zeroGradient; } top { type fixedValue; value uniform 0; } }
DICT
  {
    echo 'FoamFile { version 2.0; format ascii; class volVectorField; object U; }'
    echo 'dimensions [0 1 -1 0 0 0 0];'
    echo 'internalField nonuniform List<vector> 720000 ('
    awk 'BEGIN { for (k = 0; k < 200; k++) for (j = 0; j < 60; j++) for (i = 0; i < 60; i++) {
      x = (i + 0.5) * 1e-3 - 0.03; y = (j + 0.5) * 1e-3 - 0.03; z = (k + 0.5) * 1e-3 - 0.15;
      printf "(0 0 %.9g)\n", -0.1 * exp(-(x * x + y * y + z * z) / (2 * 0.005 * 0.005)) } }'
    echo ');'
    echo 'boundaryField { walls { type noSlip; } top { type pressureInletOutletVelocity; value uniform (0 0 0); } }'
  } > "$d/0/U"
}

# Mean ExecutionTime increment per step, the first two steps left out; and the last "sum local".
summarise() {
  awk '/^Time = / { n++ } /^ExecutionTime/ { t[n] = $3 } /time step continuity errors/ { c = $9; sub(",", "", c) }
    END { printf "%.1f ms per step, continuity error (sum local) %s\n", 1000 * (t[n] - t[2]) / (n - 2), c }' "$1"
}

rm -rf "$WORK/serial" "$WORK/parallel"
make_case "$WORK/serial"
(cd "$WORK/serial" && blockMesh >/dev/null && icoFoam > log)
cp -r "$WORK/serial" "$WORK/parallel"
rm -rf "$WORK/parallel/processor"* "$WORK/parallel/0."*
(cd "$WORK/parallel" && decomposePar >/dev/null && mpirun --allow-run-as-root -np 2 icoFoam -parallel > log)

echo "Liquid step on 60 x 60 x 200 cells, dt = 5e-4 s, $STEPS steps ($(date -u +%F), $(nproc) cores)"
echo
echo "| solver | cores | ms per step | pressure iterations per step | continuity error per step | icoFoam / cohesim |"
echo "|---|---|---|---|---|---|"
for cores in 1 2; do
  d=$([[ $cores == 1 ]] && echo serial || echo parallel)
  line=$(summarise "$WORK/$d/log")
  ico=${line%% ms*}
  echo "| icoFoam (PISO, 2 correctors, GAMG 1e-6 / relTol 0.05) | $cores | $ico | | ${line#*sum local) } | |"
  # cohesim at its default tolerance, and tightened to icoFoam's continuity error (1e-8 1/s).
  for tol in 1e-4 1e-6 1e-8; do
    c=$("$BENCH" "$STEPS" "$cores" "$tol" | head -1)
    ms=$(echo "$c" | sed -E 's/.*step: ([0-9.]+) ms.*/\1/')
    it=$(echo "$c" | sed -E 's/.*, ([0-9.]+) pressure iterations.*/\1/')
    err=$(echo "$c" | sed -E 's/.*sum local\) ([0-9.e+-]+),.*/\1/')
    ratio=$(awk -v a="$ico" -v b="$ms" 'BEGIN { printf "%.1fx", a / b }')
    echo "| cohesim (projection, MG-PCG to RMS div $tol 1/s) | $cores | $ms | $it | $err | $ratio |"
  done
done
echo
echo "work folder: $WORK"
