# Package helpers shared by the scripts in Scripts/ (sourced, not run):
#   sq_require_packages WHO PACKAGE...   installs the Debian packages that are missing
#   sq_missing_packages PACKAGE...       prints the ones not installed, one a line
#   sq_add_backports WHO                 adds bookworm-backports from the configured Debian sources
# Every script installs what it uses itself, so each one works on a fresh Debian 12 machine.

SQ_SUDO=""
if [ "$(id -u)" -ne 0 ]; then SQ_SUDO="sudo"; fi
SQ_APT_UPDATED=0

sq_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
}

sq_missing_packages() {
  local p
  for p in "$@"; do sq_installed "$p" || echo "$p"; done
}

sq_apt_update() {
  if [ "$SQ_APT_UPDATED" -eq 0 ]; then
    $SQ_SUDO apt-get update -q
    SQ_APT_UPDATED=1
  fi
}

# sq_require_packages WHO PACKAGE...
sq_require_packages() {
  local who=$1; shift
  local missing
  mapfile -t missing < <(sq_missing_packages "$@")
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "$who: installing ${missing[*]}"
  sq_apt_update
  DEBIAN_FRONTEND=noninteractive $SQ_SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# The active apt source files: the ones apt reads (sources.list, *.list, *.sources).
sq_apt_source_files() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] && echo "$f"
  done
}

# URI<TAB>KEYRING of each configured source of the suite bookworm (deb822 and one-line formats),
# so that backports comes from the same mirror or proxy as the rest of the machine's packages.
sq_debian_bookworm_uris() {
  local f
  while read -r f; do
    case "$f" in
      *.sources)
        awk '
          function flush() {
            if (isdeb && suite) { n = split(uris, u, " "); for (i = 1; i <= n; i++) print u[i] "\t" signed }
            isdeb = 0; suite = 0; uris = ""; signed = ""
          }
          /^[ \t]*#/ { next }
          /^[ \t]*$/ { flush(); next }
          /^[^ \t]/ {
            key = tolower(substr($0, 1, index($0, ":") - 1)); val = substr($0, index($0, ":") + 1)
            gsub(/^[ \t]+|[ \t]+$/, "", val)
            if (key == "types") isdeb = (" " val " ") ~ / deb /
            else if (key == "uris") uris = val
            else if (key == "suites") suite = (" " val " ") ~ / bookworm /
            else if (key == "signed-by" && val ~ /^\//) signed = val
          }
          END { flush() }' "$f" ;;
      *)
        awk '
          /^[ \t]*#/ || NF < 3 || $1 != "deb" { next }
          {
            i = 2; signed = ""
            if ($2 ~ /^\[/) {                      # [ option=value ... ]
              for (; i <= NF; i++) {
                if ($i ~ /signed-by=/) { s = $i; sub(/.*signed-by=/, "", s); sub(/\]$/, "", s); signed = s }
                if ($i ~ /\]$/) { i++; break }
              }
            }
            if ($(i + 1) == "bookworm") print $i "\t" signed
          }' "$f" ;;
    esac
  done < <(sq_apt_source_files)
}

sq_add_backports() {
  local who=$1 f
  while read -r f; do
    if grep -qE "^[^#]*bookworm-backports" "$f"; then return 0; fi
  done < <(sq_apt_source_files)
  local entries
  mapfile -t entries < <(sq_debian_bookworm_uris | sort -u)
  if [ ${#entries[@]} -eq 0 ]; then
    echo "$who: no Debian bookworm source is configured in /etc/apt/sources.list or" >&2
    echo "$who: /etc/apt/sources.list.d/*.sources|*.list, so bookworm-backports (Mesa 25's lavapipe)" >&2
    echo "$who: cannot be added; configure the Debian 12 archive for apt and run again" >&2
    return 1
  fi
  # One stanza per source, each with its own keyring (Debian's archive keyring by default).
  local e uri keyring text="" shown=""
  for e in "${entries[@]}"; do
    uri=${e%%$'\t'*} keyring=${e#*$'\t'}
    [ -n "$keyring" ] || keyring=/usr/share/keyrings/debian-archive-keyring.gpg
    text+=$(printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\nSigned-By: %s\n' "$uri" "$keyring")$'\n\n'
    shown="${shown:+$shown }$uri"
  done
  echo "$who: adding the bookworm-backports suite from $shown (for Mesa 25's lavapipe)"
  printf '%s' "$text" | $SQ_SUDO tee /etc/apt/sources.list.d/bookworm-backports.sources >/dev/null
  SQ_APT_UPDATED=0
}
