# Shared by scripts/dossier and scripts/test: install what is missing, configure, build.
# Sourced, not run. Everything comes from Debian 12's archive.

HSTCAD_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# The Debian packages hstcad needs to build, test and render. python3 and python3-jsonschema
# are for tests/read_outputs.py, which reads the output files as another tool would (strict
# CSV, and results.json against docs/results.schema.json). slurm-wlm and munge are for
# tests/slurm_test.sh, which brings up a one-node Slurm cluster (docs/cluster.md). dpkg-dev
# (dpkg-shlibdeps) and file are what CPack's Debian generator needs to list the package's
# library dependencies (tests/package_test.sh).
# clang (with its sanitizer runtimes, libclang-rt-14-dev) compiles every build: in CI's 30
# minutes it builds in 0.6 to 0.8 of GCC 12's time (docs/performance.md, "CI time"); g++ stays for
# the C library's and libstdc++'s development files, which clang uses too. lld links: the ASan
# build's 35 links took 78 s of CPU with GNU ld.
HSTCAD_PACKAGES=(
  g++ clang libclang-rt-14-dev lld cmake ninja-build pkg-config
  libfmt-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev catch2 libeigen3-dev
  libcairo2-dev libpango1.0-dev fonts-dejavu-core nettle-dev libboost-dev
  libbenchmark-dev qpdf poppler-utils
  python3 python3-jsonschema
  slurm-wlm munge
  dpkg-dev file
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

# configure DIR [extra cmake args...]: configure with clang and Ninja, Release unless told
# otherwise, each library of src/ in one compilation (CMAKE_UNITY_BUILD, batches of up to 32
# sources: their headers parsed and their common templates instantiated once a library; on two
# cores the Release build took 110 s in batches of 8, 103 s in 16 and 98 s in 32, the ASan build's
# hstcad 107, 95 and 93 s; docs/performance.md, "CI time"). That
# each file compiles on its own is checked by scripts/lint, which parses every file of src/ by
# itself. Ninja schedules the big unity batches of every target on both cores where make's
# recursive targets left one idle: the three CI builds took 382, 430 and 256 s with make against
# 326, 350 and 145 s with Ninja (docs/performance.md, "CI time"). A tree an older script
# configured with another compiler or generator is removed first: CMake cannot switch in place.
# Every executable is linked by lld (-fuse-ld=lld).
configure() {
  local dir="$1"; shift
  if [[ -f "$dir/CMakeCache.txt" ]] && ! { grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$dir/CMakeCache.txt" &&
    grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; }; then
    log "removing $dir (configured with another compiler or generator)"
    rm -rf "$dir"
  fi
  log "configuring $dir"
  cmake -S "$HSTCAD_ROOT" -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=32 -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld "$@" >/dev/null
}

# build DIR [extra cmake args...]: configure and build.
build() {
  local dir="$1"; shift
  configure "$dir" "$@"
  log "building ($(nproc) jobs)"
  cmake --build "$dir" -j "$(nproc)"
}
