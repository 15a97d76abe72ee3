# Shared by the command-line tests (sourced): a fresh work folder, pass/fail counting, and the check that
# a bad input gets one line on standard error (progress lines aside) and the expected exit status.
# After sourcing: `cli_start WORKDIR`, then `check NAME STATUS`, `expect_error NAME CODE FRAGMENT CMD...`,
# and `cli_finish LABEL` last (prints "LABEL: N passed, M failed" and sets the exit status).
set -u
pass=0 fail=0

cli_start() {
  rm -rf "$1" && mkdir -p "$1" && cd "$1" || exit 1
}

check() { # name, status (0 = ok)
  if [ "$2" -eq 0 ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi
}

expect_error() { # name, expected exit code, expected message fragment, command...
  local name=$1 code=$2 fragment=$3
  shift 3
  "$@" > out.txt 2> err.txt
  local rc=$?
  # Progress lines ("detect: streamlines 40%", "study 1/2 scan: ...") are not part of the message.
  grep -v -E '^[a-z]+( [0-9]+/[0-9]+ [^:]*)?: [a-z-]+ [0-9]+%$' err.txt > err1.txt
  [ "$rc" -eq "$code" ] && grep -q -- "$fragment" err1.txt && [ "$(wc -l < err1.txt)" -eq 1 ]
  local ok=$?
  [ $ok -eq 0 ] || echo "  exit $rc, stderr: $(cat err.txt)"
  check "$name" $ok
}

cli_finish() {
  echo "$1: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
  exit $?
}
