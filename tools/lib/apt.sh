# Sourced by tools/setup.sh and the CI steps: installs Debian packages that are missing.
#
# install_missing_packages PKG...  runs apt-get update + install (as root, or through sudo)
# only for the packages dpkg does not list as installed, so a machine that has them all
# makes no network call. Package names may carry an architecture (libhwy-dev:arm64).
install_missing_packages() {
  local missing=() p sudo_cmd=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}
