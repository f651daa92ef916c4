#!/usr/bin/env bash
# Regenerates every picture of docs/img/ (the README's gallery and the guide's figures) by
# running the `microkin …` commands of docs/course.md with the release binary, in a sandbox,
# and copying the SVGs they write into docs/img/. The same test, without
# MICROKIN_BLESS_GALLERY, is what CI runs: it fails when a committed picture is not current.
# Pictures from real data (sections that need ../shared/data) are regenerated only when
# ../shared/data is present.
set -euo pipefail
cd "$(dirname "$0")/.."
MICROKIN_BLESS_GALLERY=1 cargo test --release -p microkin --test course_guide -- guide_runs
ls -l docs/img
