#!/bin/sh
# Install what zmptui needs on a fresh Debian/Ubuntu machine (only what is
# missing), then configure and build it in this source tree.
# Runs as root, or through sudo when not root.
set -e
cd "$(dirname "$0")/.."

pkgs="build-essential autoconf automake pkg-config libgsl-dev libncurses-dev
libreadline-dev gnuplot-nox tmux python3 groff-base valgrind parallel"
missing=
for p in $pkgs; do
	dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' ||
		missing="$missing $p"
done
if [ -n "$missing" ]; then
	if [ "$(id -u)" -eq 0 ]; then sudo=; else sudo=sudo; fi
	echo "setup: installing$missing"
	$sudo apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq $missing >/dev/null
fi

[ -x configure ] || autoreconf -fi
[ -f Makefile ] || ./configure --quiet
make -j"$(nproc 2>/dev/null || echo 2)" >/dev/null
echo "setup: built ./zmptui"
