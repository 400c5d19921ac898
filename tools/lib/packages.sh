# tools/lib/packages.sh — shell functions the tools share (sourced by tools/setup.sh and
# tools/sanitize.sh): the tail of a failed step's log, and installing the Debian packages
# that are missing.

# show_tail LOG: the last 30 lines of LOG to stderr, preceded by its first error when that
# lies before them (the first error is usually the one to read).
show_tail() {
  local total first
  total=$(wc -l <"$1")
  first=$(grep -n -m 1 -E 'error|Error|undefined reference|^E: ' "$1" | cut -d: -f1 || true)
  if [[ -n "$first" ]] && ((first < total - 30)); then
    echo "---- first error, line $first of $1 ----" >&2
    sed -n "${first},$((first + 11))p" "$1" >&2
  fi
  echo "---- last 30 lines of $1 ----" >&2
  tail -n 30 "$1" >&2 || true
  echo "---- (full log: $1) ----" >&2
}

# ensure_packages NAME PACKAGE...: installs those of the packages that are not installed
# (apt-get update first, only then; offline is tolerated, the cache may still serve),
# as root or through sudo; quiet when nothing is missing. NAME prefixes the messages.
# Exits 1 with a message when it cannot. Skips the check where dpkg-query is missing.
ensure_packages() {
  local name=$1
  shift
  if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "$name: dpkg-query not found (not Debian?): skipping the package check" >&2
    return 0
  fi
  local missing=() p status
  for p in "$@"; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    [[ "$status" == "install ok installed" ]] || missing+=("$p")
  done
  ((${#missing[@]} > 0)) || return 0
  local as_root=()
  if [[ $(id -u) -ne 0 ]]; then
    if command -v sudo >/dev/null 2>&1; then
      as_root=(sudo)
    else
      echo "$name: error: missing packages (${missing[*]}) and not root, no sudo: run as root:
  apt-get install -y --no-install-recommends ${missing[*]}" >&2
      exit 1
    fi
  fi
  local apt_log
  apt_log=$(mktemp "${TMPDIR:-/tmp}/glint-$name-apt.XXXXXX.log")
  echo "$name: installing ${#missing[@]} missing package(s): ${missing[*]} (log: $apt_log)"
  local apt=(env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300)
  if ! "${as_root[@]}" "${apt[@]}" update -q >>"$apt_log" 2>&1; then
    echo "$name: warning: apt-get update failed (offline?); trying the install anyway" >&2
  fi
  if ! "${as_root[@]}" "${apt[@]}" install -y -q --no-install-recommends "${missing[@]}" >>"$apt_log" 2>&1; then
    show_tail "$apt_log"
    echo "$name: error: apt-get install failed for: ${missing[*]}" >&2
    exit 1
  fi
  rm -f "$apt_log"
}
