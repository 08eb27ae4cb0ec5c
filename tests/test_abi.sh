#!/usr/bin/env bash
# ABI hygiene of the shared library:
#   test_abi.sh LIBRARY HEADER
# - the dynamic symbol table defines only ngrid_* symbols (everything else is
#   hidden), and exactly the functions the header declares NGRID_API;
# - the SONAME is libngrid.so.0;
# - the header's API stays FFI-shaped: no union, no varargs, no struct other
#   than the opaque typedefs (so no struct by value).
set -euo pipefail
lib=$1
header=$2
fail=0
bad() { echo "test_abi: FAIL: $*" >&2; fail=1; }

[ -f "$lib" ] || { echo "test_abi: no library at $lib" >&2; exit 1; }

# Symbols the static linker itself defines in every shared object on some
# toolchains; they are not code and not ours.
linker_marks='^(_init|_fini|_edata|_end|__bss_start)$'

exported=$(nm -D --defined-only "$lib" | awk 'NF >= 3 { print $3 }' | sed 's/@.*//' | sort -u)
[ -n "$exported" ] || bad "nm -D --defined-only found no symbols in $lib"
foreign=$(printf '%s\n' "$exported" | grep -Ev '^ngrid_' | grep -Ev "$linker_marks" || true)
[ -z "$foreign" ] || bad "exported symbols outside the ngrid_ prefix:
$foreign"

# The header's NGRID_API functions, comments and line breaks removed.
declared=$(sed -e 's://.*$::' "$header" | tr '\n' ' ' | sed -e 's:/\*[^*]*\*\+\([^/*][^*]*\*\+\)*/: :g' |
           grep -o 'NGRID_API[^;(]*(' | grep -o 'ngrid_[A-Za-z0-9_]*[[:space:]]*($' |
           tr -d ' (' | sort -u)
[ -n "$declared" ] || bad "no NGRID_API function found in $header"
ours=$(printf '%s\n' "$exported" | grep -E '^ngrid_' || true)
missing=$(comm -23 <(printf '%s\n' "$declared") <(printf '%s\n' "$ours"))
undeclared=$(comm -13 <(printf '%s\n' "$declared") <(printf '%s\n' "$ours"))
[ -z "$missing" ] || bad "declared in the header but not exported:
$missing"
[ -z "$undeclared" ] || bad "exported but not declared in the header:
$undeclared"

soname=$(readelf -d "$lib" | sed -n 's/.*(SONAME).*\[\(.*\)\].*/\1/p')
[ "$soname" = "libngrid.so.0" ] || bad "SONAME is '$soname', not libngrid.so.0"

code=$(sed -e 's://.*$::' "$header" | tr '\n' ' ' | sed -e 's:/\*[^*]*\*\+\([^/*][^*]*\*\+\)*/: :g')
if printf '%s' "$code" | grep -Eq '\bunion\b'; then bad "the header uses a union"; fi
if printf '%s' "$code" | grep -Fq '...'; then bad "the header declares a varargs function"; fi
opaque=$(printf '%s' "$code" | grep -Eo 'typedef[[:space:]]+struct[[:space:]]+(ngrid_[a-z_]+)[[:space:]]+\1[[:space:]]*;' | wc -l)
all=$(printf '%s' "$code" | grep -Eo '\bstruct\b' | wc -l)
[ "$all" -eq "$opaque" ] || bad "the header has a struct that is not an opaque typedef (typedef struct ngrid_x ngrid_x;)"

count=$(printf '%s\n' "$ours" | wc -l)
if [ "$fail" -ne 0 ]; then
    exit 1
fi
echo "test_abi: $count ngrid_* functions exported, nothing else; SONAME $soname; header FFI-shaped"
