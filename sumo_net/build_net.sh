#!/usr/bin/env bash
# Rebuild cross.net.xml from its sources with the netconvert that the eclipse-sumo wheel ships.
set -euo pipefail
cd "$(dirname "$0")"
NETCONVERT=$(python -c "import sumo, os; print(os.path.join(sumo.SUMO_HOME, 'bin', 'netconvert'))")
SUMO_HOME=$(python -c "import sumo; print(sumo.SUMO_HOME)") "$NETCONVERT" \
    -n cross.nod.xml -e cross.edg.xml -o cross.net.xml \
    --offset.disable-normalization true --no-turnarounds true --no-warnings true
