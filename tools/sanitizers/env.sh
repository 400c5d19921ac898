# tools/sanitizers/env.sh — sanitizer run-time options for build-san/ (ASan + UBSan) and
# build-tsan/ (TSan); sourced by tools/sanitize.sh, and by hand before running their tests:
#   source tools/sanitizers/env.sh && ctest --test-dir build-san
# Suppressions (lsan.supp: each one commented with its reason) sit beside this file.
_glint_san_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
_glint_symbolizer=$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)
# Reports name file:line (llvm-symbolizer, Debian llvm-14).
export ASAN_SYMBOLIZER_PATH=$_glint_symbolizer
# strict_string_checks: the str* interceptors check the whole string, not just what is read.
# detect_stack_use_after_return: dangling references to locals are reported too.
export ASAN_OPTIONS=strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:detect_leaks=1
export LSAN_OPTIONS=suppressions=$_glint_san_dir/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
unset _glint_san_dir _glint_symbolizer
