#!/usr/bin/env bash
# Flicker regression: the doorway walk past its penumbrae (tests/flicker/flicker.sh).
exec bash "$(dirname "${BASH_SOURCE[0]}")/../flicker/flicker.sh" doorway
