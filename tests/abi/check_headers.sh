#!/bin/sh
# ABI gate: every public header compiles on its own as strict C99, C89 and C++.
# usage: check_headers.sh INCLUDEDIR CC CXX
set -eu
inc=$1 cc=$2 cxx=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
for h in porient.h $(cd "$inc" && ls porient/*.h); do
  printf '#include <%s>\n#include <%s>\nint main(void) { return 0; }\n' "$h" "$h" > "$tmp/t.c"
  for std in c99 c89; do
    if ! $cc -std=$std -pedantic -Wall -Wextra -Werror -I"$inc" -c "$tmp/t.c" -o "$tmp/t.o"; then
      echo "FAIL: $h as $std" >&2; status=1
    fi
  done
  if [ -n "$cxx" ]; then
    cp "$tmp/t.c" "$tmp/t.cpp"
    if ! $cxx -std=c++11 -pedantic -Wall -Wextra -Werror -I"$inc" -c "$tmp/t.cpp" -o "$tmp/t.o"; then
      echo "FAIL: $h as C++" >&2; status=1
    fi
  fi
done
[ "$status" = 0 ] && echo "headers OK: C99, C89${cxx:+ and C++}"
exit $status
