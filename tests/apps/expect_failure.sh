#!/usr/bin/env bash
# Runs a command that must fail: non-zero exit status AND a message containing the expected text.
# Usage: expect_failure.sh "<expected text>" <expected exit status or 'any'> <command...>
set -u
expected="$1"; status="$2"; shift 2
out=$("$@" 2>&1); rc=$?
echo "$out"
if [ "$rc" -eq 0 ]; then echo "FAIL: command succeeded, expected a failure"; exit 1; fi
if [ "$status" != any ] && [ "$rc" -ne "$status" ]; then
  echo "FAIL: exit status $rc, expected $status"; exit 1
fi
if ! grep -qF -- "$expected" <<<"$out"; then echo "FAIL: message lacks '$expected'"; exit 1; fi
echo "ok: exit $rc with '$expected'"
