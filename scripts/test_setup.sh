#!/usr/bin/env bash
# The first step of `make test`: what the tests need beyond the Rust toolchain and Python, set up
# or, where that needs a root this shell does not have, named with the exact command, before any
# test runs (the browser test comes last, half an hour in).
#   - rustfmt and clippy (make lint): rustup adds them, no root needed;
#   - Python >= 3.11 (the venv; the importer reads recipes with tomllib);
#   - Debian's chromium for the replay's browser test (make test-replay; Playwright drives it,
#     a browser download never happens): installed with apt-get when root or passwordless sudo.
# Python packages are not here: make builds its own virtual environment (.venv) with pinned versions.
set -uo pipefail

todo=()
for c in rustfmt clippy; do
  if ! cargo "${c/rustfmt/fmt}" --version >/dev/null 2>&1; then
    if command -v rustup >/dev/null; then
      echo "test setup: rustup component add $c"
      rustup component add "$c" >/dev/null 2>&1 || todo+=("rustup component add $c")
    else
      todo+=("rustup component add $c   (cargo $c is missing)")
    fi
  fi
done

py=${PYTHON:-python3}
if ! "$py" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
  todo+=("install Python >= 3.11 (found: $("$py" --version 2>&1 || echo "no $py")); or make test PYTHON=/path/to/python3.11")
fi

if ! command -v chromium >/dev/null && [ -z "${CHROMIUM:-}" ]; then
  apt=(apt-get install -y --no-install-recommends chromium)
  if [ "$(id -u)" = 0 ]; then
    echo "test setup: ${apt[*]} (the replay's browser test)"
    { apt-get update -qq && "${apt[@]}" -qq >/dev/null; } || todo+=("${apt[*]}")
  elif sudo -n true 2>/dev/null; then
    echo "test setup: sudo ${apt[*]} (the replay's browser test)"
    { sudo apt-get update -qq && sudo "${apt[@]}" -qq >/dev/null; } || todo+=("sudo ${apt[*]}")
  else
    todo+=("sudo apt-get update && sudo ${apt[*]}   (or CHROMIUM=/path/to/chromium make test)")
  fi
fi

if [ ${#todo[@]} -gt 0 ]; then
  echo "make test cannot start: run these first, then make test again:" >&2
  printf '  %s\n' "${todo[@]}" >&2
  exit 1
fi
echo "test setup: rustfmt, clippy, $("$py" --version 2>&1), chromium ($(command -v chromium || echo "$CHROMIUM")) present"
