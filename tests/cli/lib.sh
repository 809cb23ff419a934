# The shared start of the command-line contract tests (bash NAME_cli_test.sh MLA_BINARY
# WORK_DIR): `cli_test_begin NAME "$@"` sets $mla and $work, empties the work folder and enters
# it; `fail MESSAGE` ends the test with its name.
cli_test_begin() {
  cli_test_name=$1
  mla=$2
  work=$3
  rm -rf "$work"
  mkdir -p "$work"
  cd "$work"
}
fail() { echo "${cli_test_name}_cli_test: FAIL: $*" >&2; exit 1; }
