#!/usr/bin/env bash
# ctest's way to run a test program under Xvfb: `under_xvfb.sh CMD...` exits with CMD's own
# code (scripts/meshlab/under_xvfb.sh says why xvfb-run's own can differ).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=../scripts/meshlab/under_xvfb.sh
. "$here/../scripts/meshlab/under_xvfb.sh"
under_xvfb "$@"
