#!/usr/bin/env bash
# Copies the finished runs of a campaign directory (those with an outcome.toml) into another
# directory, e.g. one committed under docs/validation/, without checkpoints or figures (with the
# final state a run keeps while a warm-start child still needs it), so that `granflow campaign
# run SCENE --import DEST` on a fresh machine takes them and continues the chains.
#   scripts/save-campaign-results.sh out/campaign_ar1 docs/validation/campaign_ar1
set -euo pipefail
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
