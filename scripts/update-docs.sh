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

HEAD
  "$bin" keys --markdown
} > docs/scene-keys.md.tmp
mv docs/scene-keys.md.tmp docs/scene-keys.md
