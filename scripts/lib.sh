# Shared by scripts/dossier and scripts/test: install what is missing, configure, build.
# Sourced, not run. Everything comes from Debian 12's archive.

HSTCAD_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# The Debian packages hstcad needs to build, test and render. python3 and python3-jsonschema
# are for tests/read_outputs.py, which reads the output files as another tool would (strict
# CSV, and results.json against docs/results.schema.json). slurm-wlm and munge are for
# tests/slurm_test.sh, which brings up a one-node Slurm cluster (docs/cluster.md).
HSTCAD_PACKAGES=(
  g++ cmake make pkg-config
  libfmt-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev catch2 libeigen3-dev
  libcairo2-dev libpango1.0-dev fonts-dejavu-core nettle-dev libboost-dev
  libbenchmark-dev qpdf poppler-utils
  python3 python3-jsonschema
  slurm-wlm munge
)

log() { printf '==> %s\n' "$*" >&2; }

ensure_packages() {
  local missing=()
  local p
  for p in "${HSTCAD_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
  if ((${#missing[@]} == 0)); then
    log "all ${#HSTCAD_PACKAGES[@]} build packages are installed"
    return 0
  fi
  log "installing missing packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# build DIR [extra cmake args...]: configure (Release unless told otherwise) and build.
build() {
  local dir="$1"; shift
  log "configuring $dir"
  cmake -S "$HSTCAD_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  log "building ($(nproc) jobs)"
  cmake --build "$dir" -j "$(nproc)"
}
