#!/usr/bin/env bash
# Flicker regression: the doorway walk through a glass screen (tests/flicker/flicker.sh).
exec bash "$(dirname "${BASH_SOURCE[0]}")/../flicker/flicker.sh" glass
