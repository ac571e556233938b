#!/usr/bin/env bash
# Flicker regression: a walk through a room lit only indirectly (tests/flicker/flicker.sh).
exec bash "$(dirname "${BASH_SOURCE[0]}")/../flicker/flicker.sh" indirect
