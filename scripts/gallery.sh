#!/usr/bin/env bash
# Regenerates every picture of docs/img/ (the README's gallery and the pages' figures) by
# running the `microkin …` commands of README.md and docs/*.md with the release binary, in a
# sandbox, and copying the SVGs they write into docs/img/. The same test, without
# MICROKIN_BLESS_GALLERY, is what CI runs: it fails when a committed picture is not current.
# Pictures from the course's real data (the course guide's sections that need them) are
# regenerated only when those data are present.
set -euo pipefail
cd "$(dirname "$0")/.."
MICROKIN_BLESS_GALLERY=1 cargo test --release -p microkin --test docs -- pages_run
ls -l docs/img
