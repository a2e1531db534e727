#!/bin/sh
# Runner self-test: a scenario that fails with code 3; the runner must report exactly that.
echo "selftest: failing on purpose"
exit 3
