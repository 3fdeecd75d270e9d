#!/usr/bin/env bash
# Install the desktop entry and icons for the current user (after packaging/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
apps="${XDG_DATA_HOME:-$HOME/.local/share}/applications"
icons="${XDG_DATA_HOME:-$HOME/.local/share}/icons/hicolor"
mkdir -p "$apps"
for size in 16 32 48 64 128 256; do
    mkdir -p "$icons/${size}x${size}/apps"
    cp "resources/icons/voxedit-$size.png" "$icons/${size}x${size}/apps/voxedit.png"
done
mkdir -p "$icons/scalable/apps" && cp resources/icons/voxedit.svg "$icons/scalable/apps/voxedit.svg"
sed "s|^Exec=.*|Exec=$PWD/dist/voxedit/voxedit %f|" packaging/voxedit.desktop > "$apps/voxedit.desktop"
echo "installed $apps/voxedit.desktop"
