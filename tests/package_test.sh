#!/usr/bin/env bash
# The installed hstcad (issue 24): `cmake --install BUILD --prefix P` and the Debian package that
# `cpack -G DEB` makes from the same tree, each run from another folder on an example.
#   tests/package_test.sh BUILD_DIR SOURCE_DIR
# Checks: the installed binary finds its catalogues and templates under P/share/hstcad (the
# results name them there) and holds no path of the source or build tree; the package's Depends
# list the libraries and the font; the package unpacked into a scratch root (dpkg-deb -x) runs
# there, and, as root, dpkg accepts it for installation on this system (--dry-run: nothing is
# installed).
set -euo pipefail
build="$(cd "$1" && pwd)"
src="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "package_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cd "$tmp"  # not the source tree, not the build tree
"$tmp/prefix/bin/hstcad" --version
"$tmp/prefix/bin/hstcad" dossier "$src/examples/hst-design1.toml" --png-dpi 30 --out "$tmp/out" >/dev/null
[[ -f "$tmp/out/hst-design1/dossier.pdf" ]] || fail "the installed binary wrote no dossier"
grep -q "\"catalogues\": \"$tmp/prefix/share/hstcad/catalogues\"" "$tmp/out/hst-design1/results.json" ||
  fail "the installed binary did not read the installed catalogues"
for tree in "$src" "$build"; do
  if grep -aq "$tree" "$tmp/prefix/bin/hstcad"; then fail "the installed binary holds the path $tree"; fi
done
[[ -f "$tmp/prefix/share/hstcad/templates/default.toml" && -f "$tmp/prefix/share/hstcad/examples/hst-design1.toml" &&
   -f "$tmp/prefix/share/doc/hstcad/case-format.md" ]] || fail "templates, examples or docs not installed"

cpack -G DEB -B "$tmp/pkg" --config "$build/CPackConfig.cmake" >/dev/null
deb=("$tmp"/pkg/hstcad_*.deb)
[[ -f "${deb[0]}" ]] || fail "cpack made no .deb"
depends="$(dpkg-deb --field "${deb[0]}" Depends)"
echo "Depends: $depends"
for p in libcairo2 libpango-1.0-0 libpangocairo-1.0-0 libfmt9 fonts-dejavu-core; do
  [[ "$depends" == *"$p"* ]] || fail "the package does not depend on $p"
done
dpkg-deb -x "${deb[0]}" "$tmp/root"
"$tmp/root/usr/bin/hstcad" dossier "$src/examples/hst-design2.toml" --png-dpi 30 --out "$tmp/out-deb" >/dev/null
grep -q "\"catalogues\": \"$tmp/root/usr/share/hstcad/catalogues\"" "$tmp/out-deb/hst-design2/results.json" ||
  fail "the unpacked package did not read its own catalogues"
if [[ "$(id -u)" -eq 0 ]]; then
  dpkg --dry-run -i "${deb[0]}" >/dev/null || fail "dpkg would not install the package"
fi
echo "package_test: installed, packaged and run"
