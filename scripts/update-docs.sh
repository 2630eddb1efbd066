#!/usr/bin/env bash
# Regenerates docs/scene-keys.md from the scene schema (apps/lib/src/SceneSchema.cpp).
# A test fails when the file and the schema disagree. Usage: scripts/update-docs.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/apps/granflow
{
  cat <<'HEAD'
# Scene keys

Every key of every scene section, with its type, unit, default and allowed range. This file is
generated from `apps/lib/src/SceneSchema.cpp`, the one place defaults are defined, by
`scripts/update-docs.sh` (`granflow keys --markdown`); a test checks that they agree.

A scene names only the sections its subcommand reads; an unknown section or key, a wrong type
or a value out of range is an error naming the file and line. Any key can be overridden on the
command line with `--set section.key=value`. Paths are relative to the working directory.

**Arrays of tables.** A campaign scene lists one `[[campaign.ar]]` table per aspect ratio (TOML's
array of tables; the layout of the paper's Table 1, whose angles differ by AR):

```toml
[[campaign.ar]]
ar = 1.0
hstop_thickness_d = [4.0, 6.0, 8.0, 10.0, 10.0]  # h_stop runs; 10 d listed twice: a second seed
steady_theta_deg = [23.0, 24.0, 25.0]          # steady runs: every theta at every H
steady_thickness_d = [10.0, 20.0]

[[campaign.ar]]
ar = 1.5
...
```

`--set 'campaign.ar[k].key=value'` sets a key of entry k (counted from 0) of the scene's
entries, e.g. `--set 'campaign.ar[1].steady_theta_deg=[29.0, 31.0]'`; `--set` cannot add or
remove entries, and `--set campaign.ar.key=...` without an index is an error that says so.

HEAD
  "$bin" keys --markdown
} > docs/scene-keys.md.tmp
mv docs/scene-keys.md.tmp docs/scene-keys.md
