# check.sh: sourced by integration tests (after setting $tmp, a scratch
# folder, and fail=0). check DESCRIPTION EXPECTED_STATUS EXPECTED_TEXT
# command... runs the command and counts a failure in $fail when its exit
# status differs or, with a non-empty EXPECTED_TEXT, neither its output nor
# its messages contain that text. Its output stays in $tmp/out and $tmp/err.
check() {
    local what=$1 want=$2 text=$3 status=0
    shift 3
    "$@" >"$tmp/out" 2>"$tmp/err" || status=$?
    if [[ $status -ne $want ]]; then
        echo "FAIL $what: exit status $status, expected $want"
        sed 's/^/  | /' "$tmp/err"
        fail=$((fail + 1))
    elif [[ -n $text ]] && ! grep -qF -- "$text" "$tmp/out" "$tmp/err"; then
        echo "FAIL $what: output lacks '$text'"
        sed 's/^/  | /' "$tmp/out" "$tmp/err"
        fail=$((fail + 1))
    fi
}
