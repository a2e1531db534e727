#!/bin/sh
# Runner self-test: a scenario that never ends; the runner must time out and fail.
while :; do sleep 1; done
