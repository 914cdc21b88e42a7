#!/bin/sh
# Embedded gate (issue 8), after libdeflate: the static library must not reference the
# allocator (no-malloc build) or stdio (no-stdio build). Reads the undefined symbols of
# every object in the archive with nm; prints the offending object and symbol.
# usage: check_symbols.sh NM LIBPORIENT.a malloc|stdio
set -eu
nm=$1 lib=$2 kind=$3
case $kind in
  malloc) bad='malloc|free|calloc|realloc|reallocarray|aligned_alloc|posix_memalign|memalign|valloc|strdup|strndup' ;;
  stdio)  bad='f?open|fdopen|freopen|fclose|fflush|f?read|f?write|fgetc|getc|getchar|fgets|gets|fputc|putc|putchar|fputs|puts|ungetc|v?[fs]?n?printf|[fsv]*scanf|__isoc99_[a-z]*scanf|__[a-z]*printf_chk|__[a-z]*_chk_fail|perror|fseeko?|ftello?|rewind|feof|ferror|clearerr|tmpfile|setvbuf|setbuf|stdin|stdout|stderr|_impure_ptr|__getdelim|getline|getdelim' ;;
  *) echo "usage: $0 NM LIB malloc|stdio" >&2; exit 2 ;;
esac
[ -f "$lib" ] || { echo "no such library: $lib" >&2; exit 2; }
undef=$("$nm" -A -u "$lib")
nobj=$("$nm" -A "$lib" | sed -n 's/^[^:]*:\([^:]*\):.*/\1/p' | sort -u | wc -l)
[ "$nobj" -gt 0 ] || { echo "no objects in $lib" >&2; exit 2; }
hits=$(printf '%s\n' "$undef" | grep -E "[[:space:]]U[[:space:]]+($bad)(@.*)?\$" || true)
if [ -n "$hits" ]; then
  echo "FAIL: $lib references $kind:" >&2
  printf '%s\n' "$hits" >&2
  exit 1
fi
# what the archive needs from outside (defined nowhere inside): libm and libc only
defined=$("$nm" -A --defined-only "$lib" | awk '{print $NF}' | sort -u)
needs=$(printf '%s\n' "$undef" | awk '{print $NF}' | sed 's/@.*//' | sort -u |
  grep -vxF -e "$defined" || true)
echo "no $kind in $lib ($nobj objects); it needs:" $needs
