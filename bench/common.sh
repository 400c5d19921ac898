# bench/common.sh — what the bench scripts share; sourced after they set PROG.
# die MSG: the error on stderr, exit 2. note MSG: a progress line on stderr.
# need_arg "$@": the option in $1 must have a value in $2.
die() { echo "$PROG: error: $*" >&2; exit 2; }
note() { echo "$PROG: $*" >&2; }
need_arg() { [[ $# -ge 2 && -n $2 ]] || die "option $1 needs a value (see --help)"; }
