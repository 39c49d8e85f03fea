# Sourced by the build scripts: sets silo_launcher to the cmake arguments that make ccache the
# compiler launcher when it is installed. A launcher the user chose (the environment variable
# CMAKE_CXX_COMPILER_LAUNCHER, which cmake reads itself) and the user's ccache settings (CCACHE_*,
# ccache.conf) are kept; only when neither sets a base folder is it the source tree, so that two
# clones share their cached objects.
silo_launcher=()
if [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] && command -v ccache >/dev/null 2>&1; then
  silo_launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  if [ -z "${CCACHE_BASEDIR:-}" ] && [ -z "$(ccache -k base_dir 2>/dev/null)" ]; then
    export CCACHE_BASEDIR=$PWD
  fi
fi
