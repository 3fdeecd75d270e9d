#!/usr/bin/env bash
# Build the one-folder app into dist/voxedit/ (run from anywhere; needs the network for pip).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv build/venv
build/venv/bin/pip install -q . pyinstaller
build/venv/bin/pyinstaller --noconfirm --distpath dist --workpath build/pyinstaller packaging/voxedit.spec
echo "built dist/voxedit/voxedit; install the desktop entry with packaging/install-desktop.sh"
