#!/usr/bin/env bash
# The Debian package as a user gets it (`make test`, stage "package"): lintian reports no
# error on it; unpacked into a throw-away root it holds the FHS layout of
# toolchain/cmake/AntsmPackaging.cmake, its programs name no path of the tree they were built
# in, and the installed antsm, run from outside any clone, lists the bundled scenarios, checks one
# and runs a short one with its plots, finding its data beside itself (sil/common/data_dir.hpp).
# Usage: tests/install/check_package.sh PACKAGE.deb
set -euo pipefail
deb=$(realpath "${1:?usage: check_package.sh PACKAGE.deb}")
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "check_package: $*" >&2; exit 1; }

echo "--- lintian $(basename "$deb")"
# Errors fail the check; warnings and notes are printed for the reader.
lintian --tag-display-limit 0 --display-level ">=warning" "$deb" | tee "$work/lintian.txt" || true
if grep -q '^E:' "$work/lintian.txt"; then
  fail "lintian reports errors on $(basename "$deb") (lines starting E: above)"
fi
echo "lintian: $(grep -c '^E:' "$work/lintian.txt" || true) errors, $(grep -c '^W:' "$work/lintian.txt" || true) warnings"

echo "--- unpack into a throw-away root"
dpkg-deb -x "$deb" "$work/root"
dpkg-deb -f "$deb" Package Version Architecture Depends
for f in usr/bin/antsm usr/bin/antsm-canopen-bridge usr/share/antsm/plot_timeseries.py \
         usr/share/antsm/scenarios/omni-network-pd.toml usr/share/antsm/eds/joint-board.eds \
         usr/share/antsm/eds/arm-controller.eds usr/share/antsm/mjcf/phantom_omni.xml \
         usr/share/doc/antsm/copyright usr/share/doc/antsm/changelog.gz \
         usr/share/man/man1/antsm.1.gz; do
  [[ -e "$work/root/$f" ]] || fail "$(basename "$deb") has no /$f"
done
for program in "$work"/root/usr/bin/*; do
  if grep -qF "$root" "$program"; then
    fail "$(basename "$program") names the source tree $root; the installed tool must not"
  fi
done

echo "--- run the installed antsm outside the clone"
antsm="$work/root/usr/bin/antsm"
cd "$work"
env -u ANTSM_DATA_DIR "$antsm" --version | tee version.txt
grep -Eq '^antsm [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{7,}' version.txt ||
  fail "--version printed '$(cat version.txt)'; expected 'antsm X.Y.Z (git <revision>)'"
env -u ANTSM_DATA_DIR "$antsm" list > list.txt
grep -q '^omni-network-pd ' list.txt || fail "antsm list does not show omni-network-pd"
env -u ANTSM_DATA_DIR "$antsm" check ch6-bilateral > check.txt
grep -Eq "^($work/)?root/usr/share/antsm/scenarios/ch6-bilateral.toml: ok" check.txt ||
  fail "antsm check ch6-bilateral did not use the installed scenario: $(head -1 check.txt)"
env -u ANTSM_DATA_DIR "$antsm" run omni-network-pd --set scenario.duration_s=0.5 --set output.metrics_from_s=0.25 --out run
for f in report.md summary.json timeseries.csv tracking.png; do
  [[ -s "run/$f" ]] || fail "the installed antsm's run has no $f"
done

echo "--- the installed Python module"
module=("$work"/root/usr/lib/python3/dist-packages/antsm.*.so)
[[ -e "${module[0]}" ]] || fail "$(basename "$deb") has no Python module in /usr/lib/python3/dist-packages"
env -u ANTSM_DATA_DIR PYTHONPATH="$work/root/usr/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 \
  /usr/bin/python3 -c '
import antsm, sys
print("antsm", antsm.__version__, "data in", antsm.data_dir())
assert str(antsm.data_dir()).endswith("root/usr/share/antsm"), antsm.data_dir()
run = antsm.run("omni-network-pd", ["scenario.duration_s=0.5", "output.metrics_from_s=0.25"])
assert len(run.timeseries["t_s"]) == 251, len(run.timeseries["t_s"])
' || fail "the installed Python module did not load or run from the throw-away root"
echo "check_package: ok"
