#!/bin/sh
# expect_exit.sh CODE CMD [ARGS...]: passes (exit 0) only when CMD exits with exactly CODE, so a
# test can prove that a runner reports a failure instead of always passing.
want=$1
shift
"$@"
got=$?
if [ "$got" -ne "$want" ]; then
  echo "expect_exit: '$*' exited $got, expected $want" >&2
  exit 1
fi
echo "expect_exit: exited $got as expected"
