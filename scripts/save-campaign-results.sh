#!/usr/bin/env bash
# Copies the finished runs of a campaign directory (those with an outcome.toml) into another
# directory, e.g. one committed under docs/validation/, without checkpoints or figures (with the
# final state a run keeps while a warm-start child still needs it), so that `granflow campaign
# run SCENE --import DEST` on a fresh machine takes them and continues the chains.
#   scripts/save-campaign-results.sh out/campaign_ar1 docs/validation/campaign_ar1
# With --unfinished, each run under way (no outcome.toml) also leaves its scene, log and newest
# checkpoint in DEST/unfinished/<id>/ (the set replaced each time), for a machine that continues it:
#   mkdir -p OUT/runs && cp -r DEST/unfinished/* OUT/runs/ && granflow campaign run SCENE --import DEST
set -euo pipefail
unfinished=0
if [ "${1:-}" = "--unfinished" ]; then unfinished=1; shift; fi
src=${1:?campaign directory}
dest=${2:?destination}
n=0
for run in "$src"/runs/*/; do
  [ -f "$run/outcome.toml" ] || continue
  id=$(basename "$run")
  # A run imported from dest (the same outcome) stays as it is: its copy here names this
  # campaign's output dir in its scene.toml, the committed one the directory it ran in.
  if cmp -s "$run/outcome.toml" "$dest/runs/$id/outcome.toml"; then continue; fi
  mkdir -p "$dest/runs/$id"
  find "$run" -maxdepth 1 -type f ! -name '*.png' ! -name running -exec cp {} "$dest/runs/$id/" \;
  if [ -d "$run/final" ]; then rm -rf "$dest/runs/$id/final"; cp -r "$run/final" "$dest/runs/$id/final"; fi
  n=$((n + 1))
done
echo "saved $n finished runs of $src in $dest (runs already there with the same outcome left as they are)"
[ "$unfinished" = 1 ] || exit 0
rm -rf "$dest/unfinished"
u=0
for run in "$src"/runs/*/; do
  [ -f "$run/outcome.toml" ] && continue
  newest=$(ls -1v "$run"/checkpoints/checkpoint_*.h5 2>/dev/null | tail -n 1 || true)
  [ -n "$newest" ] || continue
  id=$(basename "$run")
  mkdir -p "$dest/unfinished/$id/checkpoints"
  cp "$run/scene.toml" "$run/log.txt" "$dest/unfinished/$id/"
  cp "$newest" "$dest/unfinished/$id/checkpoints/"
  u=$((u + 1))
done
echo "saved the newest checkpoint of $u unfinished runs in $dest/unfinished"
