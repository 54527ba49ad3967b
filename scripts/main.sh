#!/usr/bin/env bash
# The main job: install what is missing, build in Release, generate the thesis catalogue
# (125 configurations x 21 ordered bands), answer one lookup from it, and draw the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
mkdir -p out
echo
echo "== orbmaint catalogue --config configs/thesis-1994.json --out out/thesis-1994.h5 --force"
build/release/orbmaint catalogue --config configs/thesis-1994.json --out out/thesis-1994.h5 --force
echo
echo "== orbmaint lookup --catalogue out/thesis-1994.h5 --label 234 --band 0.0086 --verify"
build/release/orbmaint lookup --catalogue out/thesis-1994.h5 --label 234 --band 0.0086 --verify

# The thesis's three trajectories of nearly equal band for configuration 234 (section VI.E: ordered
# bands 47.5 and 40 km; 22.5 km is the closest grid band to Traj. 3's 0.008789484), over 50 and 100
# orbits, then the Appendix E figures from the catalogue and these runs.
echo
echo "== three trajectories of configuration 234, then the figures (out/figures/index.md)"
runs50=() runs100=()
for spec in "1:47.5" "2:40" "3:22.5"; do
  n=${spec%%:*} band=${spec#*:}
  for orbits in 50 100; do
    build/release/orbmaint simulate --band-km "$band" --orbits "$orbits" --print-interval 0.05 \
      --series "out/traj${n}_${orbits}.csv" --arcs "out/traj${n}_${orbits}.arcs.csv" --json > "out/traj${n}_${orbits}.json"
  done
  runs50+=(--run50 "Traj. $n=out/traj${n}_50") runs100+=(--run100 "Traj. $n=out/traj${n}_100")
done
mkdir -p out/figures
/usr/bin/python3 scripts/figures.py --catalogue out/thesis-1994.h5 --out out/figures --label 234 --band 0.0086 \
  "${runs50[@]}" "${runs100[@]}"

# The second study: the GEO two-burn station acquisition of Chouw (2013), Run A, and its figures.
echo
echo "== orbmaint geo --config configs/chouw-2013-run-a.json --out out/chouw-2013-run-a.h5 --force"
build/release/orbmaint geo --config configs/chouw-2013-run-a.json --out out/chouw-2013-run-a.h5 --force > out/chouw-2013-run-a.txt
head -8 out/chouw-2013-run-a.txt
echo "  ... (all 24 first-burn times in out/chouw-2013-run-a.txt)"
mkdir -p out/geo-figures
/usr/bin/python3 scripts/geo_figures.py --study out/chouw-2013-run-a.h5 --out out/geo-figures
